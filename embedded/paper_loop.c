/* The paper's closed loop (PUMA 560, FoPtSMC with Table 1's gains, the generated plant of
 * eq. 3 with its uncertainty terms, RK4, dt = 1e-4 s) for T seconds, as fop_loop_run runs it
 * (t_k = k dt; trajectory, controller step, plant step with the plant's clock set to t_k),
 * built for the emulated Cortex-M images and for the host alike, so that the two logs can
 * be compared (scripts/embedded_ci.sh, embedded/compare_logs.py).
 *
 * Output, one line each:
 *   samples N dt <hex>
 *   s K q0 q1 q2 qd0 qd1 qd2 tau0 tau1 tau2 sigma0 sigma1 sigma2   (every EVERY-th sample
 *                                                                  and the last; bits, hex)
 *   hash <FNV-1a 64 of the bits of q, qd, tau, sigma of every sample>
 *   max_e_after <hex>   max |q - q_des| over t >= T1 + T2 (paper's bound; -1 if T < T1+T2)
 *   heap_create <bytes> stack_step <bytes>  (the images only)
 *   result ok
 * Arguments (compile-time): FOP_LOOP_SECONDS (default 1), FOP_LOOP_EVERY (default 100).
 * The heap is sealed between create and destroy: a step that allocated would end the
 * image with status 3 (heap.c). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "board.h"
#include "foptsmc.h"

#ifndef FOP_LOOP_SECONDS
#define FOP_LOOP_SECONDS 1.0
#endif
#ifndef FOP_LOOP_EVERY
#define FOP_LOOP_EVERY 100
#endif

static uint64_t fnv(uint64_t h, const double *v, int n) {
    const unsigned char *b = (const unsigned char *)v;
    for (size_t i = 0; i < sizeof(double) * (size_t)n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

static void put_row(long long k, const double *q, const double *qd, const double *tau,
                    const double *sigma) {
    board_puts("s ");
    board_put_long(k);
    const double *rows[4] = {q, qd, tau, sigma};
    for (int r = 0; r < 4; ++r)
        for (int i = 0; i < 3; ++i) {
            board_puts(" ");
            board_put_double_hex(rows[r][i]);
        }
    board_puts("\n");
}

static int fail(const char *what, int s) {
    board_puts("error: ");
    board_puts(what);
    board_puts(": ");
    board_puts(fop_status_string(s));
    board_puts("\n");
    return 2;
}

int main(void) {
    board_counter_init();
    const double dt = 1e-4;
    fop_foptsmc_params par;
    fop_foptsmc_params_default(&par);
    double t1 = 0, t2 = 0;
    int s = fop_foptsmc_predefined_time_bound(&par, 3, &t1, &t2);
    if (s != FOP_OK) return fail("bound", s);
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    s = fop_controller_create_foptsmc(&par, dt, NULL, &c);
    if (s != FOP_OK) return fail(fop_last_error(), s);
    s = fop_plant_create(&p);
    if (s != FOP_OK) return fail(fop_last_error(), s);
    const fop_trajectory *tr = fop_trajectory_paper();
    /* The guarantee monitor, as a user's loop on the board would run it (created with the
     * controller, before the heap is sealed; fop_monitor_update allocates nothing). */
    fop_monitor_config mcfg;
    fop_monitor_config_default(&mcfg);
    fop_monitor *mon = NULL;
    s = fop_monitor_create_for(c, &mcfg, &mon);
    if (s != FOP_OK) return fail(fop_last_error(), s);
    const size_t heap_create = board_heap_used();
    board_heap_seal(1);

    /* fop_loop_config_default's: x(0) = (-0.2, -0.2, -0.2) rad, xd(0) = 0; n_steps + 1
     * samples, n_steps = round(T / dt) (the host build checks both against fop_loop_run). */
    const long long n = (long long)(FOP_LOOP_SECONDS / dt + 0.5) + 1;
    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0};
    double qdes[3], qddes[3], qdddes[3], tau[3], sigma[3];
    board_puts("samples ");
    board_put_long(n);
    board_puts(" dt ");
    board_put_double_hex(dt);
    board_puts("\n");
    uint64_t h = 1469598103934665603ULL;
    double max_e_after = -1.0;
    size_t stack_step = 0;
    for (long long k = 0; k < n; ++k) {
        const double t = (double)k * dt;
        s = fop_trajectory_eval(tr, t, qdes, qddes, qdddes);
        if (s != FOP_OK) return fail("trajectory", s);
        if (k == 1) board_stack_paint();
        s = fop_controller_step(c, q, qd, qdes, qddes, qdddes, tau, sigma);
        if (k == 1) stack_step = board_stack_used();
        if (s != FOP_OK) return fail(fop_controller_error(c), s);
        h = fnv(fnv(fnv(fnv(h, q, 3), qd, 3), tau, 3), sigma, 3);
        s = fop_monitor_update(mon, t, q, qd, qdes, qddes, sigma, tau, tau);
        if (s != FOP_OK) return fail("fop_monitor_update", s);
        if (t >= t1 + t2)
            for (int i = 0; i < 3; ++i) {
                const double e = fabs(q[i] - qdes[i]);
                if (e > max_e_after) max_e_after = e;
            }
        if (k % FOP_LOOP_EVERY == 0 || k + 1 == n) put_row(k, q, qd, tau, sigma);
        if (k + 1 < n) {
            fop_plant_set_time(p, t);
            s = fop_plant_step(p, q, qd, tau, dt, 1);
            if (s != FOP_OK) return fail(fop_plant_error(p), s);
        }
    }
    board_heap_seal(0);
    board_puts("hash ");
    board_put_u64_hex(h);
    board_puts("\nmax_e_after ");
    board_put_double_hex(max_e_after);
    board_puts("\nT1_T2 ");
    board_put_fixed(t1 + t2, 4);
    board_puts("\nheap_create ");
    board_put_long((long long)heap_create);
    board_puts(" stack_step ");
    board_put_long((long long)stack_step);
    board_puts("\nmonitor held ");
    board_put_long(fop_monitor_held(mon));
    board_puts(" reasons ");
    board_put_long(fop_monitor_reasons(mon));
    board_puts(" (");
    board_puts(fop_monitor_message(mon));
    board_puts(")\n");
#ifdef FOP_HOST_CHECK
    /* The host's own loop, fop_loop_run (loop.cpp, not part of the embedded core), over the
     * same run: the same hash, or this program fails. */
    {
        fop_loop_config cfg;
        fop_loop_config_default(&cfg);
        cfg.t_final = FOP_LOOP_SECONDS;
        if (fop_loop_steps(&cfg, dt) != n) return fail("fop_loop_steps differs", 1);
        static double lq[3 * 200001], lqd[3 * 200001], ltau[3 * 200001], lsig[3 * 200001];
        if (n > 200001) return fail("run too long for the check", 1);
        fop_log log;
        memset(&log, 0, sizeof log);
        log.capacity = n;
        log.q = lq;
        log.qd = lqd;
        log.tau = ltau;
        log.sigma = lsig;
        long long written = 0;
        s = fop_loop_run(c, p, &cfg, &log, &written);
        if (s != FOP_OK || written != n) return fail(fop_last_error(), s);
        uint64_t g = 1469598103934665603ULL;
        for (long long k = 0; k < n; ++k)
            g = fnv(fnv(fnv(fnv(g, lq + 3 * k, 3), lqd + 3 * k, 3), ltau + 3 * k, 3), lsig + 3 * k, 3);
        board_puts(g == h ? "fop_loop_run_hash equal\n" : "fop_loop_run_hash DIFFERENT\n");
        if (g != h) return 1;
    }
#endif
    fop_monitor_destroy(mon);
    fop_plant_destroy(p);
    fop_controller_destroy(c);
    board_puts("result ok\n");
    return 0;
}
