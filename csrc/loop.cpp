// Fixed-rate closed loop: controller at 1/dt (zero-order hold) on a desired trajectory,
// plant integrated by RK4 with `substeps` steps per controller period, for any robot.
#include <cmath>
#include <cstdio>
#include <new>

#include "controller.hpp"
#include "loop.hpp"
#include "loop_core.hpp"
#include "plant.hpp"
#include "status.hpp"
#include "trajectory.hpp"

namespace fop {

int check_loop_objects(const char *fn, const fop_controller *c, const fop_plant *p,
                       const fop_trajectory *requested, const double *q0, const double *qd0,
                       const fop_trajectory **tr) {
    if (p && p->robot->nq != c->nq)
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

namespace {

bool log_any(const fop_log &lg) {
    return lg.t || lg.q || lg.qd || lg.q_des || lg.qd_des || lg.e || lg.tau || lg.sigma ||
           lg.tau_command;
}

// Samples due for logging among k0 .. k0 + m - 1 (k % every == 0).
long long due(long long k0, long long m, long long every) {
    if (m <= 0) return 0;
    // First multiple >= k0, as an index; not (k0 + every - 1) / every, which overflows
    // (undefined behaviour) for every near LLONG_MAX (found by UBSan, issue 21).
    const long long first = k0 / every + (k0 % every != 0);
    const long long last = (k0 + m - 1) / every;         // last multiple <= k0 + m - 1
    return last >= first ? last - first + 1 : 0;
}

void write_sample(const fop::LoopCore &L, const fop_log &lg, long long j) {
    const int nq = L.nq;
    const long long r = nq * j;
    if (lg.t) lg.t[j] = L.t;
    for (int i = 0; i < nq; ++i) {
        if (lg.q) lg.q[r + i] = L.q[i];
        if (lg.qd) lg.qd[r + i] = L.qd[i];
        if (lg.q_des) lg.q_des[r + i] = L.q_des[i];
        if (lg.qd_des) lg.qd_des[r + i] = L.qd_des[i];
        if (lg.e) lg.e[r + i] = L.q[i] - L.q_des[i];
        if (lg.tau) lg.tau[r + i] = L.tau[i];
        if (lg.tau_command) lg.tau_command[r + i] = L.tau_cmd[i];
        if (lg.sigma) lg.sigma[r + i] = L.sigma[i];
    }
}

// Process up to m samples of L, logging into lg from index 0.  *done / *written: samples
// processed / logged (valid on error too).  Returns the status; L.stage says what failed.
int run_samples(fop::LoopCore &L, long long every, long long m, fop_log *log, long long *done,
                long long *written) {
    fop_log none{};
    fop_log &lg = log ? *log : none;
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) lg.saturated[i] = 0;
    *done = *written = 0;
    const long long end = L.k + m < L.n ? L.k + m : L.n;
    while (L.k < end) {
        int s = fop::loop_core_control(L);
        if (s != FOP_OK) {
            fop_monitor_mark_failed(lg.monitor);
            return s;
        }
        for (int i = 0; i < L.nq; ++i) lg.saturated[i] += L.saturated[i];
        if (lg.monitor) fop::loop_core_monitor(L, lg.monitor);
        if (L.k % every == 0) write_sample(L, lg, (*written)++);
        ++*done;
        s = fop::loop_core_integrate(L);
        if (s != FOP_OK) {
            fop_monitor_mark_failed(lg.monitor);
            return s;
        }
    }
    return FOP_OK;
}

int check_config(const char *fn, const fop_loop_config *cfg, double dt, long long *steps) {
    if (cfg->log_every < 1)
        return fop::fail(FOP_ERR_CONFIG, "%s: log_every = %lld must be >= 1 "
                         "(fop_loop_config_default sets 1)", fn, cfg->log_every);
    *steps = fop_loop_steps(cfg, dt);
    if (*steps < 0)
        return fop::fail(FOP_ERR_CONFIG, "%s: t_final = %g must be finite and >= 0 (and "
                         "t_final / dt <= 1e12)", fn, cfg->t_final);
    return FOP_OK;
}

int run_loop(const char *fn, fop_controller *c, fop_plant *p, const fop_plant_ops *ops,
             const fop_loop_config *cfg, fop_log *log, long long *n_written) {
    long long n = 0;
    int s = check_config(fn, cfg, c->dt, &n);
    if (s != FOP_OK) return s;
    const long long logged = due(0, n, cfg->log_every);
    if (log && log_any(*log) && log->capacity < logged)
        return fop::fail(FOP_ERR_SIZE, "%s: log capacity %lld < %lld samples", fn,
                         log->capacity, logged);
    fop::LoopCore L;
    s = fop::loop_core_init(L, fn, c, p, cfg->trajectory, cfg->q0, cfg->qd0, cfg->substeps,
                            cfg->io, n, ops);
    if (s != FOP_OK) return s;
    if (log) {
        s = fop::loop_core_check_monitor(fn, L, log->monitor);
        if (s != FOP_OK) return s;
        fop_monitor_reset(log->monitor);  // a fresh run from t = 0
    }
    long long done = 0, written = 0;
    s = run_samples(L, cfg->log_every, n, log, &done, &written);
    if (n_written) *n_written = written;
    if (s != FOP_OK) return fop::fail(s, "%s: at t = %g: %s", fn, L.t, L.stage);
    return FOP_OK;
}

}  // namespace

struct fop_loop {
    fop::LoopCore core;
    long long log_every = 1;
    bool failed = false;
    char error[256] = "";
};

extern "C" {

void fop_loop_config_default(fop_loop_config *cfg) {
    if (!cfg) return;
    *cfg = fop_loop_config{};
    cfg->t_final = 10.0;
    cfg->substeps = 1;
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) {
        cfg->q0[i] = i < 3 ? -0.2 : 0.0;  // Table 1
        cfg->qd0[i] = 0.0;                // not given in the paper
    }
    cfg->trajectory = nullptr;  // the paper's
    cfg->log_every = 1;
    // cfg->io: all zero (no torque limit, exact measurements).
}

long long fop_loop_steps(const fop_loop_config *cfg, double dt) {
    if (!cfg || !std::isfinite(cfg->t_final) || !(cfg->t_final >= 0.0) || !std::isfinite(dt) ||
        !(dt > 0.0))
        return -1;
    const double ratio = cfg->t_final / dt;
    if (!(ratio <= 1e12)) return -1;
    return std::llround(ratio) + 1;
}

long long fop_loop_samples(const fop_loop_config *cfg, double dt) {
    const long long n = fop_loop_steps(cfg, dt);
    if (n < 0 || cfg->log_every < 1) return -1;
    return due(0, n, cfg->log_every);
}

int fop_loop_run(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, fop_log *log,
                 long long *n_written) {
    fop::clear_last_error();
    if (n_written) *n_written = 0;
    if (!c || !p || !cfg) return fop::fail(FOP_ERR_NULL, "fop_loop_run: c, p or cfg is NULL");
    return run_loop("fop_loop_run", c, p, nullptr, cfg, log, n_written);
}

int fop_loop_run_ops(fop_controller *c, const fop_plant_ops *plant, const fop_loop_config *cfg,
                     fop_log *log, long long *n_written) {
    fop::clear_last_error();
    if (n_written) *n_written = 0;
    if (!c || !plant || !cfg)
        return fop::fail(FOP_ERR_NULL, "fop_loop_run_ops: c, plant or cfg is NULL");
    return run_loop("fop_loop_run_ops", c, nullptr, plant, cfg, log, n_written);
}

namespace {

int create_loop(const char *fn, fop_controller *c, fop_plant *p, const fop_plant_ops *ops,
                const fop_loop_config *cfg, fop_loop **out) {
    long long n = 0;
    int s = check_config(fn, cfg, c->dt, &n);
    if (s != FOP_OK) return s;
    fop_loop *l = new (std::nothrow) fop_loop();
    if (!l) return fop::fail(FOP_ERR_NOMEM, "%s: cannot allocate the loop", fn);
    s = fop::loop_core_init(l->core, fn, c, p, cfg->trajectory, cfg->q0, cfg->qd0,
                            cfg->substeps, cfg->io, n, ops);
    if (s != FOP_OK) {
        delete l;
        return s;
    }
    l->log_every = cfg->log_every;
    *out = l;
    return FOP_OK;
}

}  // namespace

int fop_loop_create(fop_controller *c, fop_plant *p, const fop_loop_config *cfg,
                    fop_loop **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_loop_create: out is NULL");
    *out = nullptr;
    if (!c || !p || !cfg) return fop::fail(FOP_ERR_NULL, "fop_loop_create: c, p or cfg is NULL");
    return create_loop("fop_loop_create", c, p, nullptr, cfg, out);
}

int fop_loop_create_ops(fop_controller *c, const fop_plant_ops *plant,
                        const fop_loop_config *cfg, fop_loop **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_loop_create_ops: out is NULL");
    *out = nullptr;
    if (!c || !plant || !cfg)
        return fop::fail(FOP_ERR_NULL, "fop_loop_create_ops: c, plant or cfg is NULL");
    return create_loop("fop_loop_create_ops", c, nullptr, plant, cfg, out);
}

int fop_loop_advance(fop_loop *l, long long max_samples, fop_log *log, long long *n_done,
                     long long *n_written) {
    if (n_done) *n_done = 0;
    if (n_written) *n_written = 0;
    if (!l) return FOP_ERR_NULL;
    if (l->failed) return FOP_ERR_CONFIG;  // the failure's message stays in l->error
    if (max_samples < 0) {
        std::snprintf(l->error, sizeof l->error,
                      "fop_loop_advance: max_samples = %lld must be >= 0", max_samples);
        return FOP_ERR_CONFIG;
    }
    fop::LoopCore &L = l->core;
    if (log && log->monitor && fop_monitor_nq(log->monitor) != L.nq) {
        std::snprintf(l->error, sizeof l->error,
                      "fop_loop_advance: the monitor is for %d joints, the loop has %d",
                      fop_monitor_nq(log->monitor), L.nq);
        return FOP_ERR_ROBOT;
    }
    const long long m = max_samples < L.n - L.k ? max_samples : L.n - L.k;
    const long long need = due(L.k, m, l->log_every);
    if (log && log_any(*log) && log->capacity < need) {
        std::snprintf(l->error, sizeof l->error,
                      "fop_loop_advance: log capacity %lld < %lld samples due in the chunk",
                      log->capacity, need);
        return FOP_ERR_SIZE;
    }
    long long done = 0, written = 0;
    const int s = run_samples(L, l->log_every, m, log, &done, &written);
    if (n_done) *n_done = done;
    if (n_written) *n_written = written;
    if (s != FOP_OK) {
        l->failed = true;
        std::snprintf(l->error, sizeof l->error, "fop_loop_advance: at t = %g: %s", L.t,
                      L.stage);
        return s;
    }
    l->error[0] = '\0';
    return FOP_OK;
}

long long fop_loop_position(const fop_loop *l) { return l ? l->core.k : -1; }

long long fop_loop_length(const fop_loop *l) { return l ? l->core.n : -1; }

int fop_loop_state(const fop_loop *l, double *t, double *q, double *qd) {
    if (!l) return FOP_ERR_NULL;
    const fop::LoopCore &L = l->core;
    const long long k = L.k < L.n ? L.k : L.n - 1;
    if (t) *t = static_cast<double>(k) * L.dt;
    for (int i = 0; i < L.nq; ++i) {
        if (q) q[i] = L.q[i];
        if (qd) qd[i] = L.qd[i];
    }
    return FOP_OK;
}

int fop_loop_failed(const fop_loop *l) { return l && l->failed ? 1 : 0; }

void fop_loop_destroy(fop_loop *l) { delete l; }

const char *fop_loop_error(const fop_loop *l) { return l ? l->error : "NULL loop"; }

}  // extern "C"
