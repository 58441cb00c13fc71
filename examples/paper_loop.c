/* The paper's scenario (Section 4, Table 1) from C alone, through the public header:
 * 10 s at 10 kHz, FoPtSMC on the PUMA 560 three-joint model with v_u and v_d.
 *
 *   paper_loop [t_final]
 *
 * Prints max |e| after the predefined-time bound T1 + T2, the peak |tau| and the guarantee
 * monitor's verdict (fop_monitor, fed by the loop: docs/monitor.md); exits 1 if max |e|
 * after T1 + T2 is not below 1e-4 rad. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "foptsmc.h"

int main(int argc, char **argv) {
    const double dt = 1e-4;
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    if (argc > 1) cfg.t_final = atof(argv[1]);

    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    if (fop_controller_create_foptsmc(&p, dt, NULL, &c) != FOP_OK ||
        fop_plant_create(&plant) != FOP_OK) {
        fprintf(stderr, "create failed: %s\n", fop_last_error());
        return 2;
    }
    long long n = fop_loop_samples(&cfg, dt);
    double *t = malloc(sizeof(double) * n), *e = malloc(sizeof(double) * 3 * n),
           *tau = malloc(sizeof(double) * 3 * n);
    if (!t || !e || !tau) return 2;
    fop_log log = {n, t, NULL, NULL, NULL, NULL, e, tau, NULL};
    fop_monitor *monitor = NULL; /* the law's T1, T2 (eq. 20, 28); t0 = 0: no smooth start */
    if (fop_monitor_create_for(c, NULL, &monitor) != FOP_OK) {
        fprintf(stderr, "monitor: %s\n", fop_last_error());
        return 2;
    }
    log.monitor = monitor; /* updated by the loop at every sample */
    long long written = 0;
    int status = fop_loop_run(c, plant, &cfg, &log, &written);
    if (status != FOP_OK) {
        fprintf(stderr, "loop failed (%s): %s\n", fop_status_string(status), fop_last_error());
        return 2;
    }
    double t1 = 0, t2 = 0; /* eq. (20) and (28), n = 3 */
    if (fop_foptsmc_predefined_time_bound(&p, 3, &t1, &t2) != FOP_OK) {
        fprintf(stderr, "bound failed: %s\n", fop_last_error());
        return 2;
    }
    double e_after = 0, tau_peak[3] = {0, 0, 0};
    for (long long k = 0; k < written; ++k) {
        for (int i = 0; i < 3; ++i) {
            if (t[k] >= t1 + t2 && fabs(e[3 * k + i]) > e_after) e_after = fabs(e[3 * k + i]);
            if (fabs(tau[3 * k + i]) > tau_peak[i]) tau_peak[i] = fabs(tau[3 * k + i]);
        }
    }
    printf("foptsmc %s: %lld samples, t_final = %g s, dt = %g s\n", fop_version(), written,
           cfg.t_final, dt);
    printf("T1 + T2 = %.4f s; max |e| for t >= T1 + T2: %.3e rad\n", t1 + t2, e_after);
    printf("peak |tau| (N m): %.2f %.2f %.2f\n", tau_peak[0], tau_peak[1], tau_peak[2]);
    printf("guarantee: %s\n", fop_monitor_message(monitor));
    fop_monitor_destroy(monitor);
    free(t);
    free(e);
    free(tau);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    return (cfg.t_final < t1 + t2 || e_after < 1e-4) ? 0 : 1;
}
