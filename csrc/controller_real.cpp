// fop_controller_step_real (foptsmc_real.h): the step in the library's real type.  Compiled
// into the embedded core only (the host's library exports foptsmc.h's API alone).
#include "foptsmc_real.h"

#include "controller.hpp"

extern "C" {

int fop_real_is_float(void) {
#if defined(FOPTSMC_REAL_FLOAT)
    return 1;
#else
    return 0;
#endif
}

int fop_controller_step_real(fop_controller *c, const fop_real *q, const fop_real *qd,
                             const fop_real *q_des, const fop_real *qd_des,
                             const fop_real *qdd_des, fop_real *tau, fop_real *sigma) {
#if defined(FOPTSMC_REAL_FLOAT)
    return fop::controller_step_real(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
#else
    return fop_controller_step(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
#endif
}

}  // extern "C"
