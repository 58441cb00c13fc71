// Fixed-rate closed loop: controller at 1/dt (zero-order hold) on a desired trajectory,
// plant integrated by RK4 with `substeps` steps per controller period, for any robot.
#include <cmath>

#include "controller.hpp"
#include "loop.hpp"
#include "plant.hpp"
#include "status.hpp"
#include "trajectory.hpp"

namespace fop {

int check_loop_objects(const char *fn, const fop_controller *c, const fop_plant *p,
                       const fop_trajectory *requested, const double *q0, const double *qd0,
                       const fop_trajectory **tr) {
    if (p->robot->nq != c->nq)
        return fail(FOP_ERR_ROBOT, "%s: the controller is for %s (%d joints), the plant for %s "
                    "(%d joints)", fn, c->robot->desc->name, c->nq, p->robot->desc->name,
                    p->robot->nq);
    *tr = requested ? requested : fop_trajectory_paper();
    if ((*tr)->nq != c->nq)
        return fail(FOP_ERR_ROBOT, "%s: the trajectory has %d joints, the robot %s %d%s", fn,
                    (*tr)->nq, c->robot->desc->name, c->nq,
                    requested ? "" : " (no trajectory given: the paper's is for 3 joints)");
    if (!all_finite(q0, c->nq) || !all_finite(qd0, c->nq))
        return fail(FOP_ERR_NONFINITE, "%s: q0 or qd0 contains NaN or Inf", fn);
    return FOP_OK;
}

}  // namespace fop

extern "C" {

void fop_loop_config_default(fop_loop_config *cfg) {
    if (!cfg) return;
    cfg->t_final = 10.0;
    cfg->substeps = 1;
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) {
        cfg->q0[i] = i < 3 ? -0.2 : 0.0;  // Table 1
        cfg->qd0[i] = 0.0;                // not given in the paper
    }
    cfg->trajectory = nullptr;  // the paper's
}

long long fop_loop_samples(const fop_loop_config *cfg, double dt) {
    if (!cfg || !std::isfinite(cfg->t_final) || !(cfg->t_final >= 0.0) || !std::isfinite(dt) ||
        !(dt > 0.0))
        return -1;
    const double ratio = cfg->t_final / dt;
    if (!(ratio <= 1e12)) return -1;
    return std::llround(ratio) + 1;
}

int fop_loop_run(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, fop_log *log,
                 long long *n_written) {
    fop::clear_last_error();
    if (n_written) *n_written = 0;
    if (!c || !p || !cfg) return fop::fail(FOP_ERR_NULL, "fop_loop_run: c, p or cfg is NULL");
    const double dt = c->dt;
    const long long n = fop_loop_samples(cfg, dt);
    if (n < 0)
        return fop::fail(FOP_ERR_CONFIG, "fop_loop_run: t_final = %g must be finite and >= 0",
                         cfg->t_final);
    if (cfg->substeps < 1 || cfg->substeps > FOP_MAX_SUBSTEPS)
        return fop::fail(FOP_ERR_CONFIG, "fop_loop_run: substeps = %d must lie in [1, %d]",
                         cfg->substeps, FOP_MAX_SUBSTEPS);
    const fop_trajectory *tr = nullptr;
    int s = fop::check_loop_objects("fop_loop_run", c, p, cfg->trajectory, cfg->q0, cfg->qd0,
                                    &tr);
    if (s != FOP_OK) return s;
    fop_log none = {0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    const fop_log &lg = log ? *log : none;
    const bool any =
        lg.t || lg.q || lg.qd || lg.q_des || lg.qd_des || lg.e || lg.tau || lg.sigma;
    if (any && lg.capacity < n)
        return fop::fail(FOP_ERR_SIZE, "fop_loop_run: log capacity %lld < %lld samples",
                         lg.capacity, n);

    fop_controller_reset(c);
    p->t = 0.0;
    const int nq = c->nq;
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], q_des[FOP_MAX_JOINTS],
        qd_des[FOP_MAX_JOINTS], qdd_des[FOP_MAX_JOINTS], tau[FOP_MAX_JOINTS],
        sigma[FOP_MAX_JOINTS];
    for (int i = 0; i < nq; ++i) {
        q[i] = cfg->q0[i];
        qd[i] = cfg->qd0[i];
    }
    const double h = dt / cfg->substeps;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * dt;
        if (fop::trajectory_eval(tr, t, q_des, qd_des, qdd_des) != FOP_OK ||
            !fop::all_finite(q_des, nq) || !fop::all_finite(qd_des, nq) ||
            !fop::all_finite(qdd_des, nq))
            return fop::fail(FOP_ERR_NUMERIC, "fop_loop_run: trajectory failed at t = %g", t);
        s = fop_controller_step(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
        if (s != FOP_OK)
            return fop::fail(s, "fop_loop_run: at t = %g: %s", t, fop_controller_error(c));
        const long long r = nq * k;
        if (lg.t) lg.t[k] = t;
        for (int i = 0; i < nq; ++i) {
            if (lg.q) lg.q[r + i] = q[i];
            if (lg.qd) lg.qd[r + i] = qd[i];
            if (lg.q_des) lg.q_des[r + i] = q_des[i];
            if (lg.qd_des) lg.qd_des[r + i] = qd_des[i];
            if (lg.e) lg.e[r + i] = q[i] - q_des[i];
            if (lg.tau) lg.tau[r + i] = tau[i];
            if (lg.sigma) lg.sigma[r + i] = sigma[i];
        }
        if (n_written) *n_written = k + 1;
        if (k + 1 < n) {
            for (int j = 0; j < cfg->substeps; ++j) {
                s = fop::plant_rk4(p, t + j * h, q, qd, tau, h);
                if (s != FOP_OK)
                    return fop::fail(s, "fop_loop_run: at t = %g: %s", t, p->error);
            }
            p->t = t + dt;
        }
    }
    return FOP_OK;
}

}  // extern "C"
