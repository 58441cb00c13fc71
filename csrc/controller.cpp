// Controllers: FoPtSMC (sign(e) -> fractional engine -> generated law, paper eq. 6 and 10)
// and the comparison controller (sign(s) -> engine -> generated law, adaptive gain), for
// any robot: the generated functions come from its descriptor, buffers are sized at create.
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <new>

#include "controller.hpp"
#include "fopgen.h"
#include "status.hpp"
#include "trajectory.hpp"

namespace {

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

// Common part of the two create functions: robot, allocation, engine, workspace.
int create(const fop_robot *robot, int kind, double alpha, double dt,
           const fop_frac_config *frac, fop_controller **out) {
    if (!std::isfinite(dt) || !(dt > 0.0))
        return fop::fail(FOP_ERR_DT, "time step dt = %g must be positive and finite", dt);
    robot = fop::robot_or_default(robot);
    void *mem = std::calloc(1, sizeof(fop_controller));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller");
    fop_controller *c = new (mem) fop_controller();
    c->kind = kind;
    c->robot = robot;
    c->nq = robot->nq;
    c->dt = dt;
    const int n = c->nq;
    c->block = static_cast<double *>(std::calloc(7 * static_cast<size_t>(n), sizeof(double)));
    if (!c->block) {
        fop_controller_destroy(c);
        return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller's buffers");
    }
    double **views[] = {&c->khat, &c->sign, &c->d_alpha, &c->d_1alpha,
                        &c->tau_new, &c->sigma_new, &c->khat_dot};
    for (int j = 0; j < 7; ++j) *views[j] = c->block + j * n;
    fop_frac_config fcfg;
    fop_frac_config_default(&fcfg);
    if (frac) fcfg = *frac;
    int status = c->frac.init(alpha, dt, n, fcfg);
    if (status == FOP_OK) status = c->ws.init(robot->sizes);
    if (status != FOP_OK) {
        fop_controller_destroy(c);
        return status;
    }
    *out = c;
    return FOP_OK;
}

int step_foptsmc(fop_controller *c, const double *q, const double *qd, const double *q_des,
                 const double *qd_des, const double *qdd_des) {
    const fop_robot_desc *d = c->robot->desc;
    if (c->ws.call(d->foptsmc_switch, {q, q_des}, {c->sign}) != FOP_OK) {
        c->error = "fop_controller_step: generated foptsmc_switch failed";
        return FOP_ERR_GENERATED;
    }
    c->frac.evaluate(c->sign, c->d_alpha, c->d_1alpha);
    if (c->ws.call(d->foptsmc_law, {q, qd, q_des, qd_des, qdd_des, c->d_alpha, c->d_1alpha, c->p},
                   {c->tau_new, c->sigma_new}) != FOP_OK) {
        c->error = "fop_controller_step: generated foptsmc_law failed";
        return FOP_ERR_GENERATED;
    }
    for (int i = 0; i < c->nq; ++i) c->khat_dot[i] = 0.0;
    return FOP_OK;
}

int step_baseline(fop_controller *c, const double *q, const double *qd, const double *q_des,
                  const double *qd_des, const double *qdd_des) {
    const fop_robot_desc *d = c->robot->desc;
    if (c->ws.call(d->baseline_switch, {q, qd, q_des, qd_des, c->p}, {c->sign}) != FOP_OK) {
        c->error = "fop_controller_step: generated baseline_switch failed";
        return FOP_ERR_GENERATED;
    }
    c->frac.evaluate(c->sign, c->d_alpha, nullptr);
    if (c->ws.call(d->baseline_law, {q, qd, q_des, qd_des, qdd_des, c->d_alpha, c->khat, c->p},
                   {c->tau_new, c->sigma_new, c->khat_dot}) != FOP_OK) {
        c->error = "fop_controller_step: generated baseline_law failed";
        return FOP_ERR_GENERATED;
    }
    return FOP_OK;
}

int create_foptsmc(const fop_robot *robot, const fop_foptsmc_params *params, double dt,
                   const fop_frac_config *frac, fop_controller **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_controller_create_foptsmc: out is NULL");
    *out = nullptr;
    fop_foptsmc_params defaults;
    fop_foptsmc_params_default(&defaults);
    const fop_foptsmc_params &p = params ? *params : defaults;
    int status = fop_foptsmc_params_check(&p);
    if (status != FOP_OK) return status;
    status = create(robot, FOP_CONTROLLER_FOPTSMC, p.alpha, dt, frac, out);
    if (status == FOP_OK) pack_params(p, (*out)->p);
    return status;
}

int create_baseline(const fop_robot *robot, const fop_baseline_params *params, double dt,
                    const fop_frac_config *frac, fop_controller **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_controller_create_baseline: out is NULL");
    *out = nullptr;
    fop_baseline_params defaults;
    fop_baseline_params_default(&defaults);
    const fop_baseline_params &p = params ? *params : defaults;
    int status = fop_baseline_params_check(&p);
    if (status != FOP_OK) return status;
    status = create(robot, FOP_CONTROLLER_BASELINE, p.alpha, dt, frac, out);
    if (status == FOP_OK) pack_params(p, (*out)->p);
    return status;
}

}  // namespace

extern "C" {

int fop_controller_create_foptsmc(const fop_foptsmc_params *p, double dt,
                                  const fop_frac_config *frac, fop_controller **out) {
    return create_foptsmc(nullptr, p, dt, frac, out);
}

int fop_controller_create_baseline(const fop_baseline_params *p, double dt,
                                   const fop_frac_config *frac, fop_controller **out) {
    return create_baseline(nullptr, p, dt, frac, out);
}

int fop_controller_create_foptsmc_for(const fop_robot *robot, const fop_foptsmc_params *p,
                                      double dt, const fop_frac_config *frac,
                                      fop_controller **out) {
    return create_foptsmc(robot, p, dt, frac, out);
}

int fop_controller_create_baseline_for(const fop_robot *robot, const fop_baseline_params *p,
                                       double dt, const fop_frac_config *frac,
                                       fop_controller **out) {
    return create_baseline(robot, p, dt, frac, out);
}

int fop_controller_kind_of(const fop_controller *c) { return c ? c->kind : -1; }

const fop_robot *fop_controller_robot(const fop_controller *c) { return c ? c->robot : nullptr; }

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
        if (!fop::all_finite(in.v, c->nq)) {
            c->error = in.nonfinite_msg;
            return FOP_ERR_NONFINITE;
        }
    }
    if (!tau) {
        c->error = "fop_controller_step: tau is NULL";
        return FOP_ERR_NULL;
    }
    const int n = c->nq;
    int status = c->kind == FOP_CONTROLLER_BASELINE
                     ? step_baseline(c, q, qd, q_des, qd_des, qdd_des)
                     : step_foptsmc(c, q, qd, q_des, qd_des, qdd_des);
    if (status != FOP_OK) return status;
    if (!fop::all_finite(c->tau_new, n) || !fop::all_finite(c->sigma_new, n) ||
        !fop::all_finite(c->khat_dot, n)) {
        c->error = "fop_controller_step: the law produced a non-finite torque (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    c->frac.commit();
    // Adaptive gain of the baseline (forward Euler at the controller rate; 0 for FoPtSMC).
    for (int i = 0; i < n; ++i) c->khat[i] += c->dt * c->khat_dot[i];
    for (int i = 0; i < n; ++i) tau[i] = c->tau_new[i];
    if (sigma)
        for (int i = 0; i < n; ++i) sigma[i] = c->sigma_new[i];
    c->error = "";
    return FOP_OK;
}

void fop_controller_reset(fop_controller *c) {
    if (!c) return;
    c->frac.reset();
    for (int i = 0; i < c->nq; ++i) c->khat[i] = 0.0;
    c->error = "";
}

void fop_controller_destroy(fop_controller *c) {
    if (!c) return;
    std::free(c->block);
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
    if (fop::trajectory_eval(fop_trajectory_paper(), t, q_des, qd_des, qdd_des) != FOP_OK)
        return fop::fail(FOP_ERR_GENERATED, "generated fopgen_paper_trajectory failed");
    return FOP_OK;
}

}  // extern "C"
