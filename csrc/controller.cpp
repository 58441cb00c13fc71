// Controllers: FoPtSMC (sign(e) -> fractional engine -> generated law, paper eq. 6 and 10)
// and the comparison controller (sign(s) -> engine -> generated law, adaptive gain), for
// any robot: the generated functions come from its descriptor, buffers are sized at create.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "controller.hpp"
#include "params.hpp"
#include "status.hpp"

namespace {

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
    c->block = static_cast<double *>(
        std::calloc((7 + FOPGEN_FOPTSMC_POWERS) * static_cast<size_t>(n), sizeof(double)));
    if (!c->block) {
        fop_controller_destroy(c);
        return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller's buffers");
    }
    double **views[] = {&c->khat, &c->sign, &c->d_alpha, &c->d_1alpha,
                        &c->tau_new, &c->sigma_new, &c->khat_dot};
    for (int j = 0; j < 7; ++j) *views[j] = c->block + j * n;
    c->powers = c->block + 7 * n;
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
    if (c->ws.in(q, q_des, c->p).out(c->sign).eval(d->foptsmc_switch) != FOP_OK) {
        c->error = "fop_controller_step: generated foptsmc_switch failed";
        return FOP_ERR_GENERATED;
    }
    c->frac.evaluate(c->sign, c->d_alpha, c->d_1alpha);
    // foptsmc_law in its two generated halves (sigma and the powers, then tau).
    if (c->ws.in(q, qd, q_des, qd_des, c->d_alpha, c->p)
                .out(c->sigma_new, c->powers)
                .eval(d->foptsmc_surface) != FOP_OK ||
        c->ws.in(q, qd, q_des, qd_des, qdd_des, c->d_1alpha, c->sigma_new, c->powers, c->p)
                .out(c->tau_new)
                .eval(d->foptsmc_torque) != FOP_OK) {
        c->error = "fop_controller_step: generated foptsmc_law failed";
        return FOP_ERR_GENERATED;
    }
    return FOP_OK;  // FoPtSMC has no adaptive gain: khat and khat_dot stay 0
}

int step_baseline(fop_controller *c, const double *q, const double *qd, const double *q_des,
                  const double *qd_des, const double *qdd_des) {
    const fop_robot_desc *d = c->robot->desc;
    if (c->ws.in(q, qd, q_des, qd_des, c->p).out(c->sign).eval(d->baseline_switch) != FOP_OK) {
        c->error = "fop_controller_step: generated baseline_switch failed";
        return FOP_ERR_GENERATED;
    }
    c->frac.evaluate(c->sign, c->d_alpha, nullptr);
    if (c->ws.in(q, qd, q_des, qd_des, qdd_des, c->d_alpha, c->khat, c->p)
            .out(c->tau_new, c->sigma_new, c->khat_dot)
            .eval(d->baseline_law) != FOP_OK) {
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
    if (status == FOP_OK) fop::pack_params(p, (*out)->p);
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
    if (status == FOP_OK) fop::pack_params(p, (*out)->p);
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
    for (const auto &in : inputs)
        if (!in.v) {
            c->error = in.null_msg;
            return FOP_ERR_NULL;
        }
    // All five inputs in one branch-free pass; which one is bad is looked up only then.
    std::uint64_t bad = 0;
    for (int i = 0; i < c->nq; ++i)
        bad |= fop::nonfinite_bit(q[i]) | fop::nonfinite_bit(qd[i]) |
               fop::nonfinite_bit(q_des[i]) | fop::nonfinite_bit(qd_des[i]) |
               fop::nonfinite_bit(qdd_des[i]);
    if (bad)
        for (const auto &in : inputs)
            if (!fop::all_finite(in.v, c->nq)) {
                c->error = in.nonfinite_msg;
                return FOP_ERR_NONFINITE;
            }
    if (!tau) {
        c->error = "fop_controller_step: tau is NULL";
        return FOP_ERR_NULL;
    }
    if (sigma && sigma < tau + c->nq && tau < sigma + c->nq) {
        c->error = "fop_controller_step: tau and sigma overlap (give separate buffers)";
        return FOP_ERR_CONFIG;
    }
    const int n = c->nq;
    int status = c->kind == FOP_CONTROLLER_BASELINE
                     ? step_baseline(c, q, qd, q_des, qd_des, qdd_des)
                     : step_foptsmc(c, q, qd, q_des, qd_des, qdd_des);
    if (status != FOP_OK) return status;
    const bool baseline = c->kind == FOP_CONTROLLER_BASELINE;
    std::uint64_t bad_out = 0;
    for (int i = 0; i < n; ++i)
        bad_out |= fop::nonfinite_bit(c->tau_new[i]) | fop::nonfinite_bit(c->sigma_new[i]);
    if (baseline)
        for (int i = 0; i < n; ++i) bad_out |= fop::nonfinite_bit(c->khat_dot[i]);
    if (bad_out) {
        c->error = "fop_controller_step: the law produced a non-finite torque (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    if (baseline) {
        std::uint64_t overflow = 0;
        for (int i = 0; i < n; ++i)
            overflow |= fop::nonfinite_bit(c->khat[i] + c->dt * c->khat_dot[i]);
        if (overflow) {
            c->error = "fop_controller_step: the adaptive gain overflows (state unchanged)";
            return FOP_ERR_NUMERIC;
        }
    }
    c->frac.commit();
    // Adaptive gain of the baseline (forward Euler at the controller rate; FoPtSMC has none).
    if (baseline)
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

}  // extern "C"
