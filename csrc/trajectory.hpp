// Desired trajectories: the paper's (generated), per-joint sinusoids (generated, one call
// per joint) and uniformly sampled tables (Hermite interpolation).
#ifndef FOP_TRAJECTORY_HPP
#define FOP_TRAJECTORY_HPP

#include "foptsmc.h"

struct fop_trajectory {
    enum Kind { kPaper, kSinusoid, kSamples } kind = kPaper;
    int nq = 0;
    bool owned = false;
    // kSinusoid: 4 * nq values (center, amplitude, omega, phase).
    // kSamples: 3 * n * nq values (q, qd, qdd), grid t0 + k h.
    double *data = nullptr;
    long long n = 0;
    double t0 = 0, h = 0;
};

namespace fop {
// No argument checks, no allocation, no message: the step-path evaluation.
int trajectory_eval(const fop_trajectory *tr, double t, double *q, double *qd, double *qdd);
}  // namespace fop

#endif
