/* Proof of the real-time contract: no heap allocation in fop_frac_step,
 * fop_controller_step, fop_plant_step or fop_loop_run.
 *
 * This program interposes malloc and friends (forwarding to glibc's __libc_* entry points)
 * and counts every call made while `counting` is set.  Built without sanitizers, which
 * interpose the allocator themselves. */
#include <stddef.h>
#include <stdlib.h>

#include "check.h"
#include "foptsmc.h"

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
extern void __libc_free(void *);

static volatile int counting = 0;
static volatile long n_alloc = 0, n_free = 0;

void *malloc(size_t n) {
    if (counting) ++n_alloc;
    return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
    if (counting) ++n_alloc;
    return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
    if (counting) ++n_alloc;
    return __libc_realloc(p, n);
}
void *memalign(size_t al, size_t n) {
    if (counting) ++n_alloc;
    return __libc_memalign(al, n);
}
void *aligned_alloc(size_t al, size_t n) {
    if (counting) ++n_alloc;
    return __libc_memalign(al, n);
}
int posix_memalign(void **out, size_t al, size_t n) {
    if (counting) ++n_alloc;
    *out = __libc_memalign(al, n);
    return *out ? 0 : 12;
}
void free(void *p) {
    if (counting) ++n_free;
    __libc_free(p);
}

int main(void) {
    /* Sanity: the interposition sees allocations at all. */
    counting = 1;
    void *probe = malloc(16);
    counting = 0;
    free(probe);
    CHECK(n_alloc == 1);
    n_alloc = n_free = 0;

    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    fop_frac *gl = NULL;
    fop_frac_config glcfg = {FOP_FRAC_GL, 1000, 0, 0};
    CHECK_STATUS(fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_plant_create(&plant), FOP_OK);
    CHECK_STATUS(fop_frac_create(0.3, 1e-4, 3, &glcfg, &gl), FOP_OK);
    fop_controller *b = NULL;
    CHECK_STATUS(fop_controller_create_baseline(NULL, 1e-4, NULL, &b), FOP_OK);

    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = 1.0;
    long long n = fop_loop_samples(&cfg, 1e-4);
    double *e = calloc(3 * n, sizeof(double)), *tau = calloc(3 * n, sizeof(double));
    fop_log log = {n, NULL, NULL, NULL, NULL, NULL, e, tau, NULL};
    long long written = 0;

    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0}, qs[3], qds[3], qdds[3], u[3], sg[3];
    double x[3] = {1, -1, 1}, da[3], d1a[3];
    counting = 1;
    for (int k = 0; k < 2000; ++k) {
        fop_paper_trajectory(k * 1e-4, qs, qds, qdds);
        fop_controller_step(c, q, qd, qs, qds, qdds, u, sg);
        fop_plant_step(plant, q, qd, u, 1e-4, 2);
        fop_frac_step(gl, x, da, d1a);
        fop_controller_step(b, q, qd, qs, qds, qdds, u, sg);
    }
    /* Error paths of the steps do not allocate either. */
    double bad[3] = {NAN, 0, 0};
    fop_controller_step(c, bad, qd, qs, qds, qdds, u, sg);
    fop_plant_step(plant, bad, qd, u, 1e-4, 1);
    int status = fop_loop_run(c, plant, &cfg, &log, &written);
    int status_b = fop_loop_run(b, plant, &cfg, &log, &written);
    counting = 0;
    CHECK_STATUS(status_b, FOP_OK);
    CHECK_STATUS(status, FOP_OK);
    CHECK(written == n);
    printf("allocations while stepping: %ld, frees: %ld\n", n_alloc, n_free);
    CHECK(n_alloc == 0);
    CHECK(n_free == 0);

    free(e);
    free(tau);
    fop_frac_destroy(gl);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    fop_controller_destroy(b);
    return CHECK_REPORT("test_no_alloc");
}
