// Status strings, per-thread error message for create/validate calls, version strings.
#include "status.hpp"

#include <cstdarg>
#include <cstdio>

#include "fopgen.h"
#include "portable.hpp"

#ifndef FOPTSMC_VERSION
#define FOPTSMC_VERSION "0.0.0"
#endif

namespace {
FOP_THREAD_LOCAL char g_last_error[512];
}

namespace fop {

int fail(int status, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(g_last_error, sizeof g_last_error, fmt, ap);
    va_end(ap);
    return status;
}

void clear_last_error() { g_last_error[0] = '\0'; }

}  // namespace fop

extern "C" {

const char *fop_version(void) { return FOPTSMC_VERSION; }

const char *fop_generated_casadi_version(void) {
    // A function-local static is initialised once, thread-safely.
    static const struct Version {
        char text[32];
        Version() : text() {
            int major = 0, minor = 0, patch = 0;
            fopgen_casadi_version(&major, &minor, &patch);
            std::snprintf(text, sizeof text, "%d.%d.%d", major, minor, patch);
        }
    } version;
    return version.text;
}

const char *fop_status_string(int status) {
    switch (status) {
        case FOP_OK: return "ok";
        case FOP_ERR_NULL: return "a required pointer argument is NULL";
        case FOP_ERR_NONFINITE: return "an input contains NaN or Inf";
        case FOP_ERR_PARAM: return "a parameter is outside its valid range";
        case FOP_ERR_DT: return "invalid time step";
        case FOP_ERR_NOMEM: return "out of memory";
        case FOP_ERR_SIZE: return "a buffer is too small";
        case FOP_ERR_NUMERIC: return "a computed value is not finite";
        case FOP_ERR_GENERATED: return "the generated code failed";
        case FOP_ERR_CONFIG: return "invalid configuration";
        case FOP_ERR_ROBOT: return "invalid robot descriptor, or objects of different robots";
        default: return "unknown status";
    }
}

const char *fop_last_error(void) { return g_last_error; }

}  // extern "C"
