/* Checksum of the paper's 100 001-sample logs of both controllers (FoPtSMC and the
 * baseline, defaults, fop_loop_run of the paper's loop): FNV-1a 64 over the bytes of t, q,
 * qd, q_des, qd_des, e, tau, sigma, tau_command.  Uses only API every version since ABI 3
 * has, so it compiles against an old and a new library alike (docs/laws.md, "bit-identical"):
 *   cc -O2 -Icsrc/include scripts/log_hash.c build/X/libfoptsmc.a -lstdc++ -lm -o log_hash */
#include <stdio.h>
#include <stdlib.h>

#include "foptsmc.h"

static unsigned long long fnv(unsigned long long h, const void *data, size_t n) {
    const unsigned char *b = (const unsigned char *)data;
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

int main(void) {
    const double dt = 1e-4;
    for (int which = 0; which < 2; ++which) {
        fop_controller *c = NULL;
        fop_plant *p = NULL;
        int s = which == 0 ? fop_controller_create_foptsmc(NULL, dt, NULL, &c)
                           : fop_controller_create_baseline(NULL, dt, NULL, &c);
        if (s || fop_plant_create(&p)) return 2;
        fop_loop_config cfg;
        fop_loop_config_default(&cfg);
        const long long ns = fop_loop_samples(&cfg, dt);
        double *buf = malloc(sizeof(double) * ns * 25);
        if (!buf) return 2;
        fop_log log = {ns, buf, buf + ns, buf + 4 * ns, buf + 7 * ns, buf + 10 * ns,
                       buf + 13 * ns, buf + 16 * ns, buf + 19 * ns, buf + 22 * ns};
        long long written = 0;
        if (fop_loop_run(c, p, &cfg, &log, &written)) {
            fprintf(stderr, "%s\n", fop_last_error());
            return 1;
        }
        unsigned long long h = fnv(1469598103934665603ULL, buf, sizeof(double) * ns * 25);
        printf("%s samples %lld fnv1a64 %016llx\n", which == 0 ? "foptsmc" : "baseline",
               written, h);
        free(buf);
        fop_controller_destroy(c);
        fop_plant_destroy(p);
    }
    return 0;
}
