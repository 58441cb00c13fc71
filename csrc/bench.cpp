// Timing helpers for benchmarks: per-step latency of the controller and the plant measured
// inside C with CLOCK_MONOTONIC, and the build description recorded with the results.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

#include "controller.hpp"
#include "foptsmc_build_info.h"
#include "loop.hpp"
#include "loop_core.hpp"
#include "plant.hpp"
#include "status.hpp"
#include "trajectory.hpp"

namespace {

inline long long now_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace

extern "C" {

const char *fop_build_info(void) {
    static const struct Info {  // initialised once, thread-safely
        char text[256];
        Info() : text() {
            std::snprintf(text, sizeof text, "%s; Eigen %d.%d.%d", FOPTSMC_BUILD_INFO,
                          EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
        }
    } info;
    return info.text;
}

double fop_bench_timer_overhead(long long n) {
    // Bounded (at most 10^7 pairs, 80 MB) and no C++ exception crosses the C API.
    if (n < 1) n = 1;
    if (n > 10000000LL) n = 10000000LL;
    std::vector<long long> d;
    try {
        d.resize(static_cast<size_t>(n));
    } catch (...) {
        return -1.0;
    }
    for (long long k = 0; k < n; ++k) {
        const long long a = now_ns();
        d[static_cast<size_t>(k)] = now_ns() - a;
    }
    std::nth_element(d.begin(), d.begin() + n / 2, d.end());
    return static_cast<double>(d[static_cast<size_t>(n / 2)]);
}

int fop_bench_loop(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, long long n,
                   long long *ctl_ns, long long *plant_ns) {
    fop::clear_last_error();
    if (!c || !p || !cfg) return fop::fail(FOP_ERR_NULL, "fop_bench_loop: NULL argument");
    if (n < 0 || cfg->substeps < 1 || cfg->substeps > FOP_MAX_SUBSTEPS)
        return fop::fail(FOP_ERR_CONFIG, "fop_bench_loop: n >= 0 and substeps >= 1 needed");
    // The loop core of fop_loop_run (torque limits, noise, quantisation of cfg->io), with
    // the controller step timed inside it; n + 1 samples so that each of the n cycles has
    // its plant step.
    fop::LoopCore L;
    int s = fop::loop_core_init(L, "fop_bench_loop", c, p, cfg->trajectory, cfg->q0, cfg->qd0,
                                cfg->substeps, cfg->io, n + 1);
    if (s != FOP_OK) return s;
    L.time_step = true;
    for (long long k = 0; k < n; ++k) {
        s = fop::loop_core_control(L);
        if (s != FOP_OK)
            return fop::fail(s, "fop_bench_loop: at t = %g: %s", L.t, L.stage);
        const long long t1 = now_ns();
        s = fop::loop_core_integrate(L);
        const long long t2 = now_ns();
        if (s != FOP_OK) return fop::fail(s, "fop_bench_loop: at t = %g: %s", L.t, L.stage);
        if (ctl_ns) ctl_ns[k] = L.step_ns;
        if (plant_ns) plant_ns[k] = t2 - t1;
    }
    return FOP_OK;
}

int fop_bench_breakdown(fop_controller *c, fop_plant *p, const fop_loop_config *cfg,
                        long long n, int passes, double *out) {
    fop::clear_last_error();
    if (!c || !p || !cfg || !out) return fop::fail(FOP_ERR_NULL, "fop_bench_breakdown: NULL argument");
    if (n < 16 || n > 10000000LL || passes < 1 || passes > 1000 || cfg->substeps != 1)
        return fop::fail(FOP_ERR_CONFIG,
                         "fop_bench_breakdown: n in [16, 1e7], passes in [1, 1000], substeps = 1");
    const fop_trajectory *tr = nullptr;
    int check = fop::check_loop_objects("fop_bench_breakdown", c, p, cfg->trajectory, cfg->q0,
                                        cfg->qd0, &tr);
    if (check != FOP_OK) return check;
    const int nq = c->nq;
    const size_t N = static_cast<size_t>(n), Q = static_cast<size_t>(nq);
    const int ch = c->channels, ns = c->n_state;
    // Recorded per cycle: q, qd, q_des, qd_des, qdd_des, tau, force (7 nq), the law's signal
    // u, D^a u, D^(1+a) u (3 channels), its state x before the step (n_state), and M (nq^2).
    const size_t stride = 7 * Q + 3 * static_cast<size_t>(ch) + static_cast<size_t>(ns);
    std::vector<double> rec, mrec, scratch(Q * Q + 4 * Q + 2 * static_cast<size_t>(ch) +
                                           static_cast<size_t>(ns + c->n_aux) + 1);
    try {
        rec.resize(N * stride);
        mrec.resize(N * Q * Q);
    } catch (...) {
        return fop::fail(FOP_ERR_NOMEM, "fop_bench_breakdown: cannot allocate the recording");
    }
    enum { Sq, Sqd, Sqdes, Sqddes, Sqdddes, Stau, Sforce };
    auto at = [&](long long k, int slot) { return rec.data() + static_cast<size_t>(k) * stride + slot * Q; };
    auto u_at = [&](long long k) { return at(k, 0) + 7 * Q; };
    auto da_at = [&](long long k) { return u_at(k) + ch; };
    auto d1_at = [&](long long k) { return u_at(k) + 2 * ch; };
    auto x_at = [&](long long k) { return u_at(k) + 3 * ch; };
    // Record the closed loop.
    fop_controller_reset(c);
    p->t = 0.0;
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS];
    for (int i = 0; i < nq; ++i) {
        q[i] = cfg->q0[i];
        qd[i] = cfg->qd0[i];
    }
    const double dt = c->dt;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * dt;
        double *r = at(k, 0);
        for (int i = 0; i < nq; ++i) {
            r[Sq * nq + i] = q[i];
            r[Sqd * nq + i] = qd[i];
        }
        for (int i = 0; i < ns; ++i) x_at(k)[i] = c->x[i];
        if (fop::trajectory_eval(tr, t, at(k, Sqdes), at(k, Sqddes), at(k, Sqdddes)) != FOP_OK)
            return fop::fail(FOP_ERR_NUMERIC, "fop_bench_breakdown: trajectory failed at t = %g", t);
        int s = fop_controller_step(c, q, qd, at(k, Sqdes), at(k, Sqddes), at(k, Sqdddes),
                                    at(k, Stau), nullptr);
        if (s != FOP_OK) return fop::fail(s, "fop_bench_breakdown: %s", fop_controller_error(c));
        for (int i = 0; i < ch; ++i) {
            u_at(k)[i] = c->u[i];
            da_at(k)[i] = c->d_alpha[i];
            d1_at(k)[i] = c->d_1alpha[i];
        }
        if (fop::plant_terms(p, t, q, qd, at(k, Stau), mrec.data() + static_cast<size_t>(k) * Q * Q,
                             at(k, Sforce)) != FOP_OK)
            return fop::fail(FOP_ERR_GENERATED, "fop_bench_breakdown: plant terms failed");
        s = fop::plant_rk4(p, t, q, qd, at(k, Stau), dt);
        p->t = t + dt;
        if (s != FOP_OK) return fop::fail(s, "fop_bench_breakdown: %s", p->error);
    }
    const fop_law_desc *d = c->law;
    double sink = 0.0;  // keeps results observable
    // Each pass replays a block of B consecutive recorded cycles (a different block per
    // pass, spread over the run) `reps` times: a working set that stays in cache, as the
    // real step's does.  Timed in groups of G cycles; the result is the median over all
    // groups of the group's time / G, so that a group the scheduler interrupted (a shared
    // machine) does not count, and the timer's own cost is shared by G cycles.
    constexpr long long G = 16;
    const long long B = n < 1024 ? (n / G) * G : 1024;
    constexpr int reps = 10;
    std::vector<double> groups;
    try {
        groups.reserve(static_cast<size_t>(passes) * reps * (B / G));
    } catch (...) {
        return fop::fail(FOP_ERR_NOMEM, "fop_bench_breakdown: cannot allocate");
    }
    auto median_of_passes = [&](auto &&prepare, auto &&body) {
        groups.clear();
        for (int r = 0; r < passes; ++r) {
            long long b0 = passes > 1 ? (n - B) * r / (passes - 1) : 0;
            prepare();
            for (int rep = 0; rep < reps; ++rep)
                for (long long g = b0; g < b0 + B; g += G) {
                    const long long t0 = now_ns();
                    for (long long k = g; k < g + G; ++k) body(k);
                    groups.push_back(static_cast<double>(now_ns() - t0) / G);
                }
        }
        std::nth_element(groups.begin(), groups.begin() + groups.size() / 2, groups.end());
        return groups[groups.size() / 2];
    };
    auto nothing = [] {};
    double *tau = scratch.data(), *sig = tau + Q, *ua = sig + Q, *ub = ua + ch,
           *xn = ub + ch, *aux = xn + ns;
    int fail_status = FOP_OK;
    const double *dtp = &c->dt;
    // The calls of fop_controller_step, on the recorded inputs (0 for a part the law lacks).
    out[FOP_BENCH_SWITCH] = ch == 0 ? 0.0 : median_of_passes(nothing, [&](long long k) {
        int s = c->ws.in(at(k, Sq), at(k, Sqd), at(k, Sqdes), at(k, Sqddes), at(k, Sqdddes),
                         x_at(k), c->p)
                    .out(ua)
                    .eval(d->signal);
        if (s != FOP_OK) fail_status = s;
        sink += ua[0];
    });
    out[FOP_BENCH_ENGINE] = ch == 0 ? 0.0 : median_of_passes([&] { c->frac.reset(); }, [&](long long k) {
        c->frac.evaluate(u_at(k), ua, c->uses_d1alpha ? ub : nullptr);
        c->frac.commit();
        sink += ua[0];
    });
    out[FOP_BENCH_LAW] = median_of_passes(nothing, [&](long long k) {
        int s = FOP_OK;
        if (d->surface.eval) {
            s = c->ws.in(at(k, Sq), at(k, Sqd), at(k, Sqdes), at(k, Sqddes), at(k, Sqdddes),
                         da_at(k), d1_at(k), x_at(k), c->p, dtp)
                    .out(sig, aux)
                    .eval(d->surface);
            if (s == FOP_OK)
                s = c->ws.in(at(k, Sq), at(k, Sqd), at(k, Sqdes), at(k, Sqddes), at(k, Sqdddes),
                             da_at(k), d1_at(k), x_at(k), c->p, dtp, sig, aux)
                        .out(tau, static_cast<double *>(nullptr), xn)
                        .eval(*c->torque);
        } else {
            s = c->ws.in(at(k, Sq), at(k, Sqd), at(k, Sqdes), at(k, Sqddes), at(k, Sqdddes),
                         da_at(k), d1_at(k), x_at(k), c->p, dtp,
                         static_cast<const double *>(nullptr), static_cast<const double *>(nullptr))
                    .out(tau, sig, xn)
                    .eval(*c->torque);
        }
        if (s != FOP_OK) fail_status = s;
        sink += tau[0];
    });
    out[FOP_BENCH_CONTROLLER] = median_of_passes([&] { fop_controller_reset(c); }, [&](long long k) {
        int s = fop_controller_step(c, at(k, Sq), at(k, Sqd), at(k, Sqdes), at(k, Sqddes),
                                    at(k, Sqdddes), tau, nullptr);
        if (s != FOP_OK) fail_status = s;
        sink += tau[0];
    });
    std::vector<double> mscratch(Q * Q);
    double *m = mscratch.data();
    std::vector<double> mbuf(Q * Q), fbuf(Q), qdd(Q);
    out[FOP_BENCH_PLANT_TERMS] = median_of_passes(nothing, [&](long long k) {
        for (int j = 0; j < 4; ++j) {
            if (fop::plant_terms(p, k * dt, at(k, Sq), at(k, Sqd), at(k, Stau), mbuf.data(),
                                 fbuf.data()) != FOP_OK)
                fail_status = FOP_ERR_GENERATED;
            sink += fbuf[0];
        }
    });
    out[FOP_BENCH_PLANT_SOLVE] = median_of_passes(nothing, [&](long long k) {
        for (int j = 0; j < 4; ++j) {
            const double *mk = mrec.data() + static_cast<size_t>(k) * Q * Q;
            if (!fop::plant_solve(p, mk, at(k, Sforce), qdd.data(), m))
                fail_status = FOP_ERR_NUMERIC;
            sink += qdd[0];
        }
    });
    out[FOP_BENCH_PLANT_STEP] = median_of_passes(nothing, [&](long long k) {
        double qs[FOP_MAX_JOINTS], vs[FOP_MAX_JOINTS];
        for (int i = 0; i < nq; ++i) {
            qs[i] = at(k, Sq)[i];
            vs[i] = at(k, Sqd)[i];
        }
        if (fop::plant_rk4(p, k * dt, qs, vs, at(k, Stau), dt) != FOP_OK)
            fail_status = FOP_ERR_NUMERIC;
        sink += qs[0];
    });
    fop_controller_reset(c);
    if (fail_status != FOP_OK || !std::isfinite(sink))
        return fop::fail(fail_status != FOP_OK ? fail_status : FOP_ERR_NUMERIC,
                         "fop_bench_breakdown: a replayed part failed");
    return FOP_OK;
}

}  // extern "C"
