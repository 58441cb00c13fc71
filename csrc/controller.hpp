// Controller object shared by controller.cpp, loop.cpp, realtime.cpp and bench.cpp.
#ifndef FOP_CONTROLLER_HPP
#define FOP_CONTROLLER_HPP

#include "foptsmc.h"
#include "fopgen_params.h"
#include "fractional.hpp"
#include "robot.hpp"
#include "workspace.hpp"

constexpr int kMaxParams =
    FOPGEN_FOPTSMC_NP > FOPGEN_BASELINE_NP ? FOPGEN_FOPTSMC_NP : FOPGEN_BASELINE_NP;

struct fop_controller {
    int kind = FOP_CONTROLLER_FOPTSMC;
    const fop_robot *robot = nullptr;
    int nq = 0;
    double dt = 0;
    double p[kMaxParams] = {};  // law parameter vector, layout from generated code
    // One block of (7 + FOPGEN_FOPTSMC_POWERS) nq doubles, allocated at create: khat
    // (baseline state), then scratch (powers: foptsmc_surface's output).
    double *block = nullptr;
    double *khat = nullptr, *sign = nullptr, *d_alpha = nullptr, *d_1alpha = nullptr,
           *tau_new = nullptr, *sigma_new = nullptr, *khat_dot = nullptr, *powers = nullptr;
    fop::FracEngine frac;       // FoPtSMC: D^a sign(e), D^(1+a) sign(e); baseline: D^a sign(s)
    fop::Workspace ws;
    const char *error = "";
};

#endif
