/* The guarantee monitor (fop_monitor, docs/monitor.md): the bound a law declares, every
 * check on hand-made samples (each reason fires alone and names its joint), the window from
 * the task's start, the loops that feed it (fop_loop_run, fop_loop_advance in chunks,
 * fop_rt_run), the robot check and refused configurations. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

#define NQ 3
#define DT 1e-4

static fop_monitor *make(double t0, const double *limit) {
    fop_monitor_config cfg;
    fop_monitor_config_default(&cfg);
    cfg.t0 = t0;
    cfg.torque_limit = limit;
    fop_monitor *m = NULL;
    CHECK_STATUS(fop_monitor_create(NULL, fop_law_builtin("foptsmc"), NULL, 0, DT, &cfg, &m),
                 FOP_OK);
    return m;
}

/* Feed a run sampled every h from 0 to t_end, every joint at rest on the reference (e = 0,
 * sigma = 0, command 1 N m) except where `edit` changes joint j. */
typedef void (*edit_fn)(const fop_monitor_summary *s, double t, int j, double *e,
                        double *sigma, double *cmd, double *applied);

static void feed(fop_monitor *m, double t_end, double h, edit_fn edit, int j) {
    fop_monitor_summary s;
    CHECK_STATUS(fop_monitor_get_summary(m, &s), FOP_OK);
    const long long n = (long long)llround(t_end / h);
    for (long long k = 0; k <= n; ++k) {
        const double t = k * h;
        double q[NQ], qd[NQ] = {0, 0, 0}, q_des[NQ] = {0.1, 0.2, 0.3}, qd_des[NQ] = {0, 0, 0};
        double sigma[NQ] = {0, 0, 0}, cmd[NQ] = {1, 1, 1}, applied[NQ] = {1, 1, 1};
        double e = 0.0;
        if (edit) edit(&s, t, j, &e, &sigma[j], &cmd[j], &applied[j]);
        for (int i = 0; i < NQ; ++i) q[i] = q_des[i] + (i == j ? e : 0.0);
        CHECK_STATUS(fop_monitor_update(m, t, q, qd, q_des, qd_des, sigma, cmd, applied),
                     FOP_OK);
    }
}

static void sigma_late(const fop_monitor_summary *s, double t, int j, double *e,
                       double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)cmd; (void)applied;
    /* Outside the layer (but within the tolerance after T2) until 10 ms late. */
    *sigma = t < s->t_sigma + 0.01 ? 1.5 * s->sigma_layer : 0.0;
}
static void sigma_late_and_out(const fop_monitor_summary *s, double t, int j, double *e,
                               double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)cmd; (void)applied;
    *sigma = t < s->t_sigma + 0.01 ? 5.0 * s->sigma_layer : 0.0;
}
static void sigma_just_in_time(const fop_monitor_summary *s, double t, int j, double *e,
                               double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)cmd; (void)applied;
    *sigma = t < s->t_sigma - 0.01 ? 5.0 * s->sigma_layer : 0.0;
}
static void leaves_layer(const fop_monitor_summary *s, double t, int j, double *e,
                         double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)cmd; (void)applied;
    /* Inside, then once 3 layers (beyond the default tolerance of 2) after t0 + T2. */
    const double at = s->t_sigma + 0.2;
    *sigma = t >= at && t < at + 1e-3 ? 3.0 * s->sigma_layer : 0.0;
}
static void chatters_inside_tolerance(const fop_monitor_summary *s, double t, int j,
                                      double *e, double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)cmd; (void)applied;
    *sigma = t >= s->t_sigma ? 1.5 * s->sigma_layer : 0.0;
}
static void misses_band(const fop_monitor_summary *s, double t, int j, double *e,
                        double *sigma, double *cmd, double *applied) {
    (void)j; (void)sigma; (void)cmd; (void)applied;
    *e = t >= s->t_band + 0.1 ? 2.0 * s->band : 0.0;
}
static void diverges(const fop_monitor_summary *s, double t, int j, double *e, double *sigma,
                     double *cmd, double *applied) {
    (void)j; (void)sigma; (void)cmd; (void)applied;
    *e = t >= s->t_band + 0.1 ? 2.0 * s->diverged_bands * s->band : 0.0;
}
static void saturates_after_t0(const fop_monitor_summary *s, double t, int j, double *e,
                               double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)sigma; (void)applied;
    if (fabs(t - (s->t0 + 0.05)) < 1e-9) *cmd = 25.0;  /* limit 10: 2.5x, once */
}
static void saturates_before_t0(const fop_monitor_summary *s, double t, int j, double *e,
                                double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)sigma; (void)applied;
    if (t < s->t0) *cmd = 25.0;
}
static void at_the_limit_by_rounding(const fop_monitor_summary *s, double t, int j,
                                     double *e, double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)sigma;
    if (t >= s->t0) {  /* a command at its limit of 10, 2 ulp above, clipped to it */
        *cmd = nextafter(nextafter(10.0, 11.0), 11.0);
        *applied = 10.0;
    }
}
static void clipped_by_the_user(const fop_monitor_summary *s, double t, int j, double *e,
                                double *sigma, double *cmd, double *applied) {
    (void)j; (void)e; (void)sigma; (void)cmd;
    if (fabs(t - (s->t0 + 0.05)) < 1e-9) *applied = 0.5;  /* the actuator gave less */
}

static void expect(const char *what, edit_fn edit, int flag, double t0, const double *limit) {
    fop_monitor *m = make(t0, limit);
    fop_monitor_summary s;
    fop_monitor_get_summary(m, &s);
    const int j = 1;
    feed(m, s.t_band + 0.5, 1e-3, edit, j);
    const int got = fop_monitor_reasons(m);
    if (got != flag) {
        fprintf(stderr, "%s: reasons %d, expected %d (%s)\n", what, got, flag,
                fop_monitor_message(m));
        ++check_failures;
    }
    CHECK(fop_monitor_held(m) == (flag == 0));
    for (int i = 0; i < NQ; ++i) CHECK(fop_monitor_joint_reasons(m, i) == (i == j ? flag : 0));
    const char *msg = fop_monitor_message(m);
    if (flag == 0) {
        CHECK(strcmp(msg, "held") == 0);
    } else {
        CHECK(strncmp(msg, "not held: ", 10) == 0);
        CHECK(strstr(msg, fop_monitor_reason_string(flag)) != NULL);
        CHECK(strstr(msg, "joint2") != NULL && strstr(msg, "joint1") == NULL);
    }
    fop_monitor_destroy(m);
}

static void reasons_on_hand_made_samples(void) {
    const double limit[NQ] = {10, 10, 10};
    expect("at rest on the reference", NULL, 0, 0.0, NULL);
    expect("sigma late", sigma_late, FOP_MONITOR_SIGMA_LATE, 0.0, NULL);
    expect("sigma late and out", sigma_late_and_out,
           FOP_MONITOR_SIGMA_LATE | FOP_MONITOR_LEFT_LAYER, 0.0, NULL);
    expect("sigma just in time", sigma_just_in_time, 0, 0.0, NULL);
    expect("left layer", leaves_layer, FOP_MONITOR_LEFT_LAYER, 0.0, NULL);
    expect("chatter inside the tolerance", chatters_inside_tolerance, 0, 0.0, NULL);
    expect("band missed", misses_band, FOP_MONITOR_BAND_MISSED, 0.0, NULL);
    expect("diverged", diverges, FOP_MONITOR_BAND_MISSED | FOP_MONITOR_DIVERGED, 0.0, NULL);
    expect("saturated", saturates_after_t0, FOP_MONITOR_SATURATED, 0.5, limit);
    expect("saturated before t0 only", saturates_before_t0, 0, 0.5, limit);
    expect("at the limit up to rounding", at_the_limit_by_rounding, 0, 0.5, limit);
    expect("applied is not the command", clipped_by_the_user, FOP_MONITOR_SATURATED, 0.5, NULL);
    /* A large error before t0 is not the task's: the window starts at t0. */
    expect("late window", sigma_late, FOP_MONITOR_SIGMA_LATE, 0.7, NULL);
}

static void figures_and_window(void) {
    const double limit[NQ] = {10, 10, 10};
    fop_monitor *m = make(0.5, limit);
    fop_monitor_summary s;
    fop_monitor_get_summary(m, &s);
    CHECK(s.t0 == 0.5 && s.t_sigma == 0.5 + s.t2 && s.t_band == 0.5 + s.t1 + s.t2);
    CHECK(s.samples == 0 && s.t_last == -1.0 && s.limited == 1);
    CHECK(fop_monitor_reasons(m) == FOP_MONITOR_TOO_SHORT);
    CHECK(strcmp(fop_monitor_message(m), "not held: too short") == 0);
    feed(m, s.t_band + 0.5, 1e-3, saturates_after_t0, 1);
    fop_monitor_get_summary(m, &s);
    CHECK(s.samples == (long long)llround((s.t_band + 0.5) / 1e-3) + 1);
    CHECK(s.window_samples == s.samples - 500);  /* t = 0 .. 0.499 are before t0 */
    fop_monitor_joint j;
    CHECK_STATUS(fop_monitor_get_joint(m, 1, &j), FOP_OK);
    CHECK(j.on_surface_from_t0 == 1 && j.sigma_reached_at == 0.5);
    CHECK(j.saturated == 1 && j.saturated_total == 1);
    CHECK(j.peak_command == 25.0 && j.peak_command_over_limit == 2.5 && j.torque_limit == 10);
    CHECK(j.max_abs_e_after == 0.0 && j.max_abs_sigma_after == 0.0 && j.abs_e_t0 == 0.0);
    CHECK_STATUS(fop_monitor_get_joint(m, 0, &j), FOP_OK);
    CHECK(j.saturated == 0 && j.peak_command == 1.0 && j.peak_command_over_limit == 0.1);
    CHECK_STATUS(fop_monitor_get_joint(m, NQ, &j), FOP_ERR_SIZE);
    CHECK(fop_monitor_joint_reasons(m, NQ) == -1 && fop_monitor_joint_reasons(m, -1) == -1);
    /* Reset: the settings stay, the samples go. */
    fop_monitor_reset(m);
    fop_monitor_get_summary(m, &s);
    CHECK(s.samples == 0 && s.t0 == 0.5 && fop_monitor_reasons(m) == FOP_MONITOR_TOO_SHORT);
    /* A non-finite sample is recorded as divergence. */
    double q[NQ] = {0, NAN, 0}, z[NQ] = {0, 0, 0};
    CHECK_STATUS(fop_monitor_update(m, 0.6, q, z, z, z, z, z, NULL), FOP_ERR_NONFINITE);
    CHECK(fop_monitor_reasons(m) & FOP_MONITOR_DIVERGED);
    CHECK_STATUS(fop_monitor_update(m, 0.6, NULL, z, z, z, z, z, NULL), FOP_ERR_NULL);
    fop_monitor_reset(m);
    fop_monitor_mark_failed(m);
    CHECK(fop_monitor_joint_reasons(m, 2) == FOP_MONITOR_DIVERGED);
    fop_monitor_destroy(m);
}

static void declared_bounds(void) {
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);
    double t1 = 0, t2 = 0, b1 = 0, b2 = 0, layer = 0;
    CHECK_STATUS(fop_foptsmc_predefined_time_bound(&p, NQ, &t1, &t2), FOP_OK);
    const char *laws[] = {"foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid"};
    for (int k = 0; k < 3; ++k) {
        CHECK_STATUS(fop_law_declared_bound(fop_law_builtin(laws[k]), NULL, 0, NQ, DT, &b1, &b2,
                                            &layer), FOP_OK);
        CHECK(b1 == t1 && b2 == t2 && layer == 10.0 * p.phi1 * DT);
    }
    /* The law's own gains and boundary layer. */
    const fop_law_desc *law = fop_law_builtin("foptsmc_tde");
    const int nv = fop_law_n_values(law);
    double *v = malloc(sizeof(double) * nv);
    fop_law_defaults(law, v, nv);
    v[fop_law_param_index(law, "a1")] = 2.0;
    v[fop_law_param_index(law, "boundary_layer")] = 0.05;
    p.a1 = 2.0;
    CHECK_STATUS(fop_foptsmc_predefined_time_bound(&p, NQ, &t1, &t2), FOP_OK);
    CHECK_STATUS(fop_law_declared_bound(law, v, nv, NQ, DT, &b1, &b2, &layer), FOP_OK);
    CHECK(b1 == t1 && b2 == t2 && layer == 0.05);
    CHECK_STATUS(fop_law_declared_bound(law, v, nv - 1, NQ, DT, &b1, &b2, &layer), FOP_ERR_SIZE);
    free(v);
    /* Laws without a bound are refused by name. */
    const char *none[] = {"baseline", "computed_torque", "super_twisting"};
    for (int k = 0; k < 3; ++k) {
        if (!fop_law_builtin(none[k])) continue;
        CHECK_STATUS(fop_law_declared_bound(fop_law_builtin(none[k]), NULL, 0, NQ, DT, NULL,
                                            NULL, NULL), FOP_ERR_CONFIG);
        CHECK_MSG("declares no predefined-time bound");
        fop_monitor *m = (fop_monitor *)1;
        CHECK_STATUS(fop_monitor_create(NULL, fop_law_builtin(none[k]), NULL, 0, DT, NULL, &m),
                     FOP_ERR_CONFIG);
        CHECK(m == NULL);
    }
    /* Refused configurations. */
    fop_monitor_config cfg;
    fop_monitor *m = NULL;
    const double bad_limit[NQ] = {1, 0, 1};
    struct { double t0, band, layer, tol, div; const double *lim; const char *word; } bad[] = {
        {-1, 1e-4, 0, 2, 100, NULL, "t0"},       {NAN, 1e-4, 0, 2, 100, NULL, "t0"},
        {0, 0, 0, 2, 100, NULL, "band"},         {0, 1e-4, -1, 2, 100, NULL, "sigma_layer"},
        {0, 1e-4, 0, 0.5, 100, NULL, "layer_tolerance"},
        {0, 1e-4, 0, 2, 0.5, NULL, "diverged_bands"},
        {0, 1e-4, 0, 2, 100, bad_limit, "torque_limit[1]"}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        fop_monitor_config_default(&cfg);
        cfg.t0 = bad[k].t0;
        cfg.band = bad[k].band;
        cfg.sigma_layer = bad[k].layer;
        cfg.layer_tolerance = bad[k].tol;
        cfg.diverged_bands = bad[k].div;
        cfg.torque_limit = bad[k].lim;
        CHECK_STATUS(fop_monitor_create(NULL, fop_law_builtin("foptsmc"), NULL, 0, DT, &cfg, &m),
                     FOP_ERR_PARAM);
        CHECK_MSG(bad[k].word);
    }
    CHECK_STATUS(fop_monitor_create(NULL, fop_law_builtin("foptsmc"), NULL, 0, 0.0, NULL, &m),
                 FOP_ERR_DT);
    CHECK_STATUS(fop_monitor_create_for(NULL, NULL, &m), FOP_ERR_NULL);
}

/* The library's loops feed it: the paper's scenario holds, in one run and in chunks. */
static void loops_feed_it(void) {
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc(NULL, DT, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_plant_create(&p), FOP_OK);
    fop_monitor *m = NULL, *chunked = NULL;
    CHECK_STATUS(fop_monitor_create_for(c, NULL, &m), FOP_OK);
    CHECK_STATUS(fop_monitor_create_for(c, NULL, &chunked), FOP_OK);
    fop_monitor_summary s;
    fop_monitor_get_summary(m, &s);
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = s.t_band + 0.05;
    fop_log log;
    memset(&log, 0, sizeof log);
    log.monitor = m;
    CHECK_STATUS(fop_loop_run(c, p, &cfg, &log, NULL), FOP_OK);
    CHECK(fop_monitor_held(m) == 1);
    fop_monitor_get_summary(m, &s);
    CHECK(s.samples == fop_loop_steps(&cfg, DT));
    fop_monitor_joint j;
    fop_monitor_get_joint(m, 0, &j);
    CHECK(j.abs_e_t0 > 0.19 && j.on_surface_from_t0 == 0 && j.sigma_reached_at > 0.0);
    /* Run again with the same monitor: fop_loop_run starts it afresh. */
    CHECK_STATUS(fop_loop_run(c, p, &cfg, &log, NULL), FOP_OK);
    fop_monitor_summary s2;
    fop_monitor_get_summary(m, &s2);
    CHECK(s2.samples == s.samples && fop_monitor_held(m) == 1);
    fop_loop *l = NULL;
    CHECK_STATUS(fop_loop_create(c, p, &cfg, &l), FOP_OK);
    fop_log clog;
    memset(&clog, 0, sizeof clog);
    clog.monitor = chunked;
    while (fop_loop_position(l) < fop_loop_length(l))
        CHECK_STATUS(fop_loop_advance(l, 7777, &clog, NULL, NULL), FOP_OK);
    fop_monitor_get_summary(chunked, &s2);
    CHECK(s2.samples == s.samples && s2.reasons == s.reasons);
    for (int i = 0; i < NQ; ++i) {
        fop_monitor_joint a, b;
        fop_monitor_get_joint(m, i, &a);
        fop_monitor_get_joint(chunked, i, &b);
        CHECK(memcmp(&a, &b, sizeof a) == 0);
    }
    fop_loop_destroy(l);
    /* Under a torque limit the loop's command saturates at the start: not held. */
    double limit[NQ] = {40, 40, 40};
    fop_monitor_config mc;
    fop_monitor_config_default(&mc);
    mc.torque_limit = limit;
    fop_monitor *lim = NULL;
    CHECK_STATUS(fop_monitor_create_for(c, &mc, &lim), FOP_OK);
    cfg.io.torque_limit = limit;
    log.monitor = lim;
    log.tau_command = NULL;
    CHECK_STATUS(fop_loop_run(c, p, &cfg, &log, NULL), FOP_OK);
    CHECK(fop_monitor_reasons(lim) & FOP_MONITOR_SATURATED);
    long long counted = 0;
    for (int i = 0; i < NQ; ++i) {
        fop_monitor_get_joint(lim, i, &j);
        CHECK(j.saturated == log.saturated[i] && j.saturated_total == log.saturated[i]);
        counted += j.saturated;
    }
    CHECK(counted > 0);
    cfg.io.torque_limit = NULL;
    /* The wall-clock runner feeds it too (a short run: too short for the bound). */
    fop_rt_config rt;
    fop_rt_config_default(&rt);
    rt.cycles = 200;
    rt.use_fifo = rt.use_mlockall = 0;
    rt.monitor = m;
    fop_rt_result res;
    CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_OK);
    fop_monitor_get_summary(m, &s2);
    CHECK(s2.samples == 200 && fop_monitor_reasons(m) == FOP_MONITOR_TOO_SHORT);
    /* A monitor of another robot is refused by every loop. */
    if (fop_robot_ur5()) {
        fop_controller *cu = NULL;
        fop_monitor *mu = NULL;
        CHECK_STATUS(fop_controller_create_foptsmc_for(fop_robot_ur5(), NULL, DT, NULL, &cu),
                     FOP_OK);
        CHECK_STATUS(fop_monitor_create_for(cu, NULL, &mu), FOP_OK);
        CHECK(fop_monitor_nq(mu) == 6);
        log.monitor = mu;
        CHECK_STATUS(fop_loop_run(c, p, &cfg, &log, NULL), FOP_ERR_ROBOT);
        CHECK_MSG("monitor");
        rt.monitor = mu;
        CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_ERR_ROBOT);
        fop_monitor_destroy(mu);
        fop_controller_destroy(cu);
    }
    fop_monitor_destroy(lim);
    fop_monitor_destroy(chunked);
    fop_monitor_destroy(m);
    fop_plant_destroy(p);
    fop_controller_destroy(c);
}

static void task_start(void) {
    CHECK(fop_monitor_task_start(NULL) == 0.0);
    CHECK(fop_monitor_task_start(fop_trajectory_paper()) == 0.0);
    const double q0[NQ] = {0, 0, 0};
    fop_trajectory *ss = NULL;
    CHECK_STATUS(fop_trajectory_create_smooth_start(fop_trajectory_paper(), q0, NULL, 0.75, &ss),
                 FOP_OK);
    CHECK(fop_monitor_task_start(ss) == 0.75);
    fop_trajectory_destroy(ss);
    CHECK(strcmp(fop_monitor_reason_string(FOP_MONITOR_LEFT_LAYER), "left layer") == 0);
    CHECK(strcmp(fop_monitor_reason_string(3), "") == 0);
    CHECK(fop_monitor_held(NULL) == 0 && fop_monitor_reasons(NULL) == -1);
}

int main(void) {
    reasons_on_hand_made_samples();
    figures_and_window();
    declared_bounds();
    loops_feed_it();
    task_start();
    return CHECK_REPORT("test_monitor");
}
