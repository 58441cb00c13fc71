/* Proof of the real-time contract: no heap allocation in fop_frac_step,
 * fop_controller_step, fop_controller_step_traj, fop_plant_step, fop_trajectory_eval
 * (every kind, smooth starts included), fop_monitor_update and the monitor's getters and
 * message (alone and fed by fop_loop_run, fop_loop_advance and fop_rt_run), fop_loop_run or
 * fop_loop_advance (for the built-in robot, a robot created from a descriptor, every kind of
 * trajectory, and with torque limits, noise, quantisation and decimation switched on).
 *
 * This program interposes malloc and friends (forwarding to glibc's __libc_* entry points)
 * and counts every call made while `counting` is set.  Built without sanitizers, which
 * interpose the allocator themselves. */
#include <stddef.h>
#include <stdlib.h>

#include "check.h"
#include "foptsmc.h"

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
extern void __libc_free(void *);

static volatile int counting = 0;
static volatile long n_alloc = 0, n_free = 0;

void *malloc(size_t n) {
    if (counting) ++n_alloc;
    return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
    if (counting) ++n_alloc;
    return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
    if (counting) ++n_alloc;
    return __libc_realloc(p, n);
}
void *memalign(size_t al, size_t n) {
    if (counting) ++n_alloc;
    return __libc_memalign(al, n);
}
void *aligned_alloc(size_t al, size_t n) {
    if (counting) ++n_alloc;
    return __libc_memalign(al, n);
}
int posix_memalign(void **out, size_t al, size_t n) {
    if (counting) ++n_alloc;
    *out = __libc_memalign(al, n);
    return *out ? 0 : 12;
}
void free(void *p) {
    if (counting) ++n_free;
    __libc_free(p);
}

/* The robot-agnostic API: trajectories of all three kinds, controllers and plants made
 * with the _for constructors (built-in robot and a robot from fop_robot_create), and loops on
 * a sinusoid and on a sampled trajectory. */
static void robot_agnostic_paths(void) {
    enum { NQ = 3, NS = 1001 };
    const double center[NQ] = {0.0, 0.3, -0.2}, amplitude[NQ] = {0.5, 0.4, 0.3},
                 omega[NQ] = {1.0, 2.0, 1.5}, phase[NQ] = {0.0, 0.5, 1.0};
    fop_trajectory *sin3 = NULL, *samp = NULL, *sin12 = NULL;
    CHECK_STATUS(fop_trajectory_create_sinusoid(NQ, center, amplitude, omega, phase, &sin3),
                 FOP_OK);
    double c12[12] = {0}, a12[12], w12[12];
    for (int i = 0; i < 12; ++i) {
        a12[i] = 0.1 * (i + 1);
        w12[i] = 0.5 * (i + 1);
    }
    CHECK_STATUS(fop_trajectory_create_sinusoid(12, c12, a12, w12, NULL, &sin12), FOP_OK);
    /* Samples of the sinusoid on a 1 ms grid over 1 s. */
    double *sq = malloc(sizeof(double) * NS * NQ), *sqd = malloc(sizeof(double) * NS * NQ),
           *sqdd = malloc(sizeof(double) * NS * NQ);
    for (int k = 0; k < NS; ++k)
        CHECK_STATUS(fop_trajectory_eval(sin3, k * 1e-3, sq + k * NQ, sqd + k * NQ,
                                         sqdd + k * NQ), FOP_OK);
    CHECK_STATUS(fop_trajectory_create_samples(NQ, NS, 0.0, 1e-3, sq, sqd, sqdd, &samp), FOP_OK);
    free(sq);
    free(sqd);
    free(sqdd);
    /* A smooth start into the sampled trajectory (its eval calls the task's, then the
     * generated blend). */
    fop_trajectory *smooth = NULL;
    const double start[NQ] = {-0.2, 0.1, -0.4};
    CHECK_STATUS(fop_trajectory_create_smooth_start(samp, start, NULL, 0.3, &smooth), FOP_OK);

    fop_robot *made = NULL;
    CHECK_STATUS(fop_robot_create(fop_robot_desc_puma560(), &made), FOP_OK);
    const fop_robot *robots[2] = {fop_robot_puma560(), made};
    fop_controller *cf[2] = {NULL, NULL}, *cb[2] = {NULL, NULL};
    fop_plant *pl[2] = {NULL, NULL};
    fop_frac_config glcfg = {FOP_FRAC_GL, 500, 0, 0};
    for (int r = 0; r < 2; ++r) {
        CHECK_STATUS(fop_controller_create_foptsmc_for(robots[r], NULL, 1e-4, NULL, &cf[r]),
                     FOP_OK);
        CHECK_STATUS(fop_controller_create_baseline_for(robots[r], NULL, 1e-4, &glcfg, &cb[r]),
                     FOP_OK);
        CHECK_STATUS(fop_plant_create_for(robots[r], &pl[r]), FOP_OK);
    }

    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = 0.5;
    cfg.substeps = 2;
    long long n = fop_loop_samples(&cfg, 1e-4);
    double *e = calloc((size_t)(NQ * n), sizeof(double)), *tau = calloc((size_t)(NQ * n), sizeof(double));
    double *t = calloc((size_t)n, sizeof(double));
    fop_log log = {n, t, NULL, NULL, NULL, NULL, e, tau, NULL};
    long long written_sin = 0, written_samp = 0, written_made = 0;
    int st[8] = {0};

    double q[2][NQ] = {{-0.2, 0.1, -0.4}, {-0.2, 0.1, -0.4}}, qd[2][NQ] = {{0}, {0}};
    double qs[12], qds[12], qdds[12], u[NQ], sg[NQ];
    int eval_bad = 0, step_bad = 0;
    counting = 1;
    const fop_trajectory *all[5] = {fop_trajectory_paper(), sin3, samp, sin12, smooth};
    for (int k = 0; k < 1000; ++k)
        for (int j = 0; j < 5; ++j)
            eval_bad += fop_trajectory_eval(all[j], k * 1.1e-3 - 0.05, qs, qds, qdds) != FOP_OK;
    for (int k = 0; k < 1000; ++k) {
        for (int r = 0; r < 2; ++r) {
            eval_bad += fop_trajectory_eval(r ? samp : sin3, k * 1e-4, qs, qds, qdds) != FOP_OK;
            step_bad += fop_controller_step(cf[r], q[r], qd[r], qs, qds, qdds, u, sg) != FOP_OK;
            step_bad += fop_controller_step(cb[r], q[r], qd[r], qs, qds, qdds, u, sg) != FOP_OK;
            step_bad += fop_controller_step_traj(cf[r], r ? samp : sin3, k * 1e-4, q[r], qd[r],
                                                 u, sg) != FOP_OK;
            step_bad += fop_plant_step(pl[r], q[r], qd[r], u, 1e-4, 2) != FOP_OK;
        }
    }
    /* Error paths of eval and of the _for objects. */
    fop_trajectory_eval(samp, NAN, qs, qds, qdds);
    fop_trajectory_eval(NULL, 0.0, qs, qds, qdds);
    double bad[NQ] = {0, INFINITY, 0};
    fop_controller_step(cf[1], bad, qd[1], qs, qds, qdds, u, sg);
    fop_plant_step(pl[1], bad, qd[1], u, 1e-4, 1);
    /* Loops: sinusoid and samples, built-in and created robot, both controller kinds. */
    cfg.trajectory = sin3;
    st[0] = fop_loop_run(cf[0], pl[0], &cfg, &log, &written_sin);
    st[1] = fop_loop_run(cb[0], pl[0], &cfg, &log, NULL);
    cfg.trajectory = samp;
    st[2] = fop_loop_run(cf[0], pl[0], &cfg, &log, &written_samp);
    st[3] = fop_loop_run(cb[1], pl[1], &cfg, &log, NULL);
    cfg.trajectory = sin3;
    st[4] = fop_loop_run(cf[1], pl[1], &cfg, &log, &written_made);
    /* A refused loop (trajectory of another nq) does not allocate either. */
    cfg.trajectory = sin12;
    st[5] = fop_loop_run(cf[1], pl[1], &cfg, &log, NULL);
    counting = 0;

    CHECK(eval_bad == 0);
    CHECK(step_bad == 0);
    for (int k = 0; k < 5; ++k) CHECK_STATUS(st[k], FOP_OK);
    CHECK_STATUS(st[5], FOP_ERR_ROBOT);
    CHECK(written_sin == n && written_samp == n && written_made == n);
    printf("allocations in the robot-agnostic paths: %ld, frees: %ld\n", n_alloc, n_free);
    CHECK(n_alloc == 0);
    CHECK(n_free == 0);

    free(e);
    free(tau);
    free(t);
    for (int r = 0; r < 2; ++r) {
        fop_controller_destroy(cf[r]);
        fop_controller_destroy(cb[r]);
        fop_plant_destroy(pl[r]);
    }
    fop_robot_destroy(made);
    fop_trajectory_destroy(sin3);
    fop_trajectory_destroy(sin12);
    fop_trajectory_destroy(smooth);
    fop_trajectory_destroy(samp);
}

/* The guarantee monitor: created before counting; update (every sample, noise and a torque
 * limit on), the getters, the message (built without stdio) and reset, alone and inside
 * every loop that feeds it. */
static void monitor_paths(void) {
    enum { NQ = 3 };
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_plant_create(&p), FOP_OK);
    const double limit[NQ] = {40.0, 40.0, 40.0};
    fop_monitor_config mc;
    fop_monitor_config_default(&mc);
    mc.t0 = 0.01;
    mc.torque_limit = limit;
    fop_monitor *m = NULL;
    CHECK_STATUS(fop_monitor_create_for(c, &mc, &m), FOP_OK);
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = 0.05;
    cfg.io.torque_limit = limit;
    for (int i = 0; i < NQ; ++i) cfg.io.noise_std_q[i] = 1e-6;
    cfg.io.seed = 7;
    fop_log log;
    memset(&log, 0, sizeof log);
    log.monitor = m;
    fop_loop *l = NULL;
    CHECK_STATUS(fop_loop_create(c, p, &cfg, &l), FOP_OK);
    fop_rt_config rt;
    fop_rt_config_default(&rt);
    rt.cycles = 50;
    rt.use_fifo = rt.use_mlockall = 0;
    rt.monitor = m;
    fop_rt_result res;
    fop_monitor_summary sum;
    fop_monitor_joint joint;
    double q[NQ] = {0.1, 0.2, 0.3}, qd[NQ] = {0, 0, 0}, sigma[NQ] = {1e-3, 0, 0},
           cmd[NQ] = {50, 1, 1}, applied[NQ] = {40, 1, 1}, qdes[NQ] = {0, 0, 0};
    int st[4] = {-1, -1, -1, -1}, held = -1, reasons = -1;
    size_t len = 0;
    n_alloc = n_free = 0;
    counting = 1;
    for (int k = 0; k < 1000; ++k) {
        q[0] = 1e-3 * k;
        fop_monitor_update(m, 1e-3 * k, q, qd, qdes, qd, sigma, cmd, applied);
    }
    fop_monitor_update(m, 1.0, q, qd, qdes, NULL, sigma, cmd, NULL);
    held = fop_monitor_held(m);
    reasons = fop_monitor_reasons(m);
    len = strlen(fop_monitor_message(m));
    fop_monitor_get_summary(m, &sum);
    fop_monitor_get_joint(m, 0, &joint);
    fop_monitor_reset(m);
    st[0] = fop_loop_run(c, p, &cfg, &log, NULL);
    st[1] = fop_loop_advance(l, 200, &log, NULL, NULL);
    st[2] = fop_loop_advance(l, 1000, &log, NULL, NULL);
    st[3] = fop_rt_run(c, p, &rt, &res, NULL, NULL);
    len += strlen(fop_monitor_message(m));
    counting = 0;
    for (int k = 0; k < 4; ++k) CHECK_STATUS(st[k], FOP_OK);
    CHECK(held == 0 && (reasons & FOP_MONITOR_SATURATED) && len > 20);
    CHECK(sum.samples == 1001 && joint.saturated > 0);
    printf("allocations in the monitor paths: %ld, frees: %ld\n", n_alloc, n_free);
    CHECK(n_alloc == 0);
    CHECK(n_free == 0);
    fop_loop_destroy(l);
    fop_monitor_destroy(m);
    fop_plant_destroy(p);
    fop_controller_destroy(c);
}

/* fop_controller_set_params / set_param between steps: accepted and refused calls (the
 * refusal formats its message into the per-thread buffer, without allocating). */
static void set_params_paths(void) {
    fop_controller *c = NULL, *b = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_controller_create_baseline(NULL, 1e-4, NULL, &b), FOP_OK);
    const int np = fop_law_n_values(fop_controller_law(c));
    double p[FOP_MAX_LAW_VALUES], pb[FOP_MAX_LAW_VALUES];
    CHECK_STATUS(fop_controller_get_params(c, p, FOP_MAX_LAW_VALUES), FOP_OK);
    CHECK_STATUS(fop_controller_get_params(b, pb, FOP_MAX_LAW_VALUES), FOP_OK);
    const int nb = fop_law_n_values(fop_controller_law(b));
    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0}, qs[3], qds[3], qdds[3], u[3];
    const double kp = 12.0, bad_g1 = 1.2, three[3] = {0.5, 0.6, 0.7};
    int s_ok = -1, s_bad = -1, s_name = -1, s_bad_name = -1, s_order = -1, s_ok_b = -1;
    counting = 1;
    for (int k = 0; k < 200; ++k) {
        fop_paper_trajectory(k * 1e-4, qs, qds, qdds);
        p[0] = 6.0 + 1e-3 * k; /* a1 */
        s_ok = fop_controller_set_params(c, p, np);
        fop_controller_step(c, q, qd, qs, qds, qdds, u, NULL);
        s_name = fop_controller_set_param(c, "b1", &kp, 1);
        s_ok_b = fop_controller_set_param(b, "kappa0", three, 1);
        fop_controller_step(b, q, qd, qs, qds, qdds, u, NULL);
    }
    p[0] = -1.0;
    s_bad = fop_controller_set_params(c, p, np);
    s_bad_name = fop_controller_set_param(b, "g1", &bad_g1, 1);
    pb[nb - 1] = 0.5; /* alpha: fixed at create */
    s_order = fop_controller_set_params(b, pb, nb);
    counting = 0;
    CHECK_STATUS(s_ok, FOP_OK);
    CHECK_STATUS(s_name, FOP_OK);
    CHECK_STATUS(s_ok_b, FOP_OK);
    CHECK_STATUS(s_bad, FOP_ERR_PARAM);
    CHECK_STATUS(s_bad_name, FOP_ERR_PARAM);
    CHECK_STATUS(s_order, FOP_ERR_PARAM);
    fop_controller_destroy(c);
    fop_controller_destroy(b);
}

int main(void) {
    /* Sanity: the interposition sees allocations at all. */
    counting = 1;
    void *probe = malloc(16);
    counting = 0;
    free(probe);
    CHECK(n_alloc == 1);
    n_alloc = n_free = 0;

    set_params_paths();
    monitor_paths();
    CHECK(n_alloc == 0);

    fop_controller *c = NULL;
    fop_plant *plant = NULL;
    fop_frac *gl = NULL;
    fop_frac_config glcfg = {FOP_FRAC_GL, 1000, 0, 0};
    CHECK_STATUS(fop_controller_create_foptsmc(NULL, 1e-4, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_plant_create(&plant), FOP_OK);
    CHECK_STATUS(fop_frac_create(0.3, 1e-4, 3, &glcfg, &gl), FOP_OK);
    fop_controller *b = NULL;
    CHECK_STATUS(fop_controller_create_baseline(NULL, 1e-4, NULL, &b), FOP_OK);

    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = 1.0;
    long long n = fop_loop_samples(&cfg, 1e-4);
    double *e = calloc(3 * n, sizeof(double)), *tau = calloc(3 * n, sizeof(double));
    fop_log log = {n, NULL, NULL, NULL, NULL, NULL, e, tau, NULL};
    long long written = 0;

    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0}, qs[3], qds[3], qdds[3], u[3], sg[3];
    double x[3] = {1, -1, 1}, da[3], d1a[3];
    counting = 1;
    for (int k = 0; k < 2000; ++k) {
        fop_paper_trajectory(k * 1e-4, qs, qds, qdds);
        fop_controller_step(c, q, qd, qs, qds, qdds, u, sg);
        fop_plant_step(plant, q, qd, u, 1e-4, 2);
        fop_frac_step(gl, x, da, d1a);
        fop_controller_step(b, q, qd, qs, qds, qdds, u, sg);
    }
    /* Error paths of the steps do not allocate either. */
    double bad[3] = {NAN, 0, 0};
    fop_controller_step(c, bad, qd, qs, qds, qdds, u, sg);
    fop_plant_step(plant, bad, qd, u, 1e-4, 1);
    int status = fop_loop_run(c, plant, &cfg, &log, &written);
    int status_b = fop_loop_run(b, plant, &cfg, &log, &written);
    counting = 0;

    /* Every scenario option on, and the chunked loop (created before counting). */
    const double limit[3] = {97.6, 186.4, 89.4};
    fop_loop_config opt = cfg;
    opt.io.torque_limit = limit;
    opt.log_every = 3;
    opt.io.seed = 9;
    for (int i = 0; i < 3; ++i) {
        opt.io.noise_std_q[i] = 1e-4;
        opt.io.noise_std_qd[i] = 1e-2;
        opt.io.quantum_q[i] = 1e-5;
    }
    double *cmd = calloc(3 * n, sizeof(double));
    fop_log log_opt = log;
    log_opt.tau_command = cmd;
    fop_loop *chunked = NULL;
    CHECK_STATUS(fop_loop_create(c, plant, &opt, &chunked), FOP_OK);
    long long written_opt = 0, done_chunks = 0, step_done = 0;
    counting = 1;
    int status_opt = fop_loop_run(b, plant, &opt, &log_opt, &written_opt);
    int status_chunk = FOP_OK;
    do {
        status_chunk = fop_loop_advance(chunked, 777, &log_opt, &step_done, NULL);
        done_chunks += step_done;
    } while (status_chunk == FOP_OK && step_done > 0);
    double t_state, q_state[3];
    fop_loop_state(chunked, &t_state, q_state, NULL);
    counting = 0;
    CHECK_STATUS(status_opt, FOP_OK);
    CHECK_STATUS(status_chunk, FOP_OK);
    CHECK(written_opt == (n - 1) / 3 + 1);
    CHECK(done_chunks == fop_loop_steps(&opt, 1e-4));
    fop_loop_destroy(chunked);
    free(cmd);
    CHECK_STATUS(status_b, FOP_OK);
    CHECK_STATUS(status, FOP_OK);
    CHECK(written == n);
    printf("allocations while stepping: %ld, frees: %ld\n", n_alloc, n_free);
    CHECK(n_alloc == 0);
    CHECK(n_free == 0);

    n_alloc = n_free = 0;
    robot_agnostic_paths();

    free(e);
    free(tau);
    fop_frac_destroy(gl);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    fop_controller_destroy(b);
    return CHECK_REPORT("test_no_alloc");
}
