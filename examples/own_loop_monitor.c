/* The guarantee monitor in a loop of your own (docs/monitor.md): FoPtSMC on the PUMA 560,
 * the generated plant stepped by hand (fop_plant_step), the paper's trajectory entered by a
 * smooth start from the arm's rest pose, and an actuator that clips at a limit of your
 * choice.  Every sample, the loop hands the monitor what it measured, the desired values,
 * sigma, the command and the torque the actuator applied; at the end it prints the verdict,
 * the reasons and the per-joint figures.
 *
 *   own_loop_monitor [limit_nm]     (default: no limit)
 *
 * Exits 0 when the guarantee held, 1 when it did not, 2 on an error.  With no limit the
 * run holds; at 60 N m (below the shoulder's gravity load) the error still settles but the
 * command saturated after t0: "not held: saturated (joint2)". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "foptsmc.h"

enum { NQ = 3 };

int main(int argc, char **argv) {
    const double dt = 1e-4, blend = 0.5;
    const double limit_nm = argc > 1 ? atof(argv[1]) : HUGE_VAL;
    double limit[NQ] = {limit_nm, limit_nm, limit_nm};
    double q[NQ] = {-0.2, -0.2, -0.2}, qd[NQ] = {0, 0, 0};  /* the paper's x(0) */

    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    fop_trajectory *task = NULL;
    fop_monitor *m = NULL;
    if (fop_controller_create_foptsmc(NULL, dt, NULL, &c) != FOP_OK ||
        fop_plant_create(&plant) != FOP_OK ||
        /* The reference leaves the arm's state and blends into the paper's x_d over 0.5 s. */
        fop_trajectory_create_smooth_start(fop_trajectory_paper(), q, qd, blend, &task) !=
            FOP_OK) {
        fprintf(stderr, "create failed: %s\n", fop_last_error());
        return 2;
    }
    /* The monitor: the law's declared bound (T1, T2 of eq. 20 and 28 from its gains), the
     * task's start (the end of the blend) and the actuator's limits. */
    fop_monitor_config mc;
    fop_monitor_config_default(&mc);
    mc.t0 = fop_monitor_task_start(task);
    mc.torque_limit = isfinite(limit_nm) ? limit : NULL;
    if (fop_monitor_create_for(c, &mc, &m) != FOP_OK) {
        fprintf(stderr, "monitor: %s\n", fop_last_error());
        return 2;
    }
    fop_monitor_summary s;
    fop_monitor_get_summary(m, &s);
    const long long n = (long long)llround((s.t_band + 0.2) / dt);  /* past t0 + T1 + T2 */

    for (long long k = 0; k <= n; ++k) {
        const double t = k * dt;
        double q_des[NQ], qd_des[NQ], qdd_des[NQ], tau[NQ], sigma[NQ], applied[NQ];
        if (fop_trajectory_eval(task, t, q_des, qd_des, qdd_des) != FOP_OK ||
            fop_controller_step(c, q, qd, q_des, qd_des, qdd_des, tau, sigma) != FOP_OK) {
            fprintf(stderr, "step failed at t = %g: %s\n", t, fop_controller_error(c));
            fop_monitor_mark_failed(m);
            break;
        }
        for (int i = 0; i < NQ; ++i)  /* the actuator */
            applied[i] = tau[i] > limit[i] ? limit[i] : (tau[i] < -limit[i] ? -limit[i] : tau[i]);
        /* Real-time safe: no allocation, no I/O, a few comparisons per joint. */
        fop_monitor_update(m, t, q, qd, q_des, qd_des, sigma, tau, applied);
        if (fop_plant_step(plant, q, qd, applied, dt, 1) != FOP_OK) {
            fprintf(stderr, "plant failed at t = %g: %s\n", t, fop_plant_error(plant));
            fop_monitor_mark_failed(m);
            break;
        }
    }

    fop_monitor_get_summary(m, &s);
    printf("T1 = %.4f s (eq. 20), T2 = %.4f s (eq. 28), task start t0 = %.2f s, %lld samples\n",
           s.t1, s.t2, s.t0, s.samples);
    printf("guarantee: %s\n", fop_monitor_message(m));
    for (int i = 0; i < NQ; ++i) {
        fop_monitor_joint j;
        fop_monitor_get_joint(m, i, &j);
        printf("  joint %d: sigma %s %.4f s, max |sigma| after t0 + T2 %.2f layers, "
               "max |e| after t0 + T1 + T2 %.2e rad, peak |tau| %.1f N m, %lld saturated\n",
               i + 1, j.on_surface_from_t0 ? "on the surface from" : "reached at",
               j.sigma_reached_at, j.max_abs_sigma_after / s.sigma_layer, j.max_abs_e_after,
               j.peak_command, j.saturated);
    }
    const int held = fop_monitor_held(m);
    fop_monitor_destroy(m);
    fop_trajectory_destroy(task);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    return held ? 0 : 1;
}
