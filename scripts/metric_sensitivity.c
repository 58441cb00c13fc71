/* How sensitive the reproduction metrics of the chattering FoPtSMC run are to rounding:
 * the paper scenario with q0[0] perturbed by eps (argv[1]), printing max |e| after
 * T1 + T2, the time |e|_inf stays below 1e-6, RMS tau of joint 2 and IAE of joint 1.
 *   cc -O2 -Icsrc/include scripts/metric_sensitivity.c build/libfoptsmc.a -lstdc++ -lm
 * (README, "Speed near the floor": eps = 1e-13 already moves the third digit.) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "foptsmc.h"
int main(int argc, char **argv) {
    double eps = argc > 1 ? atof(argv[1]) : 0;
    fop_controller *c; fop_plant *p;
    fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c); fop_plant_create(&p);
    fop_loop_config cfg; fop_loop_config_default(&cfg);
    cfg.q0[0] += eps;
    long long n = fop_loop_samples(&cfg, 1e-4);
    double *t = malloc(8 * n), *e = malloc(24 * n), *tau = malloc(24 * n);
    fop_log log = {n, t, NULL, NULL, NULL, NULL, e, tau, NULL};
    long long w; fop_loop_run(c, p, &cfg, &log, &w);
    double T = 2.8804, emax = 0, rms2 = 0, last_big = 0, iae = 0;
    for (long long k = 0; k < w; ++k) {
        double ei = 0;
        for (int i = 0; i < 3; ++i) if (fabs(e[3*k+i]) > ei) ei = fabs(e[3*k+i]);
        if (t[k] >= T && ei > emax) emax = ei;
        if (ei >= 1e-6) last_big = t[k];
        rms2 += tau[3*k+1] * tau[3*k+1];
        iae += fabs(e[3*k]) * 1e-4;
    }
    printf("eps %g: max|e|>=T %.4e  t(1e-6) %.4f  RMS tau2 %.3f  IAE1 %.4e\n", eps, emax, last_big + 1e-4, sqrt(rms2 / w), iae);
    return 0;
}
