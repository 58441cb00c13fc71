// Internal helpers for status codes and error messages (see foptsmc.h for the contract).
#ifndef FOP_STATUS_HPP
#define FOP_STATUS_HPP

#include <cmath>

#include "foptsmc.h"

namespace fop {

// Record a formatted message for fop_last_error() and return `status`.  Only for create and
// validation paths: it formats with vsnprintf, which a real-time step must not do.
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
