/* A C program embedding foptsmc, built by each consumer test (tests/consumers/run.cmake):
 * the paper's loop (FoPtSMC on the built-in PUMA 560) for a short time through the public
 * header only.
 *
 *   consumer LABEL [t_final]
 *
 * Exits 0 if the loop ran, logged every sample and the error shrank. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "foptsmc.h"

int main(int argc, char **argv) {
    const char *label = argc > 1 ? argv[1] : "consumer";
    const double dt = 1e-4;
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = argc > 2 ? atof(argv[2]) : 0.5;

    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    if (fop_controller_create_foptsmc(&p, dt, NULL, &c) != FOP_OK ||
        fop_plant_create(&plant) != FOP_OK) {
        fprintf(stderr, "%s: create failed: %s\n", label, fop_last_error());
        return 2;
    }
    long long n = fop_loop_samples(&cfg, dt);
    double *t = malloc(sizeof(double) * n), *e = malloc(sizeof(double) * 3 * n);
    if (!t || !e) return 2;
    fop_log log = {n, t, NULL, NULL, NULL, NULL, e, NULL, NULL};
    long long written = 0;
    int status = fop_loop_run(c, plant, &cfg, &log, &written);
    if (status != FOP_OK) {
        fprintf(stderr, "%s: loop failed (%s): %s\n", label, fop_status_string(status),
                fop_last_error());
        return 2;
    }
    double e0 = 0, e1 = 0;
    for (int i = 0; i < 3; ++i) {
        e0 = fmax(e0, fabs(e[i]));
        e1 = fmax(e1, fabs(e[3 * (written - 1) + i]));
    }
    printf("%s: foptsmc %s, %lld samples over %g s, |e|_inf %.3e -> %.3e rad\n", label,
           fop_version(), written, cfg.t_final, e0, e1);
    free(t);
    free(e);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    return (written == n && e1 < e0) ? 0 : 1;
}
