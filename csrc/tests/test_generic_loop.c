/* The robot-agnostic closed loop: the built-in PUMA 560 on a sinusoid and on a sampled
 * trajectory through fop_loop_config.trajectory, convergence within the predefined time,
 * trajectory / robot mismatches, the paper's trajectory as the NULL default, determinism,
 * the disturbance scale, and the wall-clock runner on a given trajectory. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

#define NQ 3
#define DT 1e-4

/* A full log of n samples for nq joints (one block, freed by log_free). */
typedef struct {
    fop_log log;
    double *block;
    long long n;
    int nq;
} full_log;

static void log_alloc(full_log *l, long long n, int nq) {
    l->n = n;
    l->nq = nq;
    l->block = calloc((size_t)(n + 7 * n * nq), sizeof(double));
    double *b = l->block;
    l->log.capacity = n;
    l->log.t = b;
    b += n;
    double **v[] = {&l->log.q, &l->log.qd, &l->log.q_des, &l->log.qd_des,
                    &l->log.e, &l->log.tau, &l->log.sigma};
    for (int k = 0; k < 7; ++k) {
        *v[k] = b;
        b += n * nq;
    }
}

static void log_free(full_log *l) { free(l->block); }

static int log_equal(const full_log *a, const full_log *b) {
    return a->n == b->n && a->nq == b->nq &&
           memcmp(a->block, b->block, sizeof(double) * (size_t)(a->n + 7 * a->n * a->nq)) == 0;
}

/* The first m samples of every array of a equal those of b (the loop is causal: a shorter
 * run is a bit-exact prefix of a longer one). */
static int log_prefix_equal(const full_log *a, const full_log *b, long long m) {
    if (a->nq != b->nq || m > a->n || m > b->n) return 0;
    const size_t nq = (size_t)a->nq;
    if (memcmp(a->log.t, b->log.t, sizeof(double) * (size_t)m) != 0) return 0;
    const double *va[] = {a->log.q, a->log.qd, a->log.q_des, a->log.qd_des,
                          a->log.e, a->log.tau, a->log.sigma};
    const double *vb[] = {b->log.q, b->log.qd, b->log.q_des, b->log.qd_des,
                          b->log.e, b->log.tau, b->log.sigma};
    for (int k = 0; k < 7; ++k)
        if (memcmp(va[k], vb[k], sizeof(double) * (size_t)m * nq) != 0) return 0;
    return 1;
}

/* max |e| over samples k >= k0. */
static double max_err_from(const full_log *l, long long k0) {
    double m = 0;
    for (long long k = k0; k < l->n; ++k)
        for (int i = 0; i < l->nq; ++i) m = fmax(m, fabs(l->log.e[k * l->nq + i]));
    return m;
}

int main(void) {
    const double center[NQ] = {0.0, 0.3, -0.2}, amplitude[NQ] = {0.5, 0.4, 0.3},
                 omega[NQ] = {1.0, 2.0, 1.5}, phase[NQ] = {0.0, 0.5, 1.0};
    fop_trajectory *sin3 = NULL;
    CHECK_STATUS(fop_trajectory_create_sinusoid(NQ, center, amplitude, omega, phase, &sin3),
                 FOP_OK);

    fop_foptsmc_params params;
    fop_foptsmc_params_default(&params);
    double t1 = 0, t2 = 0;
    CHECK_STATUS(fop_foptsmc_predefined_time_bound(&params, NQ, &t1, &t2), FOP_OK);
    printf("predefined-time bound: T1 = %g s, T2 = %g s\n", t1, t2);
    CHECK(t1 > 0 && t2 > 0 && t1 + t2 < 4.0);

    fop_controller *c = NULL;
    fop_plant *p = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc_for(fop_robot_puma560(), &params, DT, NULL, &c),
                 FOP_OK);
    CHECK_STATUS(fop_plant_create_for(fop_robot_puma560(), &p), FOP_OK);

    /* --- sinusoid, 4 s from 0.2 rad off the trajectory: converges ---------------------- */
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = 4.0;
    cfg.trajectory = sin3;
    double qs0[NQ], qds0[NQ], qdds0[NQ];
    CHECK_STATUS(fop_trajectory_eval(sin3, 0.0, qs0, qds0, qdds0), FOP_OK);
    for (int i = 0; i < NQ; ++i) {
        cfg.q0[i] = qs0[i] - 0.2;
        cfg.qd0[i] = 0.0;
    }
    const long long n = fop_loop_samples(&cfg, DT);
    CHECK(n == 40001);
    full_log a, b;
    log_alloc(&a, n, NQ);
    log_alloc(&b, n, NQ);
    long long written = 0;
    CHECK_STATUS(fop_loop_run(c, p, &cfg, &a.log, &written), FOP_OK);
    CHECK(written == n);
    /* The log: t_k = k dt, the initial state, q_des from the trajectory, e = q - q_des. */
    CHECK(a.log.t[0] == 0.0 && a.log.t[n - 1] == (double)(n - 1) * DT);
    for (int i = 0; i < NQ; ++i) {
        CHECK(a.log.q[i] == cfg.q0[i]);
        CHECK(a.log.q_des[i] == qs0[i]);
        CHECK_CLOSE(a.log.e[i], -0.2, 1e-15);
    }
    {
        const long long k = 12345;
        double qs[NQ], qds[NQ], qdds[NQ];
        CHECK_STATUS(fop_trajectory_eval(sin3, a.log.t[k], qs, qds, qdds), FOP_OK);
        for (int i = 0; i < NQ; ++i) {
            CHECK(a.log.q_des[k * NQ + i] == qs[i]);
            CHECK(a.log.qd_des[k * NQ + i] == qds[i]);
            CHECK(a.log.e[k * NQ + i] == a.log.q[k * NQ + i] - qs[i]);
        }
    }
    const long long k_settle = (long long)ceil((t1 + t2) / DT);
    const double e_late = max_err_from(&a, k_settle);
    printf("sinusoid: max |e| after T1 + T2 = %.3g rad\n", e_late);
    CHECK(e_late < 1e-4);
    CHECK(max_err_from(&a, 0) >= 0.2 - 1e-15);

    /* --- determinism: the same run twice gives the same bits --------------------------- */
    CHECK_STATUS(fop_loop_run(c, p, &cfg, &b.log, &written), FOP_OK);
    CHECK(written == n);
    CHECK(log_equal(&a, &b));
    /* The secondary comparisons run 0.5 s (sanitizer builds are slow) and compare with the
     * prefix of the 4 s run. */
    fop_loop_config short_cfg = cfg;
    short_cfg.t_final = 0.5;
    const long long n_short = fop_loop_samples(&short_cfg, DT);
    CHECK(n_short == 5001);
    full_log s;
    log_alloc(&s, n_short, NQ);
    CHECK_STATUS(fop_loop_run(c, p, &short_cfg, &s.log, &written), FOP_OK);
    CHECK(written == n_short);
    CHECK(log_prefix_equal(&a, &s, n_short));
    /* ... also with a fresh controller and plant. */
    {
        fop_controller *c2 = NULL;
        fop_plant *p2 = NULL;
        CHECK_STATUS(fop_controller_create_foptsmc_for(NULL, &params, DT, NULL, &c2), FOP_OK);
        CHECK_STATUS(fop_plant_create(&p2), FOP_OK);
        memset(s.block, 0, sizeof(double) * (size_t)(n_short + 7 * n_short * NQ));
        CHECK_STATUS(fop_loop_run(c2, p2, &short_cfg, &s.log, &written), FOP_OK);
        CHECK(log_prefix_equal(&a, &s, n_short));
        fop_controller_destroy(c2);
        fop_plant_destroy(p2);
    }
    /* ... and with a robot created from the built-in descriptor. */
    {
        fop_robot *r = NULL;
        CHECK_STATUS(fop_robot_create(fop_robot_desc_puma560(), &r), FOP_OK);
        fop_controller *c2 = NULL;
        fop_plant *p2 = NULL;
        CHECK_STATUS(fop_controller_create_foptsmc_for(r, &params, DT, NULL, &c2), FOP_OK);
        CHECK_STATUS(fop_plant_create_for(r, &p2), FOP_OK);
        memset(s.block, 0, sizeof(double) * (size_t)(n_short + 7 * n_short * NQ));
        CHECK_STATUS(fop_loop_run(c2, p2, &short_cfg, &s.log, &written), FOP_OK);
        CHECK(log_prefix_equal(&a, &s, n_short));
        /* A controller of one robot with the plant of another of the same nq runs. */
        memset(s.block, 0, sizeof(double) * (size_t)(n_short + 7 * n_short * NQ));
        CHECK_STATUS(fop_loop_run(c, p2, &short_cfg, &s.log, &written), FOP_OK);
        CHECK(log_prefix_equal(&a, &s, n_short));
        fop_controller_destroy(c2);
        fop_plant_destroy(p2);
        fop_robot_destroy(r);
    }

    /* --- the disturbance scale: 0 changes the run, 1 is the default -------------------- */
    {
        fop_plant *p0 = NULL, *p1 = NULL;
        CHECK_STATUS(fop_plant_create(&p0), FOP_OK);
        CHECK_STATUS(fop_plant_create(&p1), FOP_OK);
        CHECK_STATUS(fop_plant_set_disturbance_scale(p0, 0.0), FOP_OK);
        CHECK_STATUS(fop_plant_set_disturbance_scale(p1, 1.0), FOP_OK);
        CHECK_STATUS(fop_plant_set_disturbance_scale(p1, NAN), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_plant_set_disturbance_scale(p1, INFINITY), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_plant_set_disturbance_scale(NULL, 1.0), FOP_ERR_NULL);
        CHECK_STATUS(fop_loop_run(c, p1, &cfg, &b.log, &written), FOP_OK);
        CHECK(log_equal(&a, &b)); /* scale 1 (and the rejected NaN left it at 1) */
        CHECK_STATUS(fop_loop_run(c, p0, &cfg, &b.log, &written), FOP_OK);
        CHECK(!log_equal(&a, &b));
        /* The torques differ, the disturbance-free run still converges. */
        CHECK(memcmp(a.log.tau, b.log.tau, sizeof(double) * (size_t)(n * NQ)) != 0);
        CHECK(max_err_from(&b, k_settle) < 1e-4);
        /* The scale persists over runs (fop_loop_run resets only clock and controller). */
        CHECK_STATUS(fop_loop_run(c, p0, &short_cfg, &s.log, &written), FOP_OK);
        CHECK(log_prefix_equal(&b, &s, n_short));
        CHECK(!log_prefix_equal(&a, &s, n_short));
        fop_plant_destroy(p0);
        fop_plant_destroy(p1);
    }

    /* --- a sampled copy of the sinusoid tracks the same way ----------------------------- */
    {
        const double hs = 1e-3;
        const long long ns = (long long)(cfg.t_final / hs) + 2;
        double *sq = malloc(sizeof(double) * ns * NQ), *sqd = malloc(sizeof(double) * ns * NQ),
               *sqdd = malloc(sizeof(double) * ns * NQ);
        for (long long k = 0; k < ns; ++k)
            CHECK_STATUS(fop_trajectory_eval(sin3, (double)k * hs, sq + k * NQ, sqd + k * NQ,
                                             sqdd + k * NQ),
                         FOP_OK);
        fop_trajectory *samp = NULL;
        CHECK_STATUS(fop_trajectory_create_samples(NQ, ns, 0.0, hs, sq, sqd, sqdd, &samp),
                     FOP_OK);
        free(sq);
        free(sqd);
        free(sqdd);
        fop_loop_config cs = cfg;
        cs.trajectory = samp;
        CHECK_STATUS(fop_loop_run(c, p, &cs, &b.log, &written), FOP_OK);
        CHECK(written == n);
        double dq = 0, dqs = 0;
        for (long long k = 0; k < n * NQ; ++k) {
            dq = fmax(dq, fabs(a.log.q[k] - b.log.q[k]));
            dqs = fmax(dqs, fabs(a.log.q_des[k] - b.log.q_des[k]));
        }
        printf("samples vs sinusoid: max |q_des diff| = %.3g, max |q diff| = %.3g\n", dqs, dq);
        CHECK(dqs < 1e-12);
        CHECK(dq < 1e-6);
        CHECK(max_err_from(&b, k_settle) < 1e-4);
        fop_trajectory_destroy(samp);
    }

    /* --- mismatches: a 7-joint trajectory for the 3-joint robot ------------------------ */
    {
        double c7[7] = {0}, a7[7] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1}, w7[7] = {1, 1, 1, 1, 1, 1, 1};
        fop_trajectory *sin7 = NULL;
        CHECK_STATUS(fop_trajectory_create_sinusoid(7, c7, a7, w7, NULL, &sin7), FOP_OK);
        fop_loop_config c7cfg = cfg;
        c7cfg.trajectory = sin7;
        written = 99;
        CHECK_STATUS(fop_loop_run(c, p, &c7cfg, &b.log, &written), FOP_ERR_ROBOT);
        CHECK(written == 0);
        CHECK_MSG("7 joints");
        CHECK_MSG("puma560");
        /* The same through the baseline controller and the real-time runner. */
        fop_controller *cb = NULL;
        CHECK_STATUS(fop_controller_create_baseline_for(NULL, NULL, DT, NULL, &cb), FOP_OK);
        CHECK_STATUS(fop_loop_run(cb, p, &c7cfg, NULL, &written), FOP_ERR_ROBOT);
        fop_rt_config rt;
        fop_rt_config_default(&rt);
        rt.cycles = 10;
        rt.use_fifo = 0;
        rt.use_mlockall = 0;
        rt.trajectory = sin7;
        fop_rt_result res;
        CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_ERR_ROBOT);
        CHECK(res.cycles_run == 0);
        fop_controller_destroy(cb);
        fop_trajectory_destroy(sin7);
    }
    /* Non-finite initial state. */
    {
        fop_loop_config bad = cfg;
        bad.q0[1] = NAN;
        CHECK_STATUS(fop_loop_run(c, p, &bad, NULL, &written), FOP_ERR_NONFINITE);
        bad = cfg;
        bad.qd0[2] = INFINITY;
        CHECK_STATUS(fop_loop_run(c, p, &bad, NULL, &written), FOP_ERR_NONFINITE);
        /* Entries past nq are not used. */
        bad = cfg;
        for (int i = NQ; i < FOP_MAX_JOINTS; ++i) bad.q0[i] = bad.qd0[i] = NAN;
        bad.t_final = 0.01;
        CHECK_STATUS(fop_loop_run(c, p, &bad, NULL, &written), FOP_OK);
    }

    /* --- trajectory NULL is the paper's: bit-identical to passing it explicitly ---------- */
    {
        fop_loop_config pc;
        fop_loop_config_default(&pc);
        CHECK(pc.trajectory == NULL);
        pc.t_final = 1.0;
        const long long np = fop_loop_samples(&pc, DT);
        full_log x, y;
        log_alloc(&x, np, NQ);
        log_alloc(&y, np, NQ);
        CHECK_STATUS(fop_loop_run(c, p, &pc, &x.log, &written), FOP_OK);
        CHECK(written == np);
        pc.trajectory = fop_trajectory_paper();
        CHECK_STATUS(fop_loop_run(c, p, &pc, &y.log, &written), FOP_OK);
        CHECK(written == np);
        CHECK(log_equal(&x, &y));
        /* The desired values logged are the paper's. */
        double qs[NQ], qds[NQ], qdds[NQ];
        CHECK_STATUS(fop_paper_trajectory(x.log.t[777], qs, qds, qdds), FOP_OK);
        for (int i = 0; i < NQ; ++i) CHECK(x.log.q_des[777 * NQ + i] == qs[i]);
        /* The legacy constructors give the same run. */
        fop_controller *cl = NULL;
        fop_plant *pl = NULL;
        CHECK_STATUS(fop_controller_create_foptsmc(&params, DT, NULL, &cl), FOP_OK);
        CHECK_STATUS(fop_plant_create(&pl), FOP_OK);
        pc.trajectory = NULL;
        CHECK_STATUS(fop_loop_run(cl, pl, &pc, &y.log, &written), FOP_OK);
        CHECK(log_equal(&x, &y));
        fop_controller_destroy(cl);
        fop_plant_destroy(pl);
        log_free(&x);
        log_free(&y);
    }

    /* --- the real-time runner on the sinusoid from a given q0 --------------------------- */
    {
        fop_rt_config rt;
        fop_rt_config_default(&rt);
        CHECK(rt.trajectory == NULL);
        rt.period = DT;
        rt.cycles = 200;
        rt.use_fifo = 0;
        rt.use_mlockall = 0;
        rt.trajectory = sin3;
        for (int i = 0; i < NQ; ++i) {
            rt.q0[i] = cfg.q0[i];
            rt.qd0[i] = 0.0;
        }
        fop_rt_result res;
        long long wake[200], compute[200];
        CHECK_STATUS(fop_rt_run(c, p, &rt, &res, wake, compute), FOP_OK);
        CHECK(res.cycles_run == 200);
        CHECK(res.fifo_active == 0 && res.mlock_active == 0);
        for (int k = 0; k < 200; ++k) CHECK(wake[k] >= 0 && compute[k] > 0);
        /* A period other than the controller's dt is refused. */
        rt.period = 2 * DT;
        CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_ERR_DT);
        rt.period = DT;
        rt.q0[0] = NAN;
        CHECK_STATUS(fop_rt_run(c, p, &rt, &res, NULL, NULL), FOP_ERR_NONFINITE);
    }

    log_free(&a);
    log_free(&b);
    log_free(&s);
    fop_controller_destroy(c);
    fop_plant_destroy(p);
    fop_trajectory_destroy(sin3);
    return CHECK_REPORT("test_generic_loop");
}
