// Controllers: FoPtSMC (sign(e) -> fractional engine -> generated law, paper eq. 6 and 10)
// and the comparison controller (sign(s) -> engine -> generated law, adaptive gain).
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <new>

#include "controller.hpp"
#include "status.hpp"

namespace {

const fop::GenFunction kSwitch = FOP_GEN_FUNCTION(fopgen_foptsmc_switch);
const fop::GenFunction kLaw = FOP_GEN_FUNCTION(fopgen_foptsmc_law);
const fop::GenFunction kTrajectory = FOP_GEN_FUNCTION(fopgen_paper_trajectory);
const fop::GenFunction kBaseSwitch = FOP_GEN_FUNCTION(fopgen_baseline_switch);
const fop::GenFunction kBaseLaw = FOP_GEN_FUNCTION(fopgen_baseline_law);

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

// Common part of the two create functions: allocation, engine, workspace.
int create(int kind, double alpha, double dt, const fop_frac_config *frac,
           std::initializer_list<fop::GenFunction> functions, fop_controller **out) {
    if (!std::isfinite(dt) || !(dt > 0.0))
        return fop::fail(FOP_ERR_DT, "time step dt = %g must be positive and finite", dt);
    void *mem = std::calloc(1, sizeof(fop_controller));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller");
    fop_controller *c = new (mem) fop_controller();
    c->kind = kind;
    c->dt = dt;
    fop_frac_config fcfg;
    fop_frac_config_default(&fcfg);
    if (frac) fcfg = *frac;
    int status = c->frac.init(alpha, dt, 3, fcfg);
    if (status == FOP_OK) status = c->ws.init(functions);
    if (status != FOP_OK) {
        fop_controller_destroy(c);
        return status;
    }
    *out = c;
    return FOP_OK;
}

int step_foptsmc(fop_controller *c, const double *q, const double *qd, const double *q_des,
                 const double *qd_des, const double *qdd_des, double *tau, double *sigma) {
    double sign_e[3], d_alpha[3], d_1alpha[3];
    if (c->ws.call(kSwitch, {q, q_des}, {sign_e}) != FOP_OK) {
        c->error = "fop_controller_step: generated fopgen_foptsmc_switch failed";
        return FOP_ERR_GENERATED;
    }
    c->frac.evaluate(sign_e, d_alpha, d_1alpha);
    if (c->ws.call(kLaw, {q, qd, q_des, qd_des, qdd_des, d_alpha, d_1alpha, c->p},
                   {tau, sigma}) != FOP_OK) {
        c->error = "fop_controller_step: generated fopgen_foptsmc_law failed";
        return FOP_ERR_GENERATED;
    }
    return FOP_OK;
}

int step_baseline(fop_controller *c, const double *q, const double *qd, const double *q_des,
                  const double *qd_des, const double *qdd_des, double *tau, double *s,
                  double *khat_dot) {
    double sign_s[3], d_alpha[3];
    if (c->ws.call(kBaseSwitch, {q, qd, q_des, qd_des, c->p}, {sign_s}) != FOP_OK) {
        c->error = "fop_controller_step: generated fopgen_baseline_switch failed";
        return FOP_ERR_GENERATED;
    }
    c->frac.evaluate(sign_s, d_alpha, nullptr);
    if (c->ws.call(kBaseLaw, {q, qd, q_des, qd_des, qdd_des, d_alpha, c->khat, c->p},
                   {tau, s, khat_dot}) != FOP_OK) {
        c->error = "fop_controller_step: generated fopgen_baseline_law failed";
        return FOP_ERR_GENERATED;
    }
    return FOP_OK;
}

}  // namespace

namespace fop {

int paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des) {
    // Sized at compile time from the generated work sizes: no allocation.
    const casadi_real *arg[fopgen_paper_trajectory_SZ_ARG + 1] = {&t};
    casadi_real *res[fopgen_paper_trajectory_SZ_RES + 1] = {q_des, qd_des, qdd_des};
    casadi_int iw[fopgen_paper_trajectory_SZ_IW + 1];
    casadi_real w[fopgen_paper_trajectory_SZ_W + 1];
    return kTrajectory.eval(arg, res, iw, w, 0) == 0 ? FOP_OK : FOP_ERR_GENERATED;
}

}  // namespace fop

extern "C" {

int fop_controller_create_foptsmc(const fop_foptsmc_params *params, double dt,
                                  const fop_frac_config *frac, fop_controller **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_controller_create_foptsmc: out is NULL");
    *out = nullptr;
    fop_foptsmc_params defaults;
    fop_foptsmc_params_default(&defaults);
    const fop_foptsmc_params &p = params ? *params : defaults;
    int status = fop_foptsmc_params_check(&p);
    if (status != FOP_OK) return status;
    status = create(FOP_CONTROLLER_FOPTSMC, p.alpha, dt, frac, {kSwitch, kLaw}, out);
    if (status == FOP_OK) pack_params(p, (*out)->p);
    return status;
}

int fop_controller_create_baseline(const fop_baseline_params *params, double dt,
                                   const fop_frac_config *frac, fop_controller **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_controller_create_baseline: out is NULL");
    *out = nullptr;
    fop_baseline_params defaults;
    fop_baseline_params_default(&defaults);
    const fop_baseline_params &p = params ? *params : defaults;
    int status = fop_baseline_params_check(&p);
    if (status != FOP_OK) return status;
    status = create(FOP_CONTROLLER_BASELINE, p.alpha, dt, frac, {kBaseSwitch, kBaseLaw}, out);
    if (status == FOP_OK) pack_params(p, (*out)->p);
    return status;
}

int fop_controller_kind_of(const fop_controller *c) { return c ? c->kind : -1; }

int fop_foptsmc_predefined_time_bound(const fop_foptsmc_params *params, int n, double *t1,
                                      double *t2) {
    int status = fop_foptsmc_params_check(params);
    if (status != FOP_OK) return status;
    if (n < 1) return fop::fail(FOP_ERR_PARAM, "n = %d joints must be >= 1", n);
    if (!t1 || !t2) return fop::fail(FOP_ERR_NULL, "t1 or t2 is NULL");
    double p[FOPGEN_FOPTSMC_NP];
    pack_params(*params, p);
    const double nd = n;
    const casadi_real *arg[fopgen_predefined_time_bound_SZ_ARG + 1] = {p, &nd};
    casadi_real *res[fopgen_predefined_time_bound_SZ_RES + 1] = {t1, t2};
    casadi_int iw[fopgen_predefined_time_bound_SZ_IW + 1];
    casadi_real w[fopgen_predefined_time_bound_SZ_W + 1];
    if (fopgen_predefined_time_bound(arg, res, iw, w, 0) != 0)
        return fop::fail(FOP_ERR_GENERATED, "generated fopgen_predefined_time_bound failed");
    return FOP_OK;
}

int fop_controller_step(fop_controller *c, const double *q, const double *qd,
                        const double *q_des, const double *qd_des, const double *qdd_des,
                        double *tau, double *sigma) {
    if (!c) return FOP_ERR_NULL;
    const struct {
        const double *v;
        const char *null_msg, *nonfinite_msg;
    } inputs[] = {
        {q, "fop_controller_step: q is NULL", "fop_controller_step: q contains NaN or Inf"},
        {qd, "fop_controller_step: qd is NULL", "fop_controller_step: qd contains NaN or Inf"},
        {q_des, "fop_controller_step: q_des is NULL",
         "fop_controller_step: q_des contains NaN or Inf"},
        {qd_des, "fop_controller_step: qd_des is NULL",
         "fop_controller_step: qd_des contains NaN or Inf"},
        {qdd_des, "fop_controller_step: qdd_des is NULL",
         "fop_controller_step: qdd_des contains NaN or Inf"},
    };
    for (const auto &in : inputs) {
        if (!in.v) {
            c->error = in.null_msg;
            return FOP_ERR_NULL;
        }
        if (!fop::all_finite(in.v, 3)) {
            c->error = in.nonfinite_msg;
            return FOP_ERR_NONFINITE;
        }
    }
    if (!tau) {
        c->error = "fop_controller_step: tau is NULL";
        return FOP_ERR_NULL;
    }
    double tau_new[3], sigma_new[3], khat_dot[3] = {0, 0, 0};
    int status = c->kind == FOP_CONTROLLER_BASELINE
                     ? step_baseline(c, q, qd, q_des, qd_des, qdd_des, tau_new, sigma_new,
                                     khat_dot)
                     : step_foptsmc(c, q, qd, q_des, qd_des, qdd_des, tau_new, sigma_new);
    if (status != FOP_OK) return status;
    if (!fop::all_finite(tau_new, 3) || !fop::all_finite(sigma_new, 3) ||
        !fop::all_finite(khat_dot, 3)) {
        c->error = "fop_controller_step: the law produced a non-finite torque (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    c->frac.commit();
    // Adaptive gain of the baseline (forward Euler at the controller rate; 0 for FoPtSMC).
    for (int i = 0; i < 3; ++i) c->khat[i] += c->dt * khat_dot[i];
    for (int i = 0; i < 3; ++i) tau[i] = tau_new[i];
    if (sigma)
        for (int i = 0; i < 3; ++i) sigma[i] = sigma_new[i];
    c->error = "";
    return FOP_OK;
}

void fop_controller_reset(fop_controller *c) {
    if (!c) return;
    c->frac.reset();
    for (double &k : c->khat) k = 0.0;
    c->error = "";
}

void fop_controller_destroy(fop_controller *c) {
    if (!c) return;
    c->~fop_controller();
    std::free(c);
}

double fop_controller_dt(const fop_controller *c) { return c ? c->dt : 0.0; }

const char *fop_controller_error(const fop_controller *c) {
    return c ? c->error : "NULL controller";
}

int fop_paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des) {
    if (!std::isfinite(t)) return fop::fail(FOP_ERR_NONFINITE, "t = %g is not finite", t);
    if (!q_des || !qd_des || !qdd_des)
        return fop::fail(FOP_ERR_NULL, "fop_paper_trajectory: an output pointer is NULL");
    if (fop::paper_trajectory(t, q_des, qd_des, qdd_des) != FOP_OK)
        return fop::fail(FOP_ERR_GENERATED, "generated fopgen_paper_trajectory failed");
    return FOP_OK;
}

}  // extern "C"
