/* The controller step in the library's own real type (docs/embedded.md).  A
 * single-precision build (-DFOPTSMC_REAL=float, embedded targets) computes the laws and the
 * fractional engine in float: fop_controller_step converts its double arguments, and this
 * function takes floats, saving the conversions.  In the default (double) build fop_real is
 * double and it is fop_controller_step.  Not part of the Python binding. */
#ifndef FOPTSMC_REAL_H
#define FOPTSMC_REAL_H

#include "foptsmc.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(FOPTSMC_REAL_FLOAT)
typedef float fop_real;
#else
typedef double fop_real;
#endif
/* 1 in a single-precision library: the caller must be compiled with FOPTSMC_REAL_FLOAT too
 * (foptsmc_static's CMake target says so). */
FOP_API int fop_real_is_float(void);

/* fop_controller_step with fop_real arrays (nq values each; sigma may be NULL). */
FOP_API int fop_controller_step_real(fop_controller *c, const fop_real *q, const fop_real *qd,
                                     const fop_real *q_des, const fop_real *qd_des,
                                     const fop_real *qdd_des, fop_real *tau, fop_real *sigma);

#ifdef __cplusplus
}
#endif
#endif
