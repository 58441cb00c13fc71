// Wall-clock real-time loop for any robot and trajectory: absolute deadlines on CLOCK_MONOTONIC with clock_nanosleep,
// optional SCHED_FIFO and mlockall when the process is permitted (reported, never assumed).
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "controller.hpp"
#include "loop.hpp"
#include "loop_core.hpp"
#include "plant.hpp"
#include "status.hpp"
#include "trajectory.hpp"

namespace {

constexpr long long kNsPerS = 1000000000LL;

inline long long to_ns(const timespec &ts) {
    return static_cast<long long>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

inline timespec from_ns(long long ns) {
    timespec ts;
    ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
    ts.tv_nsec = static_cast<long>(ns % kNsPerS);
    return ts;
}

inline long long now_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return to_ns(ts);
}

}  // namespace

extern "C" {

void fop_rt_config_default(fop_rt_config *cfg) {
    if (!cfg) return;
    *cfg = fop_rt_config{};  // io: no torque limit, exact measurements
    cfg->period = 1e-4;
    cfg->cycles = 100000;
    cfg->use_fifo = 1;
    cfg->fifo_priority = 80;
    cfg->use_mlockall = 1;
    cfg->substeps = 1;
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) {
        cfg->q0[i] = i < 3 ? -0.2 : 0.0;  // the paper's x(0)
        cfg->qd0[i] = 0.0;
    }
    cfg->trajectory = nullptr;  // the paper's
}

int fop_rt_run(fop_controller *c, fop_plant *p, const fop_rt_config *cfg, fop_rt_result *out,
               long long *wake_ns, long long *compute_ns) {
    fop::clear_last_error();
    if (!c || !p || !cfg || !out) return fop::fail(FOP_ERR_NULL, "fop_rt_run: NULL argument");
    std::memset(out, 0, sizeof *out);
    if (!(cfg->period >= 1e-6 && cfg->period <= 1.0) || cfg->cycles < 1 || cfg->cycles > 1000000000000LL || cfg->substeps < 1 ||
        cfg->substeps > FOP_MAX_SUBSTEPS ||
        (cfg->use_fifo && (cfg->fifo_priority < 1 || cfg->fifo_priority > 99)))
        return fop::fail(FOP_ERR_CONFIG,
                         "fop_rt_run: need 1e-6 <= period <= 1 s, 1 <= cycles <= 1e12, substeps >= 1, "
                         "fifo_priority in [1, 99]");
    const double dt = c->dt;
    if (cfg->period != dt)
        return fop::fail(FOP_ERR_DT, "fop_rt_run: period %g s differs from the controller's dt "
                         "%g s", cfg->period, dt);
    // Checks everything (robot sizes, trajectory, start, io) before touching the scheduler.
    fop::LoopCore L;
    int check = fop::loop_core_init(L, "fop_rt_run", c, p, cfg->trajectory, cfg->q0, cfg->qd0,
                                    cfg->substeps, cfg->io, cfg->cycles + 1);
    if (check != FOP_OK) return check;
    check = fop::loop_core_check_monitor("fop_rt_run", L, cfg->monitor);
    if (check != FOP_OK) return check;
    fop_monitor_reset(cfg->monitor);  // NULL: none

    // Real-time set-up, before the loop (may be refused without privileges).
    char fifo_msg[96] = "SCHED_FIFO not requested", lock_msg[96] = "mlockall not requested";
    int old_policy = sched_getscheduler(0);
    sched_param old_param{};
    sched_getparam(0, &old_param);
    if (cfg->use_fifo) {
        sched_param sp{};
        sp.sched_priority = cfg->fifo_priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
            out->fifo_active = 1;
            std::snprintf(fifo_msg, sizeof fifo_msg, "SCHED_FIFO priority %d granted",
                          cfg->fifo_priority);
        } else {
            std::snprintf(fifo_msg, sizeof fifo_msg, "SCHED_FIFO refused (%s): normal policy",
                          std::strerror(errno));
        }
    }
    if (cfg->use_mlockall) {
        if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
            out->mlock_active = 1;
            std::snprintf(lock_msg, sizeof lock_msg, "mlockall granted");
        } else {
            std::snprintf(lock_msg, sizeof lock_msg, "mlockall refused (%s)",
                          std::strerror(errno));
        }
    }
    // Timer slack (default 50 us for normal threads) delays every wake-up: ask for 1 ns.
    const int old_slack = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
    const bool slack_set = prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0) == 0;
    std::snprintf(out->note, sizeof out->note, "%s; %s; timer slack %s", fifo_msg, lock_msg,
                  slack_set ? "1 ns" : "unchanged");

    const long long period_ns = static_cast<long long>(cfg->period * 1e9 + 0.5);
    int status = FOP_OK;
    const char *stage = "";  // what failed, for the message after the loop
    long long deadline = now_ns() + period_ns;
    for (long long k = 0; k < cfg->cycles; ++k) {
        const timespec ts = from_ns(deadline);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
        }
        const long long woke = now_ns();
        // One period: measure, control, limit, integrate (cycles + 1 samples, so the plant
        // advances after every cycle, the last one included).
        status = fop::loop_core_control(L);
        if (status == FOP_OK) {
            for (int i = 0; i < L.nq; ++i) out->saturated[i] += L.saturated[i];
            if (cfg->monitor) fop::loop_core_monitor(L, cfg->monitor);
            status = fop::loop_core_integrate(L);
        }
        if (status != FOP_OK) {
            stage = L.stage;
            fop_monitor_mark_failed(cfg->monitor);
        }
        const long long done = now_ns();
        if (wake_ns) wake_ns[k] = woke - deadline;
        if (compute_ns) compute_ns[k] = done - woke;
        out->cycles_run = k + 1;
        if (status != FOP_OK) break;
        deadline += period_ns;
        if (done > deadline) {
            ++out->missed_deadlines;
            // Skip the periods already lost instead of bursting to catch up.
            while (deadline < done) deadline += period_ns;
        }
    }

    if (slack_set && old_slack > 0) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(old_slack), 0, 0, 0);
    if (out->mlock_active) munlockall();
    if (out->fifo_active) sched_setscheduler(0, old_policy, &old_param);
    if (status != FOP_OK)
        return fop::fail(status, "fop_rt_run: cycle %lld: %s", out->cycles_run - 1, stage);
    return FOP_OK;
}

}  // extern "C"
