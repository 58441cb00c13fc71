/* fop_controller_step_traj: bit-identical to fop_trajectory_eval + fop_controller_step
 * (both controllers, the paper's and a sinusoid trajectory), and its errors: NULL, a
 * trajectory of another joint count, a non-finite t -- each leaving the state unchanged. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

static int same(const double *a, const double *b, int n) {
    return memcmp(a, b, sizeof(double) * (size_t)n) == 0;
}

int main(void) {
    fop_foptsmc_params p;
    fop_baseline_params bp;
    fop_foptsmc_params_default(&p);
    fop_baseline_params_default(&bp);
    const double center[3] = {0.1, -0.2, 0.3}, amp[3] = {0.5, 0.4, 0.3},
                 omega[3] = {1.0, 2.0, 3.0}, phase[3] = {0, 0.5, 1.0};
    fop_trajectory *sin3 = NULL, *sin2 = NULL;
    CHECK_STATUS(fop_trajectory_create_sinusoid(3, center, amp, omega, phase, &sin3), FOP_OK);
    CHECK_STATUS(fop_trajectory_create_sinusoid(2, center, amp, omega, phase, &sin2), FOP_OK);
    const fop_trajectory *trajs[2] = {fop_trajectory_paper(), sin3};

    for (int kind = 0; kind < 2; ++kind) {
        for (int j = 0; j < 2; ++j) {
            fop_controller *a = NULL, *b = NULL;
            if (kind == 0) {
                CHECK_STATUS(fop_controller_create_foptsmc(&p, 1e-4, NULL, &a), FOP_OK);
                CHECK_STATUS(fop_controller_create_foptsmc(&p, 1e-4, NULL, &b), FOP_OK);
            } else {
                CHECK_STATUS(fop_controller_create_baseline(&bp, 1e-4, NULL, &a), FOP_OK);
                CHECK_STATUS(fop_controller_create_baseline(&bp, 1e-4, NULL, &b), FOP_OK);
            }
            double q[3] = {-0.2, 0.1, -0.4}, qd[3] = {0.05, 0, -0.1};
            double qs[3], qds[3], qdds[3], ta[3], tb[3], sa[3], sb[3];
            int identical = 1;
            for (int k = 0; k < 500; ++k) {
                const double t = k * 1e-4;
                CHECK_STATUS(fop_controller_step_traj(a, trajs[j], t, q, qd, ta, sa), FOP_OK);
                CHECK_STATUS(fop_trajectory_eval(trajs[j], t, qs, qds, qdds), FOP_OK);
                CHECK_STATUS(fop_controller_step(b, q, qd, qs, qds, qdds, tb, sb), FOP_OK);
                identical &= same(ta, tb, 3) && same(sa, sb, 3);
                for (int i = 0; i < 3; ++i) {  /* a crude closed loop: the state moves */
                    qd[i] += 1e-4 * 1e-2 * ta[i];
                    q[i] += 1e-4 * qd[i];
                }
            }
            CHECK(identical);

            /* Errors leave the state unchanged: the next good step still matches. */
            CHECK_STATUS(fop_controller_step_traj(a, NULL, 0.05, q, qd, ta, sa), FOP_ERR_NULL);
            CHECK(strstr(fop_controller_error(a), "traj is NULL") != NULL);
            CHECK_STATUS(fop_controller_step_traj(a, sin2, 0.05, q, qd, ta, sa), FOP_ERR_ROBOT);
            CHECK(strstr(fop_controller_error(a), "joint count") != NULL);
            CHECK_STATUS(fop_controller_step_traj(a, trajs[j], NAN, q, qd, ta, sa),
                         FOP_ERR_NONFINITE);
            CHECK(strstr(fop_controller_error(a), "t is NaN") != NULL);
            double bad[3] = {0, NAN, 0};
            CHECK_STATUS(fop_controller_step_traj(a, trajs[j], 0.05, bad, qd, ta, sa),
                         FOP_ERR_NONFINITE);
            CHECK_STATUS(fop_controller_step_traj(NULL, trajs[j], 0.05, q, qd, ta, sa),
                         FOP_ERR_NULL);
            CHECK_STATUS(fop_controller_step_traj(a, trajs[j], 0.05, q, qd, ta, sa), FOP_OK);
            CHECK_STATUS(fop_trajectory_eval(trajs[j], 0.05, qs, qds, qdds), FOP_OK);
            CHECK_STATUS(fop_controller_step(b, q, qd, qs, qds, qdds, tb, sb), FOP_OK);
            CHECK(same(ta, tb, 3) && same(sa, sb, 3));
            fop_controller_destroy(a);
            fop_controller_destroy(b);
        }
    }
    fop_trajectory_destroy(sin3);
    fop_trajectory_destroy(sin2);
    return CHECK_REPORT("test_controller_traj");
}
