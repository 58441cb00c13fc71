// Checks shared by the closed loops (fop_loop_run, fop_rt_run, fop_bench_loop).
#ifndef FOP_LOOP_HPP
#define FOP_LOOP_HPP

#include "foptsmc.h"

namespace fop {
// Same robot size for controller and plant, the trajectory (NULL: the paper's) of that
// size, a finite start; *tr receives the trajectory to use.  Message via fail().
int check_loop_objects(const char *fn, const fop_controller *c, const fop_plant *p,
                       const fop_trajectory *requested, const double *q0, const double *qd0,
                       const fop_trajectory **tr);
}  // namespace fop

#endif
