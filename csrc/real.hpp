// The runtime's real type on the controller's path (docs/embedded.md): double, or float in
// a single-precision build (-DFOPTSMC_REAL=float, embedded targets: FOPTSMC_REAL_FLOAT),
// where the laws' generated code is compiled with casadi_real = float and the controller's
// buffers and the fractional engine hold floats.  The public API stays double (converted
// at the step's boundary); fop_controller_step_real (foptsmc_real.h) takes fop_real.
// The host's build is double: this header changes nothing there.
#ifndef FOP_REAL_HPP
#define FOP_REAL_HPP

#include <cstdint>
#include <cstring>

#include "foptsmc.h"

namespace fop {

#if defined(FOPTSMC_REAL_FLOAT)
using real = float;
#else
using real = double;
#endif

// A law's generated function with the build's casadi_real (fop_function.eval is declared
// with double; in a float build the descriptor holds the float function, cast back here).
using real_eval = int (*)(const real **arg, real **res, long long *iw, real *w, int mem);
inline real_eval eval_of(const fop_function &f) { return reinterpret_cast<real_eval>(f.eval); }

// 1 if x is NaN or +-Inf (IEEE 754 binary32), integer operations only.
inline std::uint32_t nonfinite_bit_f(float x) {
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & 0x7f800000u) == 0x7f800000u;
}

}  // namespace fop

#endif
