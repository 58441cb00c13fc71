// Plant object shared by plant.cpp, loop.cpp, realtime.cpp and bench.cpp.
#ifndef FOP_PLANT_HPP
#define FOP_PLANT_HPP

#include "foptsmc.h"
#include "fopgen_params.h"
#include "robot.hpp"
#include "workspace.hpp"

struct fop_plant {
    const fop_robot *robot = nullptr;
    int nq = 0;
    double t = 0;                     // the plant's clock (time-varying terms)
    double pp[FOPGEN_PLANT_NP] = {};  // plant parameter vector, layout from generated code
    // Scratch, allocated at create: M (nq^2), force (nq) and the RK4 stages (12 nq; used for
    // sizes other than 3, 6, 7, whose stages are on the stack).
    double *block = nullptr;
    double *m = nullptr, *force = nullptr, *stages = nullptr;
    bool forward = false;             // the generated plant gives qdd (forward dynamics), not
                                      // (M, force): no solve (see plant.cpp)
    fop::Workspace ws;
    const char *error = "";
};

namespace fop {
// qdd at time t: the generated forward dynamics, or M^-1 force from the generated plant
// terms by an LDL^T solve (no allocation).
int plant_acceleration(fop_plant *p, double t, const double *q, const double *qd,
                       const double *tau, double *qdd);
// The generated plant terms M (n x n, column-major) and force at (t, q, qd, tau); for a
// forward-dynamics plant, qdd into force (m untouched).
int plant_terms(fop_plant *p, double t, const double *q, const double *qd, const double *tau,
                double *m, double *force);
// qdd = M^-1 force, m unchanged (work: nq^2 doubles of scratch); false if M is not
// positive definite or not finite.  Forward-dynamics plant: qdd = force (plant_terms' qdd).
bool plant_solve(fop_plant *p, const double *m, const double *force, double *qdd,
                 double *work);
// One RK4 step of length h from time t with tau held constant; (q, qd) updated in place
// only on success.
int plant_rk4(fop_plant *p, double t, double *q, double *qd, const double *tau, double h);
}  // namespace fop

#endif
