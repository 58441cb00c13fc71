/* One side of an A/B timing comparison of two builds of libfoptsmc (scripts/bench_ab.sh
 * compiles this file against each and runs them alternately).  Uses only API that both
 * sides have.  Prints one line:
 *   ctl <median ns> plant <median ns> loop <median ns> scen_ms <ms> engine <ns/step/channel> K <terms>
 * ctl/plant/loop: fop_bench_loop, 10^5 cycles of the paper's PUMA loop after 2 10^4 warm-up;
 * scen_ms: fop_loop_run of the 10 s scenario logging t, e, tau, median of 3 runs after one
 * that maps the log's pages (as foptsmc bench: median of repeats); engine: 3-channel
 * fop_frac_step on a random sign, median of 100 blocks of 2000 steps. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "foptsmc.h"

static int cmp_ll(const void *a, const void *b) {
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}
static int cmp_d(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}
static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(void) {
    const double dt = 1e-4;
    const long long n = 100000;
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    /* FOP_AB_LAW=baseline times the comparison controller (default: FoPtSMC). */
    const char *law = getenv("FOP_AB_LAW");
    const int baseline = law && law[0] == 'b';
    if ((baseline ? fop_controller_create_baseline(NULL, dt, NULL, &c)
                  : fop_controller_create_foptsmc(NULL, dt, NULL, &c)) ||
        fop_plant_create(&p))
        return 2;
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    long long *a = malloc(8 * n), *b = malloc(8 * n), *s = malloc(8 * n);
    if (!a || !b || !s) return 2;
    if (fop_bench_loop(c, p, &cfg, 20000, a, b) || fop_bench_loop(c, p, &cfg, n, a, b)) {
        fprintf(stderr, "%s\n", fop_last_error());
        return 1;
    }
    for (long long k = 0; k < n; ++k) s[k] = a[k] + b[k];
    qsort(a, n, sizeof *a, cmp_ll);
    qsort(b, n, sizeof *b, cmp_ll);
    qsort(s, n, sizeof *s, cmp_ll);
    const long long ns = fop_loop_samples(&cfg, dt);
    double *buf = malloc(sizeof(double) * 7 * ns);
    if (!buf) return 2;
    fop_log log = {ns, buf, NULL, NULL, NULL, NULL, buf + ns, buf + 4 * ns, NULL};
    long long written = 0;
    double runs[4];
    for (int r = 0; r < 4; ++r) {
        const double t0 = now();
        if (fop_loop_run(c, p, &cfg, &log, &written)) return 1;
        runs[r] = now() - t0;
    }
    qsort(runs + 1, 3, sizeof *runs, cmp_d);
    const double scen = runs[2];

    fop_frac *f = NULL;
    if (fop_frac_create(0.01, dt, 3, NULL, &f)) return 2;
    unsigned r = 1;
    double x[3], da[3], d1[3], bt[100];
    for (int blk = -10; blk < 100; ++blk) {
        const double tb = now();
        for (int k = 0; k < 2000; ++k) {
            for (int i = 0; i < 3; ++i) {
                r = r * 1103515245u + 12345u;
                x[i] = (r >> 16) & 1 ? 1.0 : -1.0;
            }
            fop_frac_step(f, x, da, d1);
        }
        if (blk >= 0) bt[blk] = (now() - tb) / 2000 / 3 * 1e9;
    }
    qsort(bt, 100, sizeof bt[0], cmp_d);
    printf("ctl %lld plant %lld loop %lld scen_ms %.1f engine %.1f K %d\n", a[n / 2], b[n / 2],
           s[n / 2], scen * 1e3, bt[50], fop_frac_terms(f));
    fop_frac_destroy(f);
    fop_plant_destroy(p);
    fop_controller_destroy(c);
    free(a);
    free(b);
    free(s);
    free(buf);
    return 0;
}
