// Internal helpers for status codes and error messages (see foptsmc.h for the contract).
#ifndef FOP_STATUS_HPP
#define FOP_STATUS_HPP

#include <cmath>

#include "foptsmc.h"

namespace fop {

// Record a formatted message for fop_last_error() and return `status`.  For create and
// validation calls and for the loops' (fop_loop_run, fop_rt_run) reports of why they stopped;
// never inside a step: it formats with vsnprintf.
int fail(int status, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
// Clear fop_last_error() (call at the start of every create/validate).
void clear_last_error();

inline bool all_finite(const double *x, int n) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(x[i])) return false;
    return true;
}

}  // namespace fop

#endif
