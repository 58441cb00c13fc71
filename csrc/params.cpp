// The compatible typed API of the two original laws: the structs fop_foptsmc_params and
// fop_baseline_params are their tables' rows in order (checked at compile time against the
// generated layout), defaults and checks come from the built-in laws' tables
// (symbolic/laws/foptsmc.py, baseline.py), the typed create functions call the generic
// fop_controller_create; and the generated predefined-time bounds (eq. 20, 28).
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "controller.hpp"
#include "fopgen.h"
#include "fopgen_params.h"
#include "foptsmc.h"
#include "params.hpp"
#include "status.hpp"

#define FOP_ROW(S, field, MACRO) \
    static_assert(offsetof(S, field) == (MACRO) * sizeof(double), #S "." #field " is not row " #MACRO)
FOP_ROW(fop_foptsmc_params, a1, FOPGEN_FOPTSMC_P_A1);
FOP_ROW(fop_foptsmc_params, a2, FOPGEN_FOPTSMC_P_A2);
FOP_ROW(fop_foptsmc_params, a3, FOPGEN_FOPTSMC_P_A3);
FOP_ROW(fop_foptsmc_params, b1, FOPGEN_FOPTSMC_P_B1);
FOP_ROW(fop_foptsmc_params, b2, FOPGEN_FOPTSMC_P_B2);
FOP_ROW(fop_foptsmc_params, eta, FOPGEN_FOPTSMC_P_ETA);
FOP_ROW(fop_foptsmc_params, mu, FOPGEN_FOPTSMC_P_MU);
FOP_ROW(fop_foptsmc_params, alpha, FOPGEN_FOPTSMC_P_ALPHA);
FOP_ROW(fop_foptsmc_params, phi1, FOPGEN_FOPTSMC_P_PHI1);
FOP_ROW(fop_foptsmc_params, phi2, FOPGEN_FOPTSMC_P_PHI2);
FOP_ROW(fop_foptsmc_params, phi3, FOPGEN_FOPTSMC_P_PHI3);
FOP_ROW(fop_foptsmc_params, e_min, FOPGEN_FOPTSMC_P_E_MIN);
FOP_ROW(fop_foptsmc_params, boundary_layer, FOPGEN_FOPTSMC_P_BOUNDARY_LAYER);
FOP_ROW(fop_foptsmc_params, error_layer, FOPGEN_FOPTSMC_P_ERROR_LAYER);
static_assert(sizeof(fop_foptsmc_params) == FOPGEN_FOPTSMC_NP * sizeof(double),
              "fop_foptsmc_params has other fields than the law's table");
FOP_ROW(fop_baseline_params, k1, FOPGEN_BASELINE_P_K1);
FOP_ROW(fop_baseline_params, k2, FOPGEN_BASELINE_P_K2);
FOP_ROW(fop_baseline_params, g1, FOPGEN_BASELINE_P_G1);
FOP_ROW(fop_baseline_params, g2, FOPGEN_BASELINE_P_G2);
FOP_ROW(fop_baseline_params, kappa0, FOPGEN_BASELINE_P_KAPPA0);
FOP_ROW(fop_baseline_params, kappa1, FOPGEN_BASELINE_P_KAPPA1);
FOP_ROW(fop_baseline_params, rho_a, FOPGEN_BASELINE_P_RHO_A);
FOP_ROW(fop_baseline_params, alpha, FOPGEN_BASELINE_P_ALPHA);
static_assert(sizeof(fop_baseline_params) == FOPGEN_BASELINE_NP * sizeof(double),
              "fop_baseline_params has other fields than the law's table");
#undef FOP_ROW

namespace fop {

void pack_params(const fop_foptsmc_params &in, double *p) { std::memcpy(p, &in, sizeof in); }
void pack_params(const fop_baseline_params &in, double *p) { std::memcpy(p, &in, sizeof in); }

}  // namespace fop

namespace {

const fop_law_desc *builtin(const char *name) {
    const fop_law_desc *d = fop_law_builtin(name);
    if (!d) std::abort();  // generated/fopgen_laws.c always has both
    return d;
}

template <typename P>
void fill_defaults(const char *law, P *p) {
    if (!p) return;
    double v[sizeof(P) / sizeof(double)];
    fop_law_defaults(builtin(law), v, static_cast<int>(sizeof(P) / sizeof(double)));
    std::memcpy(p, v, sizeof v);
}

template <typename P>
int check_typed(const char *law, const P *p) {
    fop::clear_last_error();
    if (!p) return fop::fail(FOP_ERR_NULL, "parameters pointer is NULL");
    double v[sizeof(P) / sizeof(double)];
    fop::pack_params(*p, v);
    return fop::law_params_check(builtin(law), v, static_cast<int>(sizeof(P) / sizeof(double)));
}

template <typename P>
int create_typed(const char *fn, const char *law, const fop_robot *robot, const P *params,
                 double dt, const fop_frac_config *frac, fop_controller **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "%s: out is NULL", fn);
    *out = nullptr;
    robot = fop::robot_or_default(robot);
    const fop_law_desc *d = fop::builtin_law_for(robot, law);
    if (!d)
        return fop::fail(FOP_ERR_ROBOT,
                         "%s: no built-in law %s for robot %s (the library's laws are generated "
                         "for its built-in robots: puma560, ur5, panda): generate the law for "
                         "this robot and create the controller with fop_controller_create "
                         "(foptsmc.Controller does)", fn,
                         law, robot->desc->name);
    double v[sizeof(P) / sizeof(double)];
    if (params) fop::pack_params(*params, v);
    return fop_controller_create(robot, d, params ? v : nullptr,
                                 static_cast<int>(sizeof(P) / sizeof(double)), dt, frac, out);
}

}  // namespace

extern "C" {

void fop_foptsmc_params_default(fop_foptsmc_params *p) { fill_defaults("foptsmc", p); }
int fop_foptsmc_params_check(const fop_foptsmc_params *p) { return check_typed("foptsmc", p); }
void fop_baseline_params_default(fop_baseline_params *p) { fill_defaults("baseline", p); }
int fop_baseline_params_check(const fop_baseline_params *p) { return check_typed("baseline", p); }

int fop_controller_create_foptsmc(const fop_foptsmc_params *p, double dt,
                                  const fop_frac_config *frac, fop_controller **out) {
    return create_typed("fop_controller_create_foptsmc", "foptsmc", nullptr, p, dt, frac, out);
}

int fop_controller_create_baseline(const fop_baseline_params *p, double dt,
                                   const fop_frac_config *frac, fop_controller **out) {
    return create_typed("fop_controller_create_baseline", "baseline", nullptr, p, dt, frac, out);
}

int fop_controller_create_foptsmc_for(const fop_robot *robot, const fop_foptsmc_params *p,
                                      double dt, const fop_frac_config *frac,
                                      fop_controller **out) {
    return create_typed("fop_controller_create_foptsmc", "foptsmc", robot, p, dt, frac, out);
}

int fop_controller_create_baseline_for(const fop_robot *robot, const fop_baseline_params *p,
                                       double dt, const fop_frac_config *frac,
                                       fop_controller **out) {
    return create_typed("fop_controller_create_baseline", "baseline", robot, p, dt, frac, out);
}

int fop_foptsmc_predefined_time_bound(const fop_foptsmc_params *params, int n, double *t1,
                                      double *t2) {
    int status = fop_foptsmc_params_check(params);
    if (status != FOP_OK) return status;
    if (n < 1) return fop::fail(FOP_ERR_PARAM, "n = %d joints must be >= 1", n);
    if (!t1 || !t2) return fop::fail(FOP_ERR_NULL, "t1 or t2 is NULL");
    double p[FOPGEN_FOPTSMC_NP];
    fop::pack_params(*params, p);
    const double nd = n;
    const casadi_real *arg[fopgen_predefined_time_bound_SZ_ARG + 1] = {p, &nd};
    casadi_real *res[fopgen_predefined_time_bound_SZ_RES + 1] = {t1, t2};
    casadi_int iw[fopgen_predefined_time_bound_SZ_IW + 1];
    casadi_real w[fopgen_predefined_time_bound_SZ_W + 1];
    if (fopgen_predefined_time_bound(arg, res, iw, w, 0) != 0)
        return fop::fail(FOP_ERR_GENERATED, "generated fopgen_predefined_time_bound failed");
    // Gains near 0 make a bound overflow; gains near DBL_MAX make a1 a2 overflow and the
    // bound 0: neither is a bound.
    if (!std::isfinite(*t1) || !std::isfinite(*t2) || !(*t1 > 0) || !(*t2 > 0))
        return fop::fail(FOP_ERR_NUMERIC,
                         "predefined-time bound not representable (T1 = %g, T2 = %g): gains "
                         "too close to 0 or too large", *t1, *t2);
    return FOP_OK;
}

}  // extern "C"
