// Controller object shared by controller.cpp and loop.cpp.
#ifndef FOP_CONTROLLER_HPP
#define FOP_CONTROLLER_HPP

#include "foptsmc.h"
#include "fopgen_params.h"
#include "fractional.hpp"
#include "workspace.hpp"

struct fop_controller {
    double dt = 0;
    double p[FOPGEN_FOPTSMC_NP] = {};  // law parameter vector, layout from generated code
    fop::FracEngine frac;             // D^alpha sign(e), D^(1+alpha) sign(e), 3 channels
    fop::Workspace ws;
    const char *error = "";
};

namespace fop {
// The paper's x_d(t) and derivatives (generated); no allocation, no error message.
int paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des);
}  // namespace fop

#endif
