// The generic controller: any law (fop_law_desc, generated from symbolic/laws/) on any robot.
// Per step: signal -> fractional engine (laws with channels) -> [surface] -> torque, then
// the outputs are checked and only then the engine's sample and the law state committed
// (a failed step changes nothing).  The typed API of the two original laws (FoPtSMC, the
// comparison controller) is a thin layer over it (params.cpp holds their structs).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>

#include "controller.hpp"
#include "status.hpp"

namespace {

int check_robot_match(const fop_robot *robot, const fop_law_desc *law) {
    if (law->nq != robot->nq || std::strcmp(law->robot_hash, robot->desc->content_hash) != 0)
        return fop::fail(FOP_ERR_ROBOT,
                         "law %s was generated for another robot (%d joints, content hash %s), "
                         "not for %s (%d joints, content hash %s): generate the law for this "
                         "robot", law->name, law->nq, law->robot_hash, robot->desc->name,
                         robot->nq, robot->desc->content_hash);
    return FOP_OK;
}

// The order (alpha) of the law's engine must not change after create.
int check_order(const fop_controller *c, const double *p) {
    const fop_law_desc *d = c->law;
    if (d->channels == 0) return FOP_OK;
    const fop_law_param &r = d->rows[d->order_row];
    if (p[r.offset] != c->p[r.offset])
        return fop::fail(FOP_ERR_PARAM,
                         "parameter %s = %g: the fractional order is fixed at create (%g; the "
                         "engine is designed for it): create a new controller", r.name,
                         p[r.offset], c->p[r.offset]);
    return FOP_OK;
}

// The torque stage for the parameters c->p: torque_plain while the rows that select it are
// all zero (FOP_PARAM_PLAIN_ZERO), else torque.  No allocation; called at create and after
// every accepted parameter change, so a step only follows the pointer.
void choose_torque(fop_controller *c) {
    const fop_law_desc *d = c->law;
    bool plain = d->torque_plain.eval != nullptr;
    for (int j = 0; plain && j < d->n_rows; ++j)
        if (d->rows[j].flags & FOP_PARAM_PLAIN_ZERO)
            for (int i = 0; i < d->rows[j].size; ++i)
                plain = plain && c->p[d->rows[j].offset + i] == 0.0;
    c->torque = plain ? &d->torque_plain : &d->torque;
}

// A single-precision build's copy of p for the generated code (nothing in double).
inline void sync_params(fop_controller *c) {
#if defined(FOPTSMC_REAL_FLOAT)
    for (int i = 0; i < c->np; ++i) c->p_real[i] = static_cast<fop::real>(c->p[i]);
#else
    (void)c;
#endif
}

}  // namespace

extern "C" {

int fop_controller_create(const fop_robot *robot, const fop_law_desc *law, const double *p,
                          int n_params, double dt, const fop_frac_config *frac,
                          fop_controller **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_controller_create: out is NULL");
    *out = nullptr;
    robot = fop::robot_or_default(robot);
    int status = fop::law_check(law);
    if (status != FOP_OK) return status;
    status = check_robot_match(robot, law);
    if (status != FOP_OK) return status;
    if (p) {
        status = fop::law_params_check(law, p, n_params);
        if (status != FOP_OK) return status;
    }
    if (!std::isfinite(dt) || !(dt > 0.0))
        return fop::fail(FOP_ERR_DT, "time step dt = %g must be positive and finite", dt);
    fop::WorkSizes sizes = robot->sizes;
    for (const fop_function *f : {&law->signal, &law->surface, &law->torque, &law->torque_plain})
        if (f->eval && (status = sizes.add(*f)) != FOP_OK) return status;
    void *mem = std::calloc(1, sizeof(fop_controller));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller");
    fop_controller *c = new (mem) fop_controller();
    c->robot = robot;
    c->law = law;
    c->kind = std::strcmp(law->name, "foptsmc") == 0    ? FOP_CONTROLLER_FOPTSMC
              : std::strcmp(law->name, "baseline") == 0 ? FOP_CONTROLLER_BASELINE
                                                        : FOP_CONTROLLER_OTHER;
    const int n = c->nq = robot->nq;
    c->dt = dt;
    c->np = law->n_values;
    c->n_state = law->n_state;
    c->n_aux = law->n_aux;
    c->channels = law->channels;
    c->uses_d1alpha = law->flags & FOP_LAW_USES_D1ALPHA;
    c->applied_torque = (law->flags & FOP_LAW_APPLIED_TORQUE) && law->n_state >= 1;
#if defined(FOPTSMC_REAL_FLOAT)
    const size_t total = 2 * static_cast<size_t>(c->np);
    const size_t rtotal = static_cast<size_t>(c->np) + 2 * c->n_state + 3 * c->channels +
                          2 * n + c->n_aux + 5 * n;
    c->block = static_cast<double *>(std::calloc(total + 1, sizeof(double)));
    c->rblock = static_cast<fop::real *>(std::calloc(rtotal + 1, sizeof(fop::real)));
    if (!c->block || !c->rblock) {
        fop_controller_destroy(c);
        return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller's buffers");
    }
    c->p = c->block;
    c->p_next = c->block + c->np;
    fop::real *at = c->rblock;
    auto take = [&at](int k) {
        fop::real *v = at;
        at += k;
        return v;
    };
    c->p_real = take(c->np);
    c->in_real = take(5 * n);
    c->dt_real = static_cast<fop::real>(dt);
#else
    const size_t total = 2 * static_cast<size_t>(c->np) + 2 * c->n_state + 3 * c->channels +
                         2 * n + c->n_aux;
    c->block = static_cast<double *>(std::calloc(total + 1, sizeof(double)));
    if (!c->block) {
        fop_controller_destroy(c);
        return fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller's buffers");
    }
    double *at = c->block;
    auto take = [&at](int k) {
        double *v = at;
        at += k;
        return v;
    };
    c->p = take(c->np);
    c->p_next = take(c->np);
#endif
    c->x = take(c->n_state);
    c->x_next = take(c->n_state);
    c->u = take(c->channels);
    c->d_alpha = take(c->channels);
    c->d_1alpha = take(c->channels);
    c->tau_new = take(n);
    c->sigma_new = take(n);
    c->aux = take(c->n_aux);
    if (p)
        std::memcpy(c->p, p, sizeof(double) * c->np);
    else
        fop_law_defaults(law, c->p, c->np);
    for (int i = 0; i < c->n_state; ++i) c->x[i] = static_cast<fop::real>(law->state_init);
    choose_torque(c);
    sync_params(c);
    std::snprintf(c->msg_signal, sizeof c->msg_signal,
                  "fop_controller_step: generated %s signal failed", law->name);
    std::snprintf(c->msg_surface, sizeof c->msg_surface,
                  "fop_controller_step: generated %s surface failed", law->name);
    std::snprintf(c->msg_torque, sizeof c->msg_torque,
                  "fop_controller_step: generated %s law failed", law->name);
    std::snprintf(c->msg_state, sizeof c->msg_state,
                  "fop_controller_step: %s of law %s is not finite (state unchanged)",
                  law->state_doc, law->name);
    if (c->channels > 0) {
        fop_frac_config fcfg;
        fop_frac_config_default(&fcfg);
        if (frac) fcfg = *frac;
        status = c->frac.init(c->p[law->rows[law->order_row].offset], dt, c->channels, fcfg);
    }
    if (status == FOP_OK) status = c->ws.init(sizes);
    if (status == FOP_OK) {
        c->n_arg = sizes.arg + 1;
        c->n_res = sizes.res + 1;
        c->args = static_cast<const fop::real **>(std::calloc(3 * c->n_arg, sizeof(fop::real *)));
        c->ress = static_cast<fop::real **>(std::calloc(3 * c->n_res, sizeof(fop::real *)));
        if (!c->args || !c->ress || c->n_arg < 13 || c->n_res < 4)
            status = fop::fail(FOP_ERR_NOMEM, "cannot allocate the controller's call tables");
    }
    if (status != FOP_OK) {
        fop_controller_destroy(c);
        return status;
    }
    // The tables: inputs 5.. and every output are the controller's buffers (fixed).
    const fop::real **as = c->args, **af = c->args + c->n_arg, **at2 = c->args + 2 * c->n_arg;
#if defined(FOPTSMC_REAL_FLOAT)
    const fop::real *p_gen = c->p_real, *dt_gen = &c->dt_real;
#else
    const double *p_gen = c->p, *dt_gen = &c->dt;
#endif
    as[5] = c->x;
    as[6] = p_gen;
    const fop::real *stage[5] = {c->d_alpha, c->d_1alpha, c->x, p_gen, dt_gen};
    for (int i = 0; i < 5; ++i) af[5 + i] = at2[5 + i] = stage[i];
    const bool two = law->surface.eval != nullptr;
    at2[10] = two ? c->sigma_new : nullptr;  // one-stage laws: zeros (NULL inputs)
    at2[11] = two ? c->aux : nullptr;
    c->ress[0] = c->u;
    c->ress[c->n_res] = c->sigma_new;
    c->ress[c->n_res + 1] = c->aux;
    fop::real **rt = c->ress + 2 * c->n_res;
    rt[0] = c->tau_new;
    rt[1] = two ? nullptr : c->sigma_new;  // two stages: sigma comes from the surface
    rt[2] = c->x_next;
    *out = c;
    return FOP_OK;
}

int fop_controller_set_params(fop_controller *c, const double *p, int n_params) {
    fop::clear_last_error();
    if (!c) return fop::fail(FOP_ERR_NULL, "fop_controller_set_params: controller is NULL");
    int s = fop::law_params_check(c->law, p, n_params);
    if (s == FOP_OK) s = check_order(c, p);
    if (s != FOP_OK) return s;
    std::memcpy(c->p, p, sizeof(double) * c->np);
    choose_torque(c);
    sync_params(c);
    return FOP_OK;
}

int fop_controller_set_param(fop_controller *c, const char *name, const double *values,
                             int count) {
    fop::clear_last_error();
    if (!c || !name || !values)
        return fop::fail(FOP_ERR_NULL, "fop_controller_set_param: NULL argument");
    const fop_law_desc *d = c->law;
    const int j = fop_law_param_index(d, name);
    if (j < 0) {
        char names[512] = "";
        for (int k = 0; k < d->n_rows; ++k) {
            std::strncat(names, d->rows[k].name, sizeof names - std::strlen(names) - 1);
            if (k + 1 < d->n_rows) std::strncat(names, ", ", sizeof names - std::strlen(names) - 1);
        }
        return fop::fail(FOP_ERR_PARAM, "law %s has no parameter '%s'; it has %s", d->name,
                         name, names);
    }
    const fop_law_param &r = d->rows[j];
    if (count != 1 && count != r.size)
        return fop::fail(FOP_ERR_SIZE, "parameter %s takes 1 or %d values, %d given", r.name,
                         r.size, count);
    std::memcpy(c->p_next, c->p, sizeof(double) * c->np);
    for (int i = 0; i < r.size; ++i) c->p_next[r.offset + i] = values[count == 1 ? 0 : i];
    int s = fop::law_params_check(d, c->p_next, c->np);
    if (s == FOP_OK) s = check_order(c, c->p_next);
    if (s != FOP_OK) return s;
    std::memcpy(c->p, c->p_next, sizeof(double) * c->np);
    choose_torque(c);
    sync_params(c);
    return FOP_OK;
}

int fop_controller_get_params(const fop_controller *c, double *p, int n) {
    fop::clear_last_error();
    if (!c || !p) return fop::fail(FOP_ERR_NULL, "fop_controller_get_params: NULL argument");
    if (n < c->np)
        return fop::fail(FOP_ERR_SIZE, "fop_controller_get_params: %d values needed, %d given",
                         c->np, n);
    std::memcpy(p, c->p, sizeof(double) * c->np);
    return FOP_OK;
}

const fop_law_desc *fop_controller_law(const fop_controller *c) { return c ? c->law : nullptr; }

int fop_controller_set_applied_torque(fop_controller *c, const double *tau) {
    if (!c) return FOP_ERR_NULL;
    if (!tau) {
        c->error = "fop_controller_set_applied_torque: tau is NULL";
        return FOP_ERR_NULL;
    }
    if (!fop::all_finite(tau, c->nq)) {
        c->error = "fop_controller_set_applied_torque: tau contains NaN or Inf";
        return FOP_ERR_NONFINITE;
    }
    if (c->applied_torque)
        for (int i = 0; i < c->nq; ++i) c->x[i] = static_cast<fop::real>(tau[i]);
    return FOP_OK;
}

int fop_controller_state(const fop_controller *c, double *x, int n) {
    fop::clear_last_error();
    if (!c || (!x && c->n_state > 0))
        return fop::fail(FOP_ERR_NULL, "fop_controller_state: NULL argument");
    if (n < c->n_state)
        return fop::fail(FOP_ERR_SIZE, "fop_controller_state: %d values needed, %d given",
                         c->n_state, n);
    for (int i = 0; i < c->n_state; ++i) x[i] = c->x[i];
    return FOP_OK;
}

int fop_controller_kind_of(const fop_controller *c) { return c ? c->kind : -1; }

const fop_robot *fop_controller_robot(const fop_controller *c) { return c ? c->robot : nullptr; }

#if defined(FOPTSMC_REAL_FLOAT)
}  // extern "C"

namespace {

// The single-precision build's step (real.hpp): the checks of the double build's on inputs
// of type T (double: fop_controller_step; float: fop_controller_step_real), the inputs
// converted to float once, the stages in float, the outputs converted back.
inline std::uint64_t bad_value(double x) { return fop::nonfinite_bit(x); }
inline std::uint64_t bad_value(float x) { return fop::nonfinite_bit_f(x); }

template <typename T>
int step_generic(fop_controller *c, const T *q, const T *qd, const T *q_des, const T *qd_des,
                 const T *qdd_des, T *tau, T *sigma) {
    if (!c) return FOP_ERR_NULL;
    const struct {
        const T *v;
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
    const int n = c->nq;
    std::uint64_t bad = 0;
    for (int k = 0; k < 5; ++k)
        for (int i = 0; i < n; ++i) bad |= bad_value(inputs[k].v[i]);
    if (bad)
        for (const auto &in : inputs) {
            std::uint64_t b = 0;
            for (int i = 0; i < n; ++i) b |= bad_value(in.v[i]);
            if (b) {
                c->error = in.nonfinite_msg;
                return FOP_ERR_NONFINITE;
            }
        }
    if (!tau) {
        c->error = "fop_controller_step: tau is NULL";
        return FOP_ERR_NULL;
    }
    if (sigma && sigma < tau + n && tau < sigma + n) {
        c->error = "fop_controller_step: tau and sigma overlap (give separate buffers)";
        return FOP_ERR_CONFIG;
    }
    const fop::real *in[5];
    for (int k = 0; k < 5; ++k) {
        if constexpr (std::is_same_v<T, fop::real>) {
            in[k] = inputs[k].v;
        } else {
            fop::real *dst = c->in_real + k * n;
            for (int i = 0; i < n; ++i) dst[i] = static_cast<fop::real>(inputs[k].v[i]);
            in[k] = dst;
        }
    }
    const fop_law_desc *d = c->law;
    long long *iw = c->ws.iw();
    fop::real *w = reinterpret_cast<fop::real *>(c->ws.w());  // sized for doubles: enough
    for (int stage = 0; stage < 3; ++stage) {
        const fop::real **a = c->args + stage * c->n_arg;
        for (int k = 0; k < 5; ++k) a[k] = in[k];
    }
    if (c->channels > 0) {
        if (fop::eval_of(d->signal)(c->args, c->ress, iw, w, 0) != 0) {
            c->error = c->msg_signal;
            return FOP_ERR_GENERATED;
        }
        c->frac.evaluate(c->u, c->d_alpha, c->uses_d1alpha ? c->d_1alpha : nullptr);
    }
    if (d->surface.eval &&
        fop::eval_of(d->surface)(c->args + c->n_arg, c->ress + c->n_res, iw, w, 0) != 0) {
        c->error = c->msg_surface;
        return FOP_ERR_GENERATED;
    }
    if (fop::eval_of(*c->torque)(c->args + 2 * c->n_arg, c->ress + 2 * c->n_res, iw, w, 0) != 0) {
        c->error = c->msg_torque;
        return FOP_ERR_GENERATED;
    }
    std::uint64_t bad_out = 0;
    for (int i = 0; i < n; ++i)
        bad_out |= fop::nonfinite_bit_f(c->tau_new[i]) | fop::nonfinite_bit_f(c->sigma_new[i]);
    if (bad_out) {
        c->error = "fop_controller_step: the law produced a non-finite torque (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    std::uint64_t bad_x = 0;
    for (int i = 0; i < c->n_state; ++i) bad_x |= fop::nonfinite_bit_f(c->x_next[i]);
    if (bad_x) {
        c->error = c->msg_state;
        return FOP_ERR_NUMERIC;
    }
    if (c->channels > 0) c->frac.commit();
    for (int i = 0; i < c->n_state; ++i) c->x[i] = c->x_next[i];
    for (int i = 0; i < n; ++i) tau[i] = static_cast<T>(c->tau_new[i]);
    if (sigma)
        for (int i = 0; i < n; ++i) sigma[i] = static_cast<T>(c->sigma_new[i]);
    c->error = "";
    return FOP_OK;
}

}  // namespace

namespace fop {
int controller_step_real(fop_controller *c, const real *q, const real *qd, const real *q_des,
                         const real *qd_des, const real *qdd_des, real *tau, real *sigma) {
    return step_generic<real>(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
}
}  // namespace fop

extern "C" {

int fop_controller_step(fop_controller *c, const double *q, const double *qd,
                        const double *q_des, const double *qd_des, const double *qdd_des,
                        double *tau, double *sigma) {
    return step_generic<double>(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
}

#else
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
    const fop_law_desc *d = c->law;
    long long *iw = c->ws.iw();
    double *w = c->ws.w();
    for (int stage = 0; stage < 3; ++stage) {
        const double **a = c->args + stage * c->n_arg;
        a[0] = q;
        a[1] = qd;
        a[2] = q_des;
        a[3] = qd_des;
        a[4] = qdd_des;
    }
    if (c->channels > 0) {
        if (d->signal.eval(c->args, c->ress, iw, w, 0) != 0) {
            c->error = c->msg_signal;
            return FOP_ERR_GENERATED;
        }
        c->frac.evaluate(c->u, c->d_alpha, c->uses_d1alpha ? c->d_1alpha : nullptr);
    }
    // Two generated stages for FoPtSMC (sigma and the powers, then tau), one for others.
    if (d->surface.eval &&
        d->surface.eval(c->args + c->n_arg, c->ress + c->n_res, iw, w, 0) != 0) {
        c->error = c->msg_surface;
        return FOP_ERR_GENERATED;
    }
    if (c->torque->eval(c->args + 2 * c->n_arg, c->ress + 2 * c->n_res, iw, w, 0) != 0) {
        c->error = c->msg_torque;
        return FOP_ERR_GENERATED;
    }
    std::uint64_t bad_out = 0;
    for (int i = 0; i < n; ++i)
        bad_out |= fop::nonfinite_bit(c->tau_new[i]) | fop::nonfinite_bit(c->sigma_new[i]);
    if (bad_out) {
        c->error = "fop_controller_step: the law produced a non-finite torque (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    if (!fop::all_finite(c->x_next, c->n_state)) {
        c->error = c->msg_state;
        return FOP_ERR_NUMERIC;
    }
    if (c->channels > 0) c->frac.commit();
    for (int i = 0; i < c->n_state; ++i) c->x[i] = c->x_next[i];
    for (int i = 0; i < n; ++i) tau[i] = c->tau_new[i];
    if (sigma)
        for (int i = 0; i < n; ++i) sigma[i] = c->sigma_new[i];
    c->error = "";
    return FOP_OK;
}

#endif

void fop_controller_reset(fop_controller *c) {
    if (!c) return;
    if (c->channels > 0) c->frac.reset();
    for (int i = 0; i < c->n_state; ++i) c->x[i] = static_cast<fop::real>(c->law->state_init);
    c->error = "";
}

void fop_controller_destroy(fop_controller *c) {
    if (!c) return;
    std::free(c->block);
#if defined(FOPTSMC_REAL_FLOAT)
    std::free(c->rblock);
#endif
    std::free(c->args);
    std::free(c->ress);
    c->~fop_controller();
    std::free(c);
}

double fop_controller_dt(const fop_controller *c) { return c ? c->dt : 0.0; }

const char *fop_controller_error(const fop_controller *c) {
    return c ? c->error : "NULL controller";
}

}  // extern "C"
