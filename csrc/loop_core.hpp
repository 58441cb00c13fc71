// One closed-loop run, sample by sample, shared by fop_loop_run, the chunked fop_loop and
// the real-time runner fop_rt_run: trajectory at t_k, measurement (noise, quantisation),
// controller, torque limits, plant over [t_k, t_k + dt).  Fixed-size, no allocation: it
// lives on the stack of fop_loop_run / fop_rt_run or inside a fop_loop.
#ifndef FOP_LOOP_CORE_HPP
#define FOP_LOOP_CORE_HPP

#include <cstdint>

#include "foptsmc.h"

namespace fop {

struct LoopCore {
    fop_controller *c = nullptr;
    fop_plant *p = nullptr;
    // An external plant (fop_plant_ops), used instead of p when ops.advance is set.
    fop_plant_ops ops = {};
    const fop_trajectory *tr = nullptr;
    int nq = 0, substeps = 1;
    double dt = 0, h = 0;
    long long n = 0;  // samples of the run
    long long k = 0;  // next sample to process
    double q[FOP_MAX_JOINTS] = {}, qd[FOP_MAX_JOINTS] = {};
    // fop_loop_io, checked and expanded.
    bool limited = false, noisy = false, quantised = false;
    double limit[FOP_MAX_JOINTS] = {}, std_q[FOP_MAX_JOINTS] = {}, std_qd[FOP_MAX_JOINTS] = {},
           quantum[FOP_MAX_JOINTS] = {};
    uint64_t rng = 0;
    // Results of the last control(): time, desired values, command, applied torque, sigma.
    double t = 0, q_des[FOP_MAX_JOINTS] = {}, qd_des[FOP_MAX_JOINTS] = {},
           qdd_des[FOP_MAX_JOINTS] = {}, tau_cmd[FOP_MAX_JOINTS] = {}, tau[FOP_MAX_JOINTS] = {},
           sigma[FOP_MAX_JOINTS] = {};
    bool saturated[FOP_MAX_JOINTS] = {};
    // What the controller measured at the last control() when noise or quantisation is on
    // (measured = true); else it measured q, qd themselves.  The monitor is fed this.
    bool measured = false;
    double qm[FOP_MAX_JOINTS] = {}, qdm[FOP_MAX_JOINTS] = {};
    // fop_bench_loop: time the controller step (CLOCK_MONOTONIC) into step_ns.
    bool time_step = false;
    long long step_ns = 0;
    const char *stage = "";  // what failed (static text or the object's error message)
};

// Check c, p, the trajectory (NULL: the paper's), the start and io (message via fail(),
// prefixed with fn), then reset the controller and the plant's clock and set the state.
// With ops (an external plant, p unused and may be NULL): checks ops instead of p and calls
// ops->reset with the start.
int loop_core_init(LoopCore &L, const char *fn, fop_controller *c, fop_plant *p,
                   const fop_trajectory *trajectory, const double *q0, const double *qd0,
                   int substeps, const fop_loop_io &io, long long n_samples,
                   const fop_plant_ops *ops = nullptr);
// Sample k: desired values at t_k, measurement, controller step, torque limits.
int loop_core_control(LoopCore &L);
// Plant over [t_k, t_k + dt) with the applied torque (skipped after the last sample), k + 1:
// RK4 on p, or the external plant's advance.
int loop_core_integrate(LoopCore &L);
// The guarantee monitor at the sample of the last control() (fop_monitor_update with the
// measured state, the desired values, sigma, the command and the applied torque).
void loop_core_monitor(const LoopCore &L, fop_monitor *m);
// A monitor for the loop's robot (FOP_ERR_ROBOT with a message via fail(), prefixed fn).
int loop_core_check_monitor(const char *fn, const LoopCore &L, const fop_monitor *m);

}  // namespace fop

#endif
