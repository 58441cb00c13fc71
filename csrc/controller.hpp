// Controller object shared by controller.cpp and loop.cpp.
#ifndef FOP_CONTROLLER_HPP
#define FOP_CONTROLLER_HPP

#include "foptsmc.h"
#include "fopgen_params.h"
#include "fractional.hpp"
#include "workspace.hpp"

constexpr int kMaxParams =
    FOPGEN_FOPTSMC_NP > FOPGEN_BASELINE_NP ? FOPGEN_FOPTSMC_NP : FOPGEN_BASELINE_NP;

struct fop_controller {
    int kind = FOP_CONTROLLER_FOPTSMC;
    double dt = 0;
    double p[kMaxParams] = {};  // law parameter vector, layout from generated code
    double khat[3] = {};        // baseline: adaptive gain (state)
    fop::FracEngine frac;       // FoPtSMC: D^a sign(e), D^(1+a) sign(e); baseline: D^a sign(s)
    fop::Workspace ws;
    const char *error = "";
};

namespace fop {
// The paper's x_d(t) and derivatives (generated); no allocation, no error message.
int paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des);
}  // namespace fop

#endif
