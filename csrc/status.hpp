// Internal helpers for status codes and error messages (see foptsmc.h for the contract).
#ifndef FOP_STATUS_HPP
#define FOP_STATUS_HPP

#include <cmath>
#include <cstdint>
#include <cstring>

#include "foptsmc.h"

namespace fop {

// Record a formatted message for fop_last_error() and return `status`.  For create and
// validation calls and for the loops' (fop_loop_run, fop_rt_run) reports of why they stopped;
// never inside a step: it formats with vsnprintf.
int fail(int status, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
// Clear fop_last_error() (call at the start of every create/validate).
void clear_last_error();

// 1 if x is NaN or +-Inf (all exponent bits set), else 0: integer operations only, so a
// loop of them has no branch and vectorises (IEEE 754 binary64).
inline std::uint64_t nonfinite_bit(double x) {
    constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & kExponent) == kExponent;
}

// Every x[i] finite?  One pass without early exit or branches (the steps check every
// input and output; a branch per value cost more than the test).
inline bool all_finite(const double *x, int n) {
    std::uint64_t bad = 0;
    for (int i = 0; i < n; ++i) bad |= nonfinite_bit(x[i]);
    return bad == 0;
}

}  // namespace fop

#endif
