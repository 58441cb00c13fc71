/* The paper's two 10 s runs (FoPtSMC and the comparison controller, fop_loop_run with
 * fop_loop_config_default, every log array) as one FNV-1a hash each: link it against two
 * builds of libfoptsmc.a to show that their results are the same bits
 * (docs/embedded.md, "The host is unchanged").
 *   cc -O2 -Icsrc/include scripts/repro_hash.c build/ctest/libfoptsmc.a -lstdc++ -lm */
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include "foptsmc.h"
static uint64_t fnv(uint64_t h, const double *v, long long n) {
    const unsigned char *b = (const unsigned char *)v;
    for (long long i = 0; i < 8 * n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}
int main(void) {
    for (int which = 0; which < 2; ++which) {
        fop_controller *c = NULL; fop_plant *p = NULL;
        int s = which == 0 ? fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c)
                           : fop_controller_create_baseline(NULL, 1e-4, NULL, &c);
        if (s || fop_plant_create(&p)) return 1;
        fop_loop_config cfg; fop_loop_config_default(&cfg);
        long long n = fop_loop_samples(&cfg, 1e-4);
        fop_log log = {0}; log.capacity = n;
        double *buf = calloc(9 * 3 * n + n, sizeof(double));
        log.t = buf; log.q = buf + n; log.qd = log.q + 3 * n; log.q_des = log.qd + 3 * n;
        log.qd_des = log.q_des + 3 * n; log.e = log.qd_des + 3 * n; log.tau = log.e + 3 * n;
        log.sigma = log.tau + 3 * n; log.tau_command = log.sigma + 3 * n;
        long long w = 0;
        if (fop_loop_run(c, p, &cfg, &log, &w)) return 2;
        printf("%s: %lld samples, log hash %016llx\n", which ? "baseline" : "foptsmc", w,
               (unsigned long long)fnv(1469598103934665603ULL, buf, 9 * 3 * n + n));
        free(buf); fop_plant_destroy(p); fop_controller_destroy(c);
    }
    return 0;
}
