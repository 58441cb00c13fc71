/* Instructions per controller step on the emulated core (QEMU -icount shift=0, SysTick
 * calibrated: board.h), for every built-in arm x law linked into the image (or only
 * FOP_ONLY_ARM x FOP_ONLY_LAW: the footprint images).  Each controller follows a sinusoid
 * around the arm's home pose (the PUMA 560: the paper's trajectory) in closed loop with the
 * arm's generated plant (RK4, untimed), from 0.05 rad off; dt = 1e-4 s, STEPS steps, the
 * default parameters of each law.  Only the step is counted, minus the counter's own cost:
 * fop_controller_step_real for STEPS steps (in a single-precision build on float arrays,
 * converted outside the count; else it is fop_controller_step), then fop_controller_step
 * (the double API: with the conversions of a float build) for API_STEPS more.  The heap is sealed after create (a step that allocated would end
 * the image with status 3), the stack painted around one step.
 * Output: "count <arm> <law> insns <mean> min <min> max <max> api <mean> heap_create <bytes>
 *          stack_step <bytes> tau_hash <FNV-1a of the last torque's bits>" per pair. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "board.h"
#include "foptsmc.h"
#include "foptsmc_real.h"

#ifndef STEPS
#define STEPS 400
#endif
#define API_STEPS 50

static const char *const kArms[] = {"puma560", "ur5", "panda"};
static const char *const kLaws[] = {"foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid",
                                    "computed_torque", "super_twisting", "baseline"};

static int failed(const char *arm, const char *law, const char *what) {
    board_puts("error ");
    board_puts(arm);
    board_puts(" ");
    board_puts(law);
    board_puts(": ");
    board_puts(what);
    board_puts("\n");
    return 1;
}

static int count_one(const char *arm, const char *law_name, double overhead) {
    const fop_robot *robot = fop_robot_builtin(arm);
    if (!robot) return 0;
    const fop_law_desc *law = fop_law_builtin_for(robot, law_name);
    if (!law) return 0;
    const int n = fop_robot_nq(robot);
    const double dt = 1e-4;
    const size_t heap0 = board_heap_used();
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    fop_trajectory *own = NULL;
    const fop_trajectory *tr = fop_trajectory_paper();
    fop_frac_config frac;
    fop_frac_config_default(&frac);
#ifdef FOP_COUNT_TOLERANCE
    frac.tolerance = FOP_COUNT_TOLERANCE; /* the SOE kernel's tolerance (default 1e-10) */
#endif
    if (fop_controller_create(robot, law, NULL, 0, dt, &frac, &c) != FOP_OK)
        return failed(arm, law_name, fop_last_error());
    const size_t heap_create = board_heap_used() - heap0;
    if (fop_plant_create_for(robot, &p) != FOP_OK) return failed(arm, law_name, fop_last_error());
    if (n != 3) {
        const fop_robot_desc *d = fop_robot_desc_of(robot);
        double center[FOP_MAX_JOINTS], amp[FOP_MAX_JOINTS], om[FOP_MAX_JOINTS], ph[FOP_MAX_JOINTS];
        for (int i = 0; i < n; ++i) {
            center[i] = d->home ? d->home[i] : 0.0;
            amp[i] = 0.1;
            om[i] = 2.0;
            ph[i] = 0.5 * i;
        }
        if (fop_trajectory_create_sinusoid(n, center, amp, om, ph, &own) != FOP_OK)
            return failed(arm, law_name, fop_last_error());
        tr = own;
    }
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], qdes[FOP_MAX_JOINTS], qddes[FOP_MAX_JOINTS],
        qdddes[FOP_MAX_JOINTS], tau[FOP_MAX_JOINTS], sigma[FOP_MAX_JOINTS];
    fop_trajectory_eval(tr, 0.0, qdes, qddes, qdddes);
    for (int i = 0; i < n; ++i) {
        q[i] = qdes[i] + 0.05;
        qd[i] = 0.0;
    }
    board_heap_seal(1);
    double total = 0, lo = 1e30, hi = 0, api = 0;
    size_t stack = 0;
    for (int k = 0; k < STEPS + API_STEPS; ++k) {
        const double t = k * dt;
        if (fop_trajectory_eval(tr, t, qdes, qddes, qdddes) != FOP_OK)
            return failed(arm, law_name, "trajectory");
        fop_real rq[FOP_MAX_JOINTS], rqd[FOP_MAX_JOINTS], rqdes[FOP_MAX_JOINTS],
            rqddes[FOP_MAX_JOINTS], rqdddes[FOP_MAX_JOINTS], rtau[FOP_MAX_JOINTS],
            rsigma[FOP_MAX_JOINTS];
        for (int i = 0; i < n; ++i) {
            rq[i] = (fop_real)q[i];
            rqd[i] = (fop_real)qd[i];
            rqdes[i] = (fop_real)qdes[i];
            rqddes[i] = (fop_real)qddes[i];
            rqdddes[i] = (fop_real)qdddes[i];
        }
        if (k == 1) board_stack_paint();
        int s;
        uint32_t t0, t1;
        if (k < STEPS) {
            t0 = board_ticks();
            s = fop_controller_step_real(c, rq, rqd, rqdes, rqddes, rqdddes, rtau, rsigma);
            t1 = board_ticks();
            for (int i = 0; i < n; ++i) tau[i] = rtau[i];
        } else {
            t0 = board_ticks();
            s = fop_controller_step(c, q, qd, qdes, qddes, qdddes, tau, sigma);
            t1 = board_ticks();
        }
        if (k == 1) stack = board_stack_used();
        if (s != FOP_OK) return failed(arm, law_name, fop_controller_error(c));
        const double insns = board_insns(t0, t1) - overhead;
        if (k >= STEPS) {
            api += insns;
        } else {
            total += insns;
            lo = insns < lo ? insns : lo;
            hi = insns > hi ? insns : hi;
        }
        fop_plant_set_time(p, t);
        if (fop_plant_step(p, q, qd, tau, dt, 1) != FOP_OK)
            return failed(arm, law_name, fop_plant_error(p));
    }
    board_heap_seal(0);
    uint64_t h = 1469598103934665603ULL;
    const unsigned char *b = (const unsigned char *)tau;
    for (size_t i = 0; i < sizeof(double) * (size_t)n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
    board_puts("count ");
    board_puts(arm);
    board_puts(" ");
    board_puts(law_name);
    board_puts(" insns ");
    board_put_fixed(total / STEPS, 0);
    board_puts(" min ");
    board_put_fixed(lo, 0);
    board_puts(" max ");
    board_put_fixed(hi, 0);
    board_puts(" api ");
    board_put_fixed(api / API_STEPS, 0);
    board_puts(" heap_create ");
    board_put_long((long long)heap_create);
    board_puts(" stack_step ");
    board_put_long((long long)stack);
    board_puts(" tau_hash ");
    board_put_u64_hex(h);
    board_puts("\n");
    fop_trajectory_destroy(own);
    fop_plant_destroy(p);
    fop_controller_destroy(c);
    return 0;
}

int main(void) {
    board_counter_init();
    /* The counter's own cost: two readings with nothing between, averaged. */
    double overhead = 0;
    for (int k = 0; k < 1000; ++k) {
        const uint32_t t0 = board_ticks();
        const uint32_t t1 = board_ticks();
        overhead += board_insns(t0, t1);
    }
    overhead /= 1000;
    board_puts("calibration insns_per_tick ");
    board_put_fixed(board_insns_per_tick(), 3);
    board_puts(" overhead ");
    board_put_fixed(overhead, 2);
    board_puts("\n");
    int bad = 0;
#ifdef FOP_ONLY_ARM
    bad |= count_one(FOP_ONLY_ARM, FOP_ONLY_LAW, overhead);
#else
    for (unsigned a = 0; a < sizeof kArms / sizeof *kArms; ++a)
        for (unsigned l = 0; l < sizeof kLaws / sizeof *kLaws; ++l)
            bad |= count_one(kArms[a], kLaws[l], overhead);
#endif
    board_puts(bad ? "result FAILED\n" : "result ok\n");
    return bad;
}
