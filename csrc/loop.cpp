// Fixed-rate closed loop: controller at 1/dt (zero-order hold) on the paper's trajectory,
// plant integrated by RK4 with `substeps` steps per controller period.
#include <cmath>

#include "controller.hpp"
#include "plant.hpp"
#include "status.hpp"

extern "C" {

void fop_loop_config_default(fop_loop_config *cfg) {
    if (!cfg) return;
    cfg->t_final = 10.0;
    cfg->substeps = 1;
    for (int i = 0; i < 3; ++i) {
        cfg->q0[i] = -0.2;  // Table 1
        cfg->qd0[i] = 0.0;  // not given in the paper
    }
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
    if (cfg->substeps < 1)
        return fop::fail(FOP_ERR_CONFIG, "fop_loop_run: substeps = %d must be >= 1",
                         cfg->substeps);
    if (!fop::all_finite(cfg->q0, 3) || !fop::all_finite(cfg->qd0, 3))
        return fop::fail(FOP_ERR_NONFINITE, "fop_loop_run: q0 or qd0 contains NaN or Inf");
    fop_log none = {0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    const fop_log &lg = log ? *log : none;
    const bool any =
        lg.t || lg.q || lg.qd || lg.q_des || lg.qd_des || lg.e || lg.tau || lg.sigma;
    if (any && lg.capacity < n)
        return fop::fail(FOP_ERR_SIZE, "fop_loop_run: log capacity %lld < %lld samples",
                         lg.capacity, n);

    fop_controller_reset(c);
    double q[3], qd[3];
    for (int i = 0; i < 3; ++i) {
        q[i] = cfg->q0[i];
        qd[i] = cfg->qd0[i];
    }
    const double h = dt / cfg->substeps;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * dt;
        double q_des[3], qd_des[3], qdd_des[3], tau[3], sigma[3];
        if (fop::paper_trajectory(t, q_des, qd_des, qdd_des) != FOP_OK)
            return fop::fail(FOP_ERR_GENERATED, "fop_loop_run: trajectory failed at t = %g", t);
        int s = fop_controller_step(c, q, qd, q_des, qd_des, qdd_des, tau, sigma);
        if (s != FOP_OK)
            return fop::fail(s, "fop_loop_run: at t = %g: %s", t, fop_controller_error(c));
        const long long r = 3 * k;
        if (lg.t) lg.t[k] = t;
        for (int i = 0; i < 3; ++i) {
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
                s = fop::plant_rk4(p, q, qd, tau, h);
                if (s != FOP_OK)
                    return fop::fail(s, "fop_loop_run: at t = %g: %s", t, p->error);
            }
        }
    }
    return FOP_OK;
}

}  // extern "C"
