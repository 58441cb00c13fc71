// fop_controller_step_traj: one controller step whose desired values come from a
// trajectory evaluated here, in C (the x_d(t) of the paper's Section 4 or any other
// fop_trajectory), then fop_controller_step (eq. 6 and 10).  Stack buffers of
// FOP_MAX_JOINTS: no allocation, no lock, no I/O.
#include "controller.hpp"
#include "foptsmc.h"

#include <cmath>

extern "C" {

int fop_controller_step_traj(fop_controller *c, const fop_trajectory *traj, double t,
                             const double *q, const double *qd, double *tau, double *sigma) {
    if (!c) return FOP_ERR_NULL;
    if (!traj) {
        c->error = "fop_controller_step_traj: traj is NULL";
        return FOP_ERR_NULL;
    }
    if (fop_trajectory_nq(traj) != c->nq) {
        c->error = "fop_controller_step_traj: the trajectory's joint count differs from the "
                   "controller's robot";
        return FOP_ERR_ROBOT;
    }
    if (!std::isfinite(t)) {
        c->error = "fop_controller_step_traj: t is NaN or Inf";
        return FOP_ERR_NONFINITE;
    }
    double q_des[FOP_MAX_JOINTS], qd_des[FOP_MAX_JOINTS], qdd_des[FOP_MAX_JOINTS];
    const int s = fop_trajectory_eval(traj, t, q_des, qd_des, qdd_des);
    if (s != FOP_OK) {
        c->error = s == FOP_ERR_NONFINITE
                       ? "fop_controller_step_traj: the trajectory is not finite at t"
                       : "fop_controller_step_traj: the trajectory could not be evaluated at t";
        return s;
    }
    return fop_controller_step(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
}

}  // extern "C"
