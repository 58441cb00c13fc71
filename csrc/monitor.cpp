// The guarantee monitor (fop_monitor in foptsmc.h, docs/monitor.md): per joint, over the
// samples a loop feeds it, what the predefined-time argument of the paper needs -- sigma in
// its layer by t0 + T2 (eq. 28) and kept there, |e| inside the band after t0 + T1 + T2
// (eq. 20), the command within the torque limits, no divergence -- and the verdict.
//
// Real-time C++: no exceptions, RTTI, heap after create, stdio or thread-local state in
// update and the getters (the message is built with plain character copies), so that it
// builds for a Cortex-M like the rest of the step path.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include "controller.hpp"
#include "robot.hpp"
#include "status.hpp"
#include "trajectory.hpp"

struct fop_monitor {
    int nq = 0;
    const char *const *names = nullptr;  // the robot's joint names (NULL: "joint<i>")
    // Settings (fixed at create).
    double t0 = 0, t1 = 0, t2 = 0, t_sigma = 0, t_band = 0;
    double layer = 0, tolerance = 1, band = 1e-4, diverged_bands = 100;
    double stay = 0;  // tolerance x layer
    bool limited = false;
    double limit[FOP_MAX_JOINTS] = {};
    double limit_tol[FOP_MAX_JOINTS] = {};  // limit x (1 + kSaturationRtol)
    // Accumulated over the samples.
    long long samples = 0, window_samples = 0;
    double t_last = -1;
    bool nonfinite = false, failed = false;
    int reached = 0;  // joints whose sigma has reached its layer in the window
    double reached_at[FOP_MAX_JOINTS], sigma_after[FOP_MAX_JOINTS], e_after[FOP_MAX_JOINTS],
        edot_after[FOP_MAX_JOINTS], e_max[FOP_MAX_JOINTS], e_t0[FOP_MAX_JOINTS],
        cmd_peak[FOP_MAX_JOINTS], speed[FOP_MAX_JOINTS], q_lo[FOP_MAX_JOINTS],
        q_hi[FOP_MAX_JOINTS];
    long long sat[FOP_MAX_JOINTS], sat_total[FOP_MAX_JOINTS];
    bool on_surface[FOP_MAX_JOINTS];
    mutable char message[512] = "";
};

namespace {

constexpr double kDefaultBand = 1e-4;          // rad (tests/test_c_vs_python.py's bound)
constexpr double kSignLayerPeriods = 10.0;     // sign(sigma)'s layer: 10 phi1 dt
constexpr double kDefaultDivergedBands = 100;  // "diverged": above 100 bands and e(t0)
// After t0 + T2 sigma must stay within 2 layers: a hysteresis over the reaching test, so
// that chattering at the layer's edge is not a departure (docs/monitor.md: the sliding runs
// measured stay within 0.24-1.03 layers, the joints that leave do so by 5.6-800 layers).
constexpr double kDefaultLayerTolerance = 2.0;
// A command within this relative distance of its limit is at the limit, not beyond it: a
// law that commands its limit exactly (the TDE laws' tau_max) lands 1-2 ulp on either side
// by rounding (measured 2.2e-16 to 4.4e-16 above on the xArm7 and Panda), and the loop's
// clip then changes the torque by as much.  Real saturation is many orders larger.
constexpr double kSaturationRtol = 1e-12;

void clear(fop_monitor &m) {
    m.samples = m.window_samples = 0;
    m.t_last = -1.0;
    m.nonfinite = m.failed = false;
    m.reached = 0;
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) {
        m.reached_at[i] = m.sigma_after[i] = m.e_after[i] = m.edot_after[i] = -1.0;
        m.e_max[i] = m.e_t0[i] = m.cmd_peak[i] = -1.0;
        m.speed[i] = 0.0;
        m.q_lo[i] = m.q_hi[i] = 0.0;
        m.sat[i] = m.sat_total[i] = 0;
        m.on_surface[i] = false;
    }
    m.message[0] = '\0';
}

// --- Declared bounds.  Today a table of the laws that share the paper's surface (eq. 6)
// and reaching law (eq. 10), keyed by name; a law descriptor that declares its own bound
// would replace the lookup (the monitor asks only for T1, T2 and the layer).
int foptsmc_bound(const char *fn, const fop_law_desc *law, const double *p, int nq, double dt,
                  double *t1, double *t2, double *layer) {
    fop_foptsmc_params fp;
    fop_foptsmc_params_default(&fp);
    const struct {
        const char *name;
        double *field;
    } rows[] = {{"a1", &fp.a1},     {"a2", &fp.a2},       {"a3", &fp.a3},
                {"b1", &fp.b1},     {"b2", &fp.b2},       {"eta", &fp.eta},
                {"mu", &fp.mu},     {"alpha", &fp.alpha}, {"phi1", &fp.phi1},
                {"phi2", &fp.phi2}, {"phi3", &fp.phi3},   {"e_min", &fp.e_min},
                {"boundary_layer", &fp.boundary_layer}, {"error_layer", &fp.error_layer}};
    for (const auto &r : rows) {
        const int row = fop_law_param_index(law, r.name);
        if (row < 0 || law->rows[row].size != 1)
            return fop::fail(FOP_ERR_CONFIG, "%s: law %s has no scalar row %s: it declares no "
                             "FoPtSMC bound", fn, law->name, r.name);
        *r.field = p ? p[law->rows[row].offset] : law->rows[row].default_value;
    }
    double a = 0, b = 0;
    const int s = fop_foptsmc_predefined_time_bound(&fp, nq, &a, &b);  // eq. (20), (28)
    if (s != FOP_OK) return s;
    *t1 = a;
    *t2 = b;
    *layer = fp.boundary_layer > 0 ? fp.boundary_layer : kSignLayerPeriods * fp.phi1 * dt;
    return FOP_OK;
}

using BoundFn = int (*)(const char *, const fop_law_desc *, const double *, int, double,
                        double *, double *, double *);
struct Declared {
    const char *law;
    BoundFn bound;
};
constexpr Declared kDeclared[] = {{"foptsmc", foptsmc_bound},
                                  {"foptsmc_tde", foptsmc_bound},
                                  {"foptsmc_tde_hybrid", foptsmc_bound}};

int declared_bound(const char *fn, const fop_law_desc *law, const double *p, int n_params,
                   int nq, double dt, double *t1, double *t2, double *layer) {
    if (!law) return fop::fail(FOP_ERR_NULL, "%s: law is NULL", fn);
    if (p && n_params != law->n_values)
        return fop::fail(FOP_ERR_SIZE, "%s: %d parameter values given, law %s has %d", fn,
                         n_params, law->name, law->n_values);
    if (!std::isfinite(dt) || !(dt > 0))
        return fop::fail(FOP_ERR_DT, "%s: dt = %g must be positive and finite", fn, dt);
    if (nq < 1 || nq > FOP_MAX_JOINTS)
        return fop::fail(FOP_ERR_CONFIG, "%s: nq = %d must lie in [1, %d]", fn, nq,
                         FOP_MAX_JOINTS);
    if (p) {
        const int s = fop::law_params_check(law, p, n_params);
        if (s != FOP_OK) return s;
    }
    for (const auto &d : kDeclared)
        if (law->name && std::strcmp(law->name, d.law) == 0)
            return d.bound(fn, law, p, nq, dt, t1, t2, layer);
    return fop::fail(FOP_ERR_CONFIG, "%s: law %s declares no predefined-time bound (the "
                     "monitored laws: foptsmc, foptsmc_tde, foptsmc_tde_hybrid)", fn,
                     law->name ? law->name : "(unnamed)");
}

// Character copies for the message (no stdio on the step path).
struct Text {
    char *buf;
    int cap, len;
    bool full;
    void put(const char *s) {
        while (*s && !full) {
            if (len >= cap - 4) {  // room for "..." and the terminator
                buf[len++] = '.';
                buf[len++] = '.';
                buf[len++] = '.';
                full = true;
                break;
            }
            buf[len++] = *s++;
        }
        buf[len] = '\0';
    }
    void put_int(int v) {
        char digits[12];
        int n = 0;
        do {
            digits[n++] = static_cast<char>('0' + v % 10);
            v /= 10;
        } while (v > 0 && n < 11);
        char s[12];
        for (int i = 0; i < n; ++i) s[i] = digits[n - 1 - i];
        s[n] = '\0';
        put(s);
    }
};

constexpr int kFlags[] = {FOP_MONITOR_SIGMA_LATE, FOP_MONITOR_LEFT_LAYER,
                          FOP_MONITOR_BAND_MISSED, FOP_MONITOR_SATURATED,
                          FOP_MONITOR_DIVERGED};

int joint_reasons(const fop_monitor &m, int i) {
    int r = 0;
    const double at = m.reached_at[i];
    if ((at < 0 && m.t_last >= m.t_sigma) || at > m.t_sigma) r |= FOP_MONITOR_SIGMA_LATE;
    if (m.sigma_after[i] > m.stay) r |= FOP_MONITOR_LEFT_LAYER;
    if (m.e_after[i] >= m.band) r |= FOP_MONITOR_BAND_MISSED;
    if (m.sat[i] > 0) r |= FOP_MONITOR_SATURATED;
    const double ref = m.e_t0[i] > m.diverged_bands * m.band ? m.e_t0[i]
                                                             : m.diverged_bands * m.band;
    if (m.nonfinite || m.failed || m.e_after[i] > ref) r |= FOP_MONITOR_DIVERGED;
    return r;
}

int run_reasons(const fop_monitor &m) {
    int r = m.t_last >= m.t_band ? 0 : FOP_MONITOR_TOO_SHORT;
    for (int i = 0; i < m.nq; ++i) r |= joint_reasons(m, i);
    return r;
}

}  // namespace

extern "C" {

void fop_monitor_config_default(fop_monitor_config *cfg) {
    if (!cfg) return;
    *cfg = fop_monitor_config{};
    cfg->t0 = 0.0;
    cfg->band = kDefaultBand;
    cfg->sigma_layer = 0.0;
    cfg->layer_tolerance = kDefaultLayerTolerance;
    cfg->diverged_bands = kDefaultDivergedBands;
    cfg->torque_limit = nullptr;
}

int fop_law_declared_bound(const fop_law_desc *law, const double *p, int n_params, int nq,
                           double dt, double *t1, double *t2, double *layer) {
    fop::clear_last_error();
    double a = 0, b = 0, l = 0;
    const int s = declared_bound("fop_law_declared_bound", law, p, n_params, nq, dt, &a, &b, &l);
    if (s != FOP_OK) return s;
    if (t1) *t1 = a;
    if (t2) *t2 = b;
    if (layer) *layer = l;
    return FOP_OK;
}

double fop_monitor_task_start(const fop_trajectory *tr) {
    return tr && tr->kind == fop_trajectory::kSmoothStart ? tr->h : 0.0;
}

int fop_monitor_create(const fop_robot *robot, const fop_law_desc *law, const double *p,
                       int n_params, double dt, const fop_monitor_config *cfg,
                       fop_monitor **out) {
    fop::clear_last_error();
    const char *fn = "fop_monitor_create";
    if (!out) return fop::fail(FOP_ERR_NULL, "%s: out is NULL", fn);
    *out = nullptr;
    robot = fop::robot_or_default(robot);
    if (!law) return fop::fail(FOP_ERR_NULL, "%s: law is NULL", fn);
    if (law->nq != robot->nq)
        return fop::fail(FOP_ERR_ROBOT, "%s: law %s is for %d joints, the robot %s has %d", fn,
                         law->name, law->nq, robot->desc->name, robot->nq);
    fop_monitor_config def;
    fop_monitor_config_default(&def);
    const fop_monitor_config &c = cfg ? *cfg : def;
    if (!std::isfinite(c.t0) || !(c.t0 >= 0))
        return fop::fail(FOP_ERR_PARAM, "%s: t0 = %g s must be finite and >= 0", fn, c.t0);
    if (!std::isfinite(c.band) || !(c.band > 0))
        return fop::fail(FOP_ERR_PARAM, "%s: band = %g rad must be finite and > 0", fn, c.band);
    if (!std::isfinite(c.sigma_layer) || !(c.sigma_layer >= 0))
        return fop::fail(FOP_ERR_PARAM, "%s: sigma_layer = %g must be finite and >= 0 (0: the "
                         "law's)", fn, c.sigma_layer);
    if (!std::isfinite(c.layer_tolerance) || !(c.layer_tolerance >= 1))
        return fop::fail(FOP_ERR_PARAM, "%s: layer_tolerance = %g must be finite and >= 1", fn,
                         c.layer_tolerance);
    if (!std::isfinite(c.diverged_bands) || !(c.diverged_bands >= 1))
        return fop::fail(FOP_ERR_PARAM, "%s: diverged_bands = %g must be finite and >= 1", fn,
                         c.diverged_bands);
    const int nq = robot->nq;
    if (c.torque_limit)
        for (int i = 0; i < nq; ++i)
            if (!(c.torque_limit[i] > 0.0))
                return fop::fail(FOP_ERR_PARAM, "%s: torque_limit[%d] = %g must be > 0 (N m; "
                                 "HUGE_VAL for an unlimited joint)", fn, i, c.torque_limit[i]);
    double t1 = 0, t2 = 0, layer = 0;
    int s = declared_bound(fn, law, p, p ? n_params : law->n_values, nq, dt, &t1, &t2, &layer);
    if (s != FOP_OK) return s;
    // calloc + placement new, as the controller: no C++ allocator needed on bare metal.
    void *mem = std::calloc(1, sizeof(fop_monitor));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "%s: cannot allocate the monitor", fn);
    fop_monitor *m = new (mem) fop_monitor();
    m->nq = nq;
    m->names = robot->desc->joint_names;
    m->t0 = c.t0;
    m->t1 = t1;
    m->t2 = t2;
    m->t_sigma = c.t0 + t2;
    m->t_band = c.t0 + t1 + t2;
    m->layer = c.sigma_layer > 0 ? c.sigma_layer : layer;
    m->tolerance = c.layer_tolerance;
    m->stay = c.layer_tolerance * m->layer;
    m->band = c.band;
    m->diverged_bands = c.diverged_bands;
    m->limited = c.torque_limit != nullptr;
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) {
        m->limit[i] = m->limited && i < nq ? c.torque_limit[i] : HUGE_VAL;
        m->limit_tol[i] = m->limit[i] * (1.0 + kSaturationRtol);
    }
    clear(*m);
    *out = m;
    return FOP_OK;
}

int fop_monitor_create_for(const fop_controller *c, const fop_monitor_config *cfg,
                           fop_monitor **out) {
    if (!c) {
        fop::clear_last_error();
        if (out) *out = nullptr;
        return fop::fail(FOP_ERR_NULL, "fop_monitor_create_for: the controller is NULL");
    }
    return fop_monitor_create(c->robot, c->law, c->p, c->np, c->dt, cfg, out);
}

void fop_monitor_destroy(fop_monitor *m) {
    if (!m) return;
    m->~fop_monitor();
    std::free(m);
}

void fop_monitor_reset(fop_monitor *m) {
    if (m) clear(*m);
}

int fop_monitor_nq(const fop_monitor *m) { return m ? m->nq : 0; }

int fop_monitor_update(fop_monitor *m, double t, const double *q, const double *qd,
                       const double *q_des, const double *qd_des, const double *sigma,
                       const double *tau_command, const double *tau_applied) {
    if (!m || !q || !qd || !q_des || !sigma || !tau_command) return FOP_ERR_NULL;
    const int nq = m->nq;
    std::uint64_t bad = fop::nonfinite_bit(t);
    if (m->samples == 0)
        for (int i = 0; i < nq; ++i) m->q_lo[i] = m->q_hi[i] = q[i];
    // Saturation: the command beyond its limit, or an applied torque that is not the command
    // (a user's actuator that clips or rate-limits on its own), both beyond rounding.
    bool saturated[FOP_MAX_JOINTS];
    for (int i = 0; i < nq; ++i) {
        const double v = std::fabs(qd[i]), cmd = tau_command[i];
        m->speed[i] = v > m->speed[i] ? v : m->speed[i];
        m->q_lo[i] = q[i] < m->q_lo[i] ? q[i] : m->q_lo[i];
        m->q_hi[i] = q[i] > m->q_hi[i] ? q[i] : m->q_hi[i];
        saturated[i] = std::fabs(cmd) > m->limit_tol[i] ||
                       (tau_applied && std::fabs(tau_applied[i] - cmd) >
                                           kSaturationRtol * std::fabs(cmd));
        m->sat_total[i] += saturated[i];
        bad |= fop::nonfinite_bit(q[i]) | fop::nonfinite_bit(qd[i]) |
               fop::nonfinite_bit(q_des[i]) | fop::nonfinite_bit(sigma[i]) |
               fop::nonfinite_bit(cmd);
    }
    if (t >= m->t0) {  // the task's window
        const bool first = m->window_samples == 0;
        for (int i = 0; i < nq; ++i) {
            const double e = std::fabs(q[i] - q_des[i]), c = std::fabs(tau_command[i]);
            if (first) m->e_t0[i] = e;
            m->e_max[i] = e > m->e_max[i] ? e : m->e_max[i];
            m->cmd_peak[i] = c > m->cmd_peak[i] ? c : m->cmd_peak[i];
            m->sat[i] += saturated[i];
        }
        if (m->reached < nq) {  // until every joint's sigma has reached its layer
            for (int i = 0; i < nq; ++i)
                if (m->reached_at[i] < 0.0 && std::fabs(sigma[i]) <= m->layer) {
                    m->reached_at[i] = t;
                    m->on_surface[i] = first;
                    ++m->reached;
                }
        }
        if (t >= m->t_sigma)  // after the reaching phase (eq. 28): sigma stays
            for (int i = 0; i < nq; ++i) {
                const double s = std::fabs(sigma[i]);
                m->sigma_after[i] = s > m->sigma_after[i] ? s : m->sigma_after[i];
            }
        if (t >= m->t_band) {  // after the sliding phase (eq. 20): inside the band
            for (int i = 0; i < nq; ++i) {
                const double e = std::fabs(q[i] - q_des[i]);
                m->e_after[i] = e > m->e_after[i] ? e : m->e_after[i];
            }
            if (qd_des)
                for (int i = 0; i < nq; ++i) {
                    const double ed = std::fabs(qd[i] - qd_des[i]);
                    m->edot_after[i] = ed > m->edot_after[i] ? ed : m->edot_after[i];
                }
        }
        ++m->window_samples;
    }
    m->t_last = t;
    ++m->samples;
    if (bad) {
        m->nonfinite = true;
        return FOP_ERR_NONFINITE;
    }
    return FOP_OK;
}

void fop_monitor_mark_failed(fop_monitor *m) {
    if (m) m->failed = true;
}

int fop_monitor_reasons(const fop_monitor *m) { return m ? run_reasons(*m) : -1; }

int fop_monitor_joint_reasons(const fop_monitor *m, int i) {
    if (!m || i < 0 || i >= m->nq) return -1;
    return joint_reasons(*m, i);
}

int fop_monitor_held(const fop_monitor *m) { return m && run_reasons(*m) == 0 ? 1 : 0; }

const char *fop_monitor_reason_string(int flag) {
    switch (flag) {
        case FOP_MONITOR_SIGMA_LATE: return "sigma late";
        case FOP_MONITOR_LEFT_LAYER: return "left layer";
        case FOP_MONITOR_BAND_MISSED: return "band missed";
        case FOP_MONITOR_SATURATED: return "saturated";
        case FOP_MONITOR_DIVERGED: return "diverged";
        case FOP_MONITOR_TOO_SHORT: return "too short";
        default: return "";
    }
}

const char *fop_monitor_message(const fop_monitor *m) {
    if (!m) return "NULL monitor";
    Text out{m->message, static_cast<int>(sizeof m->message), 0, false};
    out.buf[0] = '\0';
    const int all = run_reasons(*m);
    if (all == 0) {
        out.put("held");
        return m->message;
    }
    out.put("not held: ");
    bool first_label = true;
    for (int flag : kFlags) {
        if (!(all & flag)) continue;
        if (!first_label) out.put("; ");
        first_label = false;
        out.put(fop_monitor_reason_string(flag));
        out.put(" (");
        bool first_joint = true;
        for (int i = 0; i < m->nq; ++i) {
            if (!(joint_reasons(*m, i) & flag)) continue;
            if (!first_joint) out.put(", ");
            first_joint = false;
            if (m->names && m->names[i]) {
                out.put(m->names[i]);
            } else {
                out.put("joint");
                out.put_int(i);
            }
        }
        out.put(")");
    }
    if (all & FOP_MONITOR_TOO_SHORT) {
        if (!first_label) out.put("; ");
        out.put(fop_monitor_reason_string(FOP_MONITOR_TOO_SHORT));
    }
    return m->message;
}

int fop_monitor_get_summary(const fop_monitor *m, fop_monitor_summary *out) {
    if (!m || !out) return FOP_ERR_NULL;
    *out = fop_monitor_summary{};
    out->nq = m->nq;
    out->t0 = m->t0;
    out->t1 = m->t1;
    out->t2 = m->t2;
    out->t_sigma = m->t_sigma;
    out->t_band = m->t_band;
    out->sigma_layer = m->layer;
    out->layer_tolerance = m->tolerance;
    out->band = m->band;
    out->diverged_bands = m->diverged_bands;
    out->samples = m->samples;
    out->window_samples = m->window_samples;
    out->t_last = m->t_last;
    out->limited = m->limited;
    out->nonfinite = m->nonfinite;
    out->failed = m->failed;
    out->reasons = run_reasons(*m);
    out->held = out->reasons == 0;
    return FOP_OK;
}

int fop_monitor_get_joint(const fop_monitor *m, int i, fop_monitor_joint *out) {
    if (!m || !out) return FOP_ERR_NULL;
    if (i < 0 || i >= m->nq) return FOP_ERR_SIZE;
    *out = fop_monitor_joint{};
    out->sigma_reached_at = m->reached_at[i];
    out->on_surface_from_t0 = m->on_surface[i];
    out->max_abs_sigma_after = m->sigma_after[i];
    out->max_abs_e_after = m->e_after[i];
    out->max_abs_edot_after = m->edot_after[i];
    out->max_abs_e = m->e_max[i];
    out->abs_e_t0 = m->e_t0[i];
    out->peak_command = m->cmd_peak[i];
    out->torque_limit = m->limit[i];
    out->peak_command_over_limit =
        m->limit[i] < HUGE_VAL && m->cmd_peak[i] >= 0 ? m->cmd_peak[i] / m->limit[i] : 0.0;
    out->saturated = m->sat[i];
    out->saturated_total = m->sat_total[i];
    out->peak_speed = m->speed[i];
    out->q_min = m->q_lo[i];
    out->q_max = m->q_hi[i];
    out->reasons = joint_reasons(*m, i);
    return FOP_OK;
}

}  // extern "C"
