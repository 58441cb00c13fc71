// The parameter structs as the generated laws' runtime vectors (layout: fopgen_params.h).
#ifndef FOP_PARAMS_HPP
#define FOP_PARAMS_HPP

#include "foptsmc.h"

namespace fop {
void pack_params(const fop_foptsmc_params &in, double *p);
void pack_params(const fop_baseline_params &in, double *p);
}  // namespace fop

#endif
