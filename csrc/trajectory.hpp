// Desired trajectories: the paper's (generated), per-joint sinusoids (generated, one call
// per joint), uniformly sampled tables (Hermite interpolation) and smooth starts into any
// of them (generated blend, one call per joint).
#ifndef FOP_TRAJECTORY_HPP
#define FOP_TRAJECTORY_HPP

#include "foptsmc.h"

struct fop_trajectory {
    enum Kind { kPaper, kSinusoid, kSamples, kSmoothStart } kind = kPaper;
    int nq = 0;
    bool owned = false;
    // kSinusoid: 4 * nq values (center, amplitude, omega, phase).
    // kSamples: 3 * n * nq values (q, qd, qdd), grid t0 + k h.
    // kSmoothStart: 2 * nq values (q0, qd0); h holds the blend's duration, task the
    // trajectory blended into (not owned; it must outlive this one).
    double *data = nullptr;
    const fop_trajectory *task = nullptr;
    // Trajectories below this one (kSmoothStart: task->depth + 1; others 0); at most
    // FOP_TRAJECTORY_MAX_DEPTH - 1, so an evaluation recurses at most that many times.
    int depth = 0;
    long long n = 0;
    double t0 = 0, h = 0;
};

namespace fop {
// No argument checks, no allocation, no message: the step-path evaluation.
int trajectory_eval(const fop_trajectory *tr, double t, double *q, double *qd, double *qdd);
}  // namespace fop

#endif
