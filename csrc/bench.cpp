// Timing helpers for benchmarks: per-step latency of the controller and the plant measured
// inside C with CLOCK_MONOTONIC, and the build description recorded with the results.
#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <vector>

#include "controller.hpp"
#include "foptsmc_build_info.h"
#include "loop.hpp"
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
    const fop_trajectory *tr = nullptr;
    int check = fop::check_loop_objects("fop_bench_loop", c, p, cfg->trajectory, cfg->q0,
                                        cfg->qd0, &tr);
    if (check != FOP_OK) return check;
    fop_controller_reset(c);
    p->t = 0.0;
    const int nq = c->nq;
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], q_des[FOP_MAX_JOINTS],
        qd_des[FOP_MAX_JOINTS], qdd_des[FOP_MAX_JOINTS], tau[FOP_MAX_JOINTS];
    for (int i = 0; i < nq; ++i) {
        q[i] = cfg->q0[i];
        qd[i] = cfg->qd0[i];
    }
    const double dt = c->dt, h = dt / cfg->substeps;
    for (long long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * dt;
        if (fop::trajectory_eval(tr, t, q_des, qd_des, qdd_des) != FOP_OK)
            return fop::fail(FOP_ERR_NUMERIC, "fop_bench_loop: trajectory failed at t = %g", t);
        const long long t0 = now_ns();
        int s = fop_controller_step(c, q, qd, q_des, qd_des, qdd_des, tau, nullptr);
        const long long t1 = now_ns();
        if (s != FOP_OK) return fop::fail(s, "fop_bench_loop: %s", fop_controller_error(c));
        for (int j = 0; j < cfg->substeps && s == FOP_OK; ++j)
            s = fop::plant_rk4(p, t + j * h, q, qd, tau, h);
        const long long t2 = now_ns();
        p->t = t + dt;
        if (s != FOP_OK) return fop::fail(s, "fop_bench_loop: %s", p->error);
        if (ctl_ns) ctl_ns[k] = t1 - t0;
        if (plant_ns) plant_ns[k] = t2 - t1;
    }
    return FOP_OK;
}

}  // extern "C"
