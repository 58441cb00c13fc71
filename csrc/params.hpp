// The typed parameter structs of the compatible API as the laws' parameter vectors.
#ifndef FOP_PARAMS_HPP
#define FOP_PARAMS_HPP

#include "foptsmc.h"

namespace fop {
// The struct's fields are the law's table rows in order (checked at compile time against
// the generated layout, fopgen_params.h): p receives FOPGEN_*_NP values.
void pack_params(const fop_foptsmc_params &in, double *p);
void pack_params(const fop_baseline_params &in, double *p);
}  // namespace fop

#endif
