// The built-in PUMA 560's M(q), C(q, qd), G(q) through the generated code (column-major).
#include "foptsmc.h"
#include "status.hpp"
#include "fopgen.h"

namespace {

// Evaluate a generated function with stack memory sized from its compile-time work sizes.
#define FOP_EVAL_STACK(fn, count, ...)                                               \
    do {                                                                             \
        const casadi_real *arg[fn##_SZ_ARG + 1] = {__VA_ARGS__};                    \
        casadi_real *res[fn##_SZ_RES + 1] = {out};                                   \
        casadi_int iw[fn##_SZ_IW + 1];                                               \
        casadi_real w[fn##_SZ_W + 1];                                                \
        if (fn(arg, res, iw, w, 0) != 0)                                             \
            return fop::fail(FOP_ERR_GENERATED, "generated " #fn " failed");        \
        if (!fop::all_finite(out, count))                                            \
            return fop::fail(FOP_ERR_NUMERIC, #fn ": the result is not finite");    \
        return FOP_OK;                                                               \
    } while (0)

}  // namespace

extern "C" {

int fop_model_mass(const double *q, double *out) {
    fop::clear_last_error();
    if (!q || !out) return fop::fail(FOP_ERR_NULL, "fop_model_mass: q or m is NULL");
    if (!fop::all_finite(q, 3)) return fop::fail(FOP_ERR_NONFINITE, "q contains NaN or Inf");
    FOP_EVAL_STACK(fopgen_mass, 9, q);
}

int fop_model_coriolis(const double *q, const double *qd, double *out) {
    fop::clear_last_error();
    if (!q || !qd || !out) return fop::fail(FOP_ERR_NULL, "fop_model_coriolis: NULL argument");
    if (!fop::all_finite(q, 3) || !fop::all_finite(qd, 3))
        return fop::fail(FOP_ERR_NONFINITE, "q or qd contains NaN or Inf");
    FOP_EVAL_STACK(fopgen_coriolis, 9, q, qd);
}

int fop_model_gravity(const double *q, double *out) {
    fop::clear_last_error();
    if (!q || !out) return fop::fail(FOP_ERR_NULL, "fop_model_gravity: q or g is NULL");
    if (!fop::all_finite(q, 3)) return fop::fail(FOP_ERR_NONFINITE, "q contains NaN or Inf");
    FOP_EVAL_STACK(fopgen_gravity, 3, q);
}

}  // extern "C"
