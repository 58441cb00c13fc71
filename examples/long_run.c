/* A long run of a real arm's scenario from C: the PUMA 560 under AKB Table 7's torque limits,
 * boundary layers, Gaussian measurement noise and encoder quantisation, advanced in chunks of
 * 1 s through fop_loop_advance with every 100th sample logged, so memory stays that of one
 * chunk whatever the length.
 *
 *   long_run [t_final]      (default 60 s)
 *
 * Prints, per 10 s, max |e| and the saturated fraction of each joint; exits 1 if the error
 * after the predefined-time bound is not below 1e-2 rad. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "foptsmc.h"

enum { NQ = 3, CHUNK = 10000, EVERY = 100 };

int main(int argc, char **argv) {
    const double dt = 1e-4;
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);
    p.boundary_layer = 1e-2; /* sat(sigma / 1e-2) in place of sign(sigma) */
    p.error_layer = 1e-4;    /* sat(e / 1e-4) into the fractional terms */

    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = argc > 1 ? atof(argv[1]) : 60.0;
    cfg.log_every = EVERY;
    const fop_robot_desc *desc = fop_robot_desc_puma560();
    cfg.io.torque_limit = desc->torque_limit; /* 97.6, 186.4, 89.4 N m */
    for (int i = 0; i < NQ; ++i) {
        cfg.io.noise_std_q[i] = 1e-5;     /* rad */
        cfg.io.noise_std_qd[i] = 1e-3;    /* rad/s */
        cfg.io.quantum_q[i] = 2.0 * M_PI / (1 << 20); /* a 20-bit encoder */
    }
    cfg.io.seed = 2026;

    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    fop_loop *loop = NULL;
    if (fop_controller_create_foptsmc(&p, dt, NULL, &c) != FOP_OK ||
        fop_plant_create(&plant) != FOP_OK || fop_loop_create(c, plant, &cfg, &loop) != FOP_OK) {
        fprintf(stderr, "create failed: %s\n", fop_last_error());
        return 2;
    }
    double t1 = 0, t2 = 0;
    fop_foptsmc_predefined_time_bound(&p, NQ, &t1, &t2);

    /* One chunk's log, allocated once. */
    static double t[CHUNK / EVERY], e[NQ * (CHUNK / EVERY)];
    fop_log log = {CHUNK / EVERY, t, NULL, NULL, NULL, NULL, e, NULL, NULL, NULL, {0}};
    double e_window = 0, e_after = 0;
    long long sat_window[NQ] = {0, 0, 0}, window_samples = 0;
    printf("foptsmc %s: %g s in chunks of %d samples, log every %d\n", fop_version(),
           cfg.t_final, CHUNK, EVERY);
    for (;;) {
        long long done = 0, written = 0;
        int status = fop_loop_advance(loop, CHUNK, &log, &done, &written);
        if (status != FOP_OK) {
            fprintf(stderr, "advance failed (%s): %s\n", fop_status_string(status),
                    fop_loop_error(loop));
            return 2;
        }
        if (done == 0) break;
        for (long long k = 0; k < written; ++k)
            for (int i = 0; i < NQ; ++i) {
                const double a = fabs(e[NQ * k + i]);
                if (a > e_window) e_window = a;
                if (t[k] >= t1 + t2 && a > e_after) e_after = a;
            }
        for (int i = 0; i < NQ; ++i) sat_window[i] += log.saturated[i];
        window_samples += done;
        /* Report every 10 s (the run's last sample joins the last window). */
        const long long pos = fop_loop_position(loop), len = fop_loop_length(loop);
        if ((pos % 100000 == 0 && len - pos > 1) || pos == len) {
            printf("t <= %6.1f s: max |e| %.2e rad, saturated %.4f %.4f %.4f\n", (pos - 1) * dt,
                   e_window, (double)sat_window[0] / window_samples,
                   (double)sat_window[1] / window_samples, (double)sat_window[2] / window_samples);
            e_window = 0;
            window_samples = sat_window[0] = sat_window[1] = sat_window[2] = 0;
        }
    }
    printf("T1 + T2 = %.4f s; max |e| for t >= T1 + T2: %.3e rad\n", t1 + t2, e_after);
    fop_loop_destroy(loop);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    return (cfg.t_final < t1 + t2 || e_after < 1e-2) ? 0 : 1;
}
