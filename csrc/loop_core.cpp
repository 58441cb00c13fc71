// The sample-by-sample closed loop shared by every loop entry point (see loop_core.hpp) and
// its measurement model (fop_loop_io in foptsmc.h: noise, quantisation, torque limits).
#include "loop_core.hpp"

#include <cmath>
#include <ctime>

#include "controller.hpp"
#include "loop.hpp"
#include "plant.hpp"
#include "status.hpp"
#include "trajectory.hpp"

namespace fop {
namespace {

// splitmix64 (Steele, Lea & Flood 2014): one 64-bit output per call.
inline uint64_t splitmix64(uint64_t &state) {
    uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

// Uniform on (0, 1]: never 0, so log() below is finite.
inline double uniform(uint64_t &state) {
    return static_cast<double>((splitmix64(state) >> 11) + 1) * 0x1.0p-53;
}

// Standard normal by Box-Muller (the cosine branch only: one normal per two uniforms).
inline double normal(uint64_t &state) {
    const double u1 = uniform(state);
    const double u2 = uniform(state);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

int check_io(const char *fn, int nq, const fop_loop_io &io) {
    if (io.torque_limit) {
        for (int i = 0; i < nq; ++i)
            if (!(io.torque_limit[i] > 0.0))  // also refuses NaN; HUGE_VAL is "unlimited"
                return fail(FOP_ERR_PARAM, "%s: torque_limit[%d] = %g must be > 0 (N m; "
                            "HUGE_VAL for an unlimited joint)", fn, i, io.torque_limit[i]);
    }
    const struct {
        const double *v;
        const char *name;
    } arrays[] = {{io.noise_std_q, "noise_std_q"}, {io.noise_std_qd, "noise_std_qd"},
                  {io.quantum_q, "quantum_q"}};
    for (const auto &a : arrays)
        for (int i = 0; i < nq; ++i)
            if (!std::isfinite(a.v[i]) || a.v[i] < 0.0)
                return fail(std::isfinite(a.v[i]) ? FOP_ERR_PARAM : FOP_ERR_NONFINITE,
                            "%s: %s[%d] = %g must be finite and >= 0", fn, a.name, i, a.v[i]);
    for (int i = 0; i < nq; ++i)
        if (io.quantum_q[i] != 0.0 && io.quantum_q[i] < 1e-12)  // q / Q must stay finite
            return fail(FOP_ERR_PARAM, "%s: quantum_q[%d] = %g must be 0 or >= 1e-12 rad", fn,
                        i, io.quantum_q[i]);
    return FOP_OK;
}

}  // namespace

int loop_core_init(LoopCore &L, const char *fn, fop_controller *c, fop_plant *p,
                   const fop_trajectory *trajectory, const double *q0, const double *qd0,
                   int substeps, const fop_loop_io &io, long long n_samples,
                   const fop_plant_ops *ops) {
    if (substeps < 1 || substeps > FOP_MAX_SUBSTEPS)
        return fail(FOP_ERR_CONFIG, "%s: substeps = %d must lie in [1, %d]", fn, substeps,
                    FOP_MAX_SUBSTEPS);
    int s = FOP_OK;
    if (ops) {
        if (!ops->advance || !ops->reset || !ops->error)
            return fail(FOP_ERR_NULL, "%s: the external plant has no reset, advance or error "
                        "function", fn);
        if (ops->nq != c->nq)
            return fail(FOP_ERR_ROBOT, "%s: the controller is for %s (%d joints), the "
                        "external plant has %d", fn, c->robot->desc->name, c->nq, ops->nq);
        if (substeps != 1)
            return fail(FOP_ERR_CONFIG, "%s: substeps = %d: an external plant steps itself "
                        "(use 1)", fn, substeps);
        s = check_loop_objects(fn, c, nullptr, trajectory, q0, qd0, &L.tr);
    } else {
        s = check_loop_objects(fn, c, p, trajectory, q0, qd0, &L.tr);
    }
    if (s != FOP_OK) return s;
    const int nq = c->nq;
    s = check_io(fn, nq, io);
    if (s != FOP_OK) return s;
    L.c = c;
    L.p = p;
    L.nq = nq;
    L.substeps = substeps;
    L.dt = c->dt;
    L.h = L.dt / substeps;
    L.n = n_samples;
    L.k = 0;
    L.limited = io.torque_limit != nullptr;
    L.noisy = L.quantised = false;
    for (int i = 0; i < nq; ++i) {
        L.q[i] = q0[i];
        L.qd[i] = qd0[i];
        L.limit[i] = L.limited ? io.torque_limit[i] : HUGE_VAL;
        L.std_q[i] = io.noise_std_q[i];
        L.std_qd[i] = io.noise_std_qd[i];
        L.quantum[i] = io.quantum_q[i];
        L.noisy = L.noisy || L.std_q[i] != 0.0 || L.std_qd[i] != 0.0;
        L.quantised = L.quantised || L.quantum[i] != 0.0;
    }
    L.rng = io.seed;
    fop_controller_reset(c);
    if (ops) {
        L.ops = *ops;
        s = L.ops.reset(L.ops.ctx, L.q, L.qd);
        if (s != FOP_OK)
            return fail(s, "%s: the external plant refused the start: %s", fn,
                        L.ops.error(L.ops.ctx));
    } else {
        L.ops = fop_plant_ops{};
        p->t = 0.0;
    }
    return FOP_OK;
}

int loop_core_control(LoopCore &L) {
    const int nq = L.nq;
    L.t = static_cast<double>(L.k) * L.dt;
    if (trajectory_eval(L.tr, L.t, L.q_des, L.qd_des, L.qdd_des) != FOP_OK ||
        !all_finite(L.q_des, nq) || !all_finite(L.qd_des, nq) || !all_finite(L.qdd_des, nq)) {
        L.stage = "the trajectory is not finite";
        return FOP_ERR_NUMERIC;
    }
    const double *q = L.q, *qd = L.qd;
    double *qm = L.qm, *qdm = L.qdm;
    L.measured = L.noisy || L.quantised;
    if (L.measured) {
        for (int i = 0; i < nq; ++i) {
            qm[i] = L.q[i];
            qdm[i] = L.qd[i];
        }
        if (L.noisy) {
            for (int i = 0; i < nq; ++i) qm[i] += L.std_q[i] * normal(L.rng);
            for (int i = 0; i < nq; ++i) qdm[i] += L.std_qd[i] * normal(L.rng);
        }
        if (L.quantised)
            for (int i = 0; i < nq; ++i)
                if (L.quantum[i] != 0.0)
                    qm[i] = L.quantum[i] * std::floor(qm[i] / L.quantum[i] + 0.5);
        q = qm;
        qd = qdm;
    }
    timespec t0{}, t1{};
    if (L.time_step) clock_gettime(CLOCK_MONOTONIC, &t0);
    int s = fop_controller_step(L.c, q, qd, L.q_des, L.qd_des, L.qdd_des, L.tau_cmd, L.sigma);
    if (L.time_step) {
        clock_gettime(CLOCK_MONOTONIC, &t1);
        L.step_ns = (t1.tv_sec - t0.tv_sec) * 1000000000LL + (t1.tv_nsec - t0.tv_nsec);
    }
    if (s != FOP_OK) {
        L.stage = fop_controller_error(L.c);
        return s;
    }
    bool clipped = false;
    for (int i = 0; i < nq; ++i) {
        const double cmd = L.tau_cmd[i], lim = L.limit[i];
        L.saturated[i] = std::fabs(cmd) > lim;
        clipped |= L.saturated[i];
        L.tau[i] = cmd > lim ? lim : (cmd < -lim ? -lim : cmd);
    }
    // A law that estimates from its last torque (FOP_LAW_APPLIED_TORQUE) learns what the
    // plant received (the command itself when nothing was clipped: nothing to tell).
    if (clipped && L.c->applied_torque) fop_controller_set_applied_torque(L.c, L.tau);
    return FOP_OK;
}

void loop_core_monitor(const LoopCore &L, fop_monitor *m) {
    // What the controller saw (with noise or quantisation on, its measurement; the log
    // keeps the plant's exact state), and what the plant received.
    fop_monitor_update(m, L.t, L.measured ? L.qm : L.q, L.measured ? L.qdm : L.qd, L.q_des,
                       L.qd_des, L.sigma, L.tau_cmd, L.tau);
}

int loop_core_check_monitor(const char *fn, const LoopCore &L, const fop_monitor *m) {
    if (m && fop_monitor_nq(m) != L.nq)
        return fail(FOP_ERR_ROBOT, "%s: the monitor is for %d joints, the loop has %d", fn,
                    fop_monitor_nq(m), L.nq);
    return FOP_OK;
}

int loop_core_integrate(LoopCore &L) {
    if (L.ops.advance) {
        if (L.k + 1 < L.n) {
            const int s = L.ops.advance(L.ops.ctx, L.t, L.dt, L.tau, L.q, L.qd);
            if (s != FOP_OK) {
                L.stage = L.ops.error(L.ops.ctx);
                return s;
            }
        }
        ++L.k;
        return FOP_OK;
    }
    if (L.k + 1 < L.n) {
        for (int j = 0; j < L.substeps; ++j) {
            const int s = plant_rk4(L.p, L.t + j * L.h, L.q, L.qd, L.tau, L.h);
            if (s != FOP_OK) {
                L.stage = L.p->error;
                return s;
            }
        }
        L.p->t = L.t + L.dt;
    }
    ++L.k;
    return FOP_OK;
}

}  // namespace fop
