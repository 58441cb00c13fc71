// FoPtSMC parameters: Table 1 defaults, the phi bound, range validation (Section 5), the
// generated predefined-time bounds (eq. 20, 28); the comparison controller's parameters.
#include <cmath>

#include "fopgen.h"
#include "fopgen_params.h"
#include "foptsmc.h"
#include "params.hpp"
#include "status.hpp"

extern "C" {

void fop_foptsmc_params_default(fop_foptsmc_params *p) {
    if (!p) return;
    // Table 1.
    p->a1 = 6.0;
    p->a2 = 6.0;
    p->a3 = 0.0002;
    p->b1 = 30.0;
    p->b2 = 30.0;
    p->eta = 0.3;
    p->mu = 0.1;
    p->alpha = 0.01;
    // Bound on |M^-1 (v_u + v_d)|, not in the paper; derivation in README ("phi bound").
    p->phi1 = 3.7;
    p->phi2 = 0.0;
    p->phi3 = 0.61;
    // The paper's rule for |e|^(-eta/2) at e = 0.
    p->e_min = 0.0;
    // sign(), as the paper (boundary layers are options beyond it).
    p->boundary_layer = 0.0;
    p->error_layer = 0.0;
}

}  // extern "C"

namespace {

struct Field {
    const char *name;
    double value;
    double lo, hi;  // open interval (lo, hi), or [lo, hi) if closed_lo
    bool closed_lo;
};

template <size_t N>
int check_fields(const Field (&fields)[N]) {
    for (const Field &f : fields) {
        if (!std::isfinite(f.value))
            return fop::fail(FOP_ERR_NONFINITE, "parameter %s = %g is not finite", f.name,
                             f.value);
        const bool above = f.closed_lo ? f.value >= f.lo : f.value > f.lo;
        if (!above || !(f.value < f.hi)) {
            if (f.hi == INFINITY)
                return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must be %s %g", f.name,
                                 f.value, f.closed_lo ? ">=" : ">", f.lo);
            return fop::fail(FOP_ERR_PARAM, "parameter %s = %g must lie in (%g, %g)", f.name,
                             f.value, f.lo, f.hi);
        }
    }
    return FOP_OK;
}

}  // namespace

extern "C" {

int fop_foptsmc_params_check(const fop_foptsmc_params *p) {
    fop::clear_last_error();
    if (!p) return fop::fail(FOP_ERR_NULL, "parameters pointer is NULL");
    const Field fields[] = {
        {"a1", p->a1, 0.0, INFINITY, false},   {"a2", p->a2, 0.0, INFINITY, false},
        {"a3", p->a3, 0.0, INFINITY, false},   {"b1", p->b1, 0.0, INFINITY, false},
        {"b2", p->b2, 0.0, INFINITY, false},   {"eta", p->eta, 0.0, 1.0, false},
        {"mu", p->mu, 0.0, 1.0, false},        {"alpha", p->alpha, 0.0, 1.0, false},
        {"phi1", p->phi1, 0.0, INFINITY, true}, {"phi2", p->phi2, 0.0, INFINITY, true},
        {"phi3", p->phi3, 0.0, INFINITY, true}, {"e_min", p->e_min, 0.0, INFINITY, true},
        {"boundary_layer", p->boundary_layer, 0.0, INFINITY, true},
        {"error_layer", p->error_layer, 0.0, INFINITY, true},
    };
    return check_fields(fields);
}

void fop_baseline_params_default(fop_baseline_params *p) {
    if (!p) return;
    // the restatement's starting values (docs/background.md); README "comparison".
    p->k1 = 1.0;
    p->k2 = 0.2;
    p->g1 = 1.8;
    p->g2 = 1.5;
    p->kappa0 = 0.5;
    p->kappa1 = 5.0;
    p->rho_a = 5.0;
    p->alpha = 0.01;
}

int fop_baseline_params_check(const fop_baseline_params *p) {
    fop::clear_last_error();
    if (!p) return fop::fail(FOP_ERR_NULL, "parameters pointer is NULL");
    const double g2 = std::isfinite(p->g2) ? p->g2 : 0.0;
    const Field fields[] = {
        {"k1", p->k1, 0.0, INFINITY, false},       {"k2", p->k2, 0.0, INFINITY, false},
        {"g2", p->g2, 1.0, 2.0, false},            {"g1", p->g1, g2, INFINITY, false},
        {"kappa0", p->kappa0, 0.0, INFINITY, true}, {"kappa1", p->kappa1, 0.0, INFINITY, false},
        {"rho_a", p->rho_a, 0.0, INFINITY, true},  {"alpha", p->alpha, 0.0, 1.0, false},
    };
    return check_fields(fields);
}

}  // extern "C"

namespace fop {

void pack_params(const fop_foptsmc_params &in, double *p) {
    p[FOPGEN_FOPTSMC_P_A1] = in.a1;
    p[FOPGEN_FOPTSMC_P_A2] = in.a2;
    p[FOPGEN_FOPTSMC_P_A3] = in.a3;
    p[FOPGEN_FOPTSMC_P_B1] = in.b1;
    p[FOPGEN_FOPTSMC_P_B2] = in.b2;
    p[FOPGEN_FOPTSMC_P_ETA] = in.eta;
    p[FOPGEN_FOPTSMC_P_MU] = in.mu;
    p[FOPGEN_FOPTSMC_P_PHI1] = in.phi1;
    p[FOPGEN_FOPTSMC_P_PHI2] = in.phi2;
    p[FOPGEN_FOPTSMC_P_PHI3] = in.phi3;
    p[FOPGEN_FOPTSMC_P_E_MIN] = in.e_min;
    p[FOPGEN_FOPTSMC_P_BOUNDARY_LAYER] = in.boundary_layer;
    p[FOPGEN_FOPTSMC_P_ERROR_LAYER] = in.error_layer;
}

void pack_params(const fop_baseline_params &in, double *p) {
    p[FOPGEN_BASELINE_P_K1] = in.k1;
    p[FOPGEN_BASELINE_P_K2] = in.k2;
    p[FOPGEN_BASELINE_P_G1] = in.g1;
    p[FOPGEN_BASELINE_P_G2] = in.g2;
    p[FOPGEN_BASELINE_P_KAPPA0] = in.kappa0;
    p[FOPGEN_BASELINE_P_KAPPA1] = in.kappa1;
    p[FOPGEN_BASELINE_P_RHO_A] = in.rho_a;
}

}  // namespace fop

extern "C" {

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
