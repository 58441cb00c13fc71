// Controller object shared by controller.cpp, loop.cpp, realtime.cpp and bench.cpp: one
// generic controller for any law (fop_law_desc) on any robot.
#ifndef FOP_CONTROLLER_HPP
#define FOP_CONTROLLER_HPP

#include "foptsmc.h"
#include "fractional.hpp"
#include "real.hpp"
#include "robot.hpp"
#include "workspace.hpp"

struct fop_controller {
    int kind = FOP_CONTROLLER_OTHER;
    const fop_robot *robot = nullptr;
    const fop_law_desc *law = nullptr;
    int nq = 0;
    double dt = 0;
    int np = 0, n_state = 0, n_aux = 0, channels = 0;
    bool uses_d1alpha = false;
    bool applied_torque = false;  // FOP_LAW_APPLIED_TORQUE: x[0..nq) is the previous torque
    // The torque stage a step runs: the law's torque_plain while every FOP_PARAM_PLAIN_ZERO
    // row's values are 0, else torque (set at create and by each accepted parameter change).
    const fop_function *torque = nullptr;
    // One block allocated at create: p (np), p_next (np, set_param's scratch), x, x_next
    // (n_state), u, d_alpha, d_1alpha (channels), tau_new, sigma_new (nq), aux (n_aux).
    // (fop::real is double, real.hpp; a single-precision build keeps p and p_next in double,
    // the rest in a second block of floats, with p_real, the five inputs and dt converted.)
    double *block = nullptr;
    double *p = nullptr, *p_next = nullptr;
    fop::real *x = nullptr, *x_next = nullptr, *u = nullptr, *d_alpha = nullptr,
              *d_1alpha = nullptr, *tau_new = nullptr, *sigma_new = nullptr, *aux = nullptr;
#if defined(FOPTSMC_REAL_FLOAT)
    fop::real *rblock = nullptr, *p_real = nullptr, *in_real = nullptr;
    fop::real dt_real = 0;
#endif
    // Argument and result tables of the three stages (sized from the work sizes at create):
    // everything but the five measured/desired inputs is the controller's own memory and is
    // written once at create; a step stores only q, qd, q_des, qd_des, qdd_des.
    const fop::real **args = nullptr;  // [3][n_arg]: signal, surface, torque
    fop::real **ress = nullptr;        // [3][n_res]
    long long n_arg = 0, n_res = 0;
    fop::FracEngine frac;  // D^alpha u, D^(1+alpha) u (laws with channels)
    fop::Workspace ws;
    const char *error = "";
    // Step messages naming the law, formatted at create (a step never formats).
    char msg_signal[96] = {}, msg_surface[96] = {}, msg_torque[96] = {}, msg_state[160] = {};
};

namespace fop {
// Validate a law descriptor (message via fail()); FOP_OK or FOP_ERR_ROBOT / FOP_ERR_NULL.
int law_check(const fop_law_desc *law);
// Validate p[n] against the law's table (message via fail(), without clearing it first).
int law_params_check(const fop_law_desc *law, const double *p, int n);
// The built-in law called `name` generated for `robot`'s content hash, or NULL.
const fop_law_desc *builtin_law_for(const fop_robot *robot, const char *name);
#if defined(FOPTSMC_REAL_FLOAT)
// The step on real inputs (controller.cpp; fop_controller_step converts to it).
int controller_step_real(fop_controller *c, const real *q, const real *qd, const real *q_des,
                         const real *qd_des, const real *qdd_des, real *tau, real *sigma);
#endif
}  // namespace fop

#endif
