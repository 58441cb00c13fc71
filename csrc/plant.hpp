// Plant object shared by plant.cpp and loop.cpp.
#ifndef FOP_PLANT_HPP
#define FOP_PLANT_HPP

#include "foptsmc.h"
#include "workspace.hpp"

struct fop_plant {
    fop::Workspace ws;
    const char *error = "";
};

namespace fop {
// qdd = M^-1 force from the generated plant terms, solved by Eigen's LLT (no allocation).
int plant_acceleration(fop_plant *p, const double *q, const double *qd, const double *tau,
                       double *qdd);
// One RK4 step of length h with tau held constant.
int plant_rk4(fop_plant *p, double *q, double *qd, const double *tau, double h);
}  // namespace fop

#endif
