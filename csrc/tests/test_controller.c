/* Controller and loop: error codes for bad input, no state change on a rejected step,
 * reset reproducibility, bit-identical repeated runs. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

static void trajectory(double t, double *q, double *qd, double *qdd) {
    if (fop_paper_trajectory(t, q, qd, qdd) != FOP_OK) ++check_failures;
}

int main(void) {
    fop_foptsmc_params p;
    fop_foptsmc_params_default(&p);
    CHECK_STATUS(fop_foptsmc_params_check(&p), FOP_OK);

    /* Invalid parameters name the field. */
    fop_foptsmc_params bad = p;
    bad.eta = 1.2;
    CHECK_STATUS(fop_foptsmc_params_check(&bad), FOP_ERR_PARAM);
    CHECK(strstr(fop_last_error(), "eta") != NULL);
    bad = p;
    bad.a1 = -1;
    fop_controller *none = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc(&bad, 1e-4, NULL, &none), FOP_ERR_PARAM);
    CHECK(none == NULL);
    CHECK(strstr(fop_last_error(), "a1") != NULL);
    bad = p;
    bad.b2 = NAN;
    CHECK_STATUS(fop_controller_create_foptsmc(&bad, 1e-4, NULL, &none), FOP_ERR_NONFINITE);
    CHECK_STATUS(fop_controller_create_foptsmc(&p, 0.0, NULL, &none), FOP_ERR_DT);
    CHECK_STATUS(fop_controller_create_foptsmc(&p, -1.0, NULL, &none), FOP_ERR_DT);
    CHECK_STATUS(fop_controller_create_foptsmc(&p, INFINITY, NULL, &none), FOP_ERR_DT);

    fop_controller *c = NULL, *ref = NULL;
    CHECK_STATUS(fop_controller_create_foptsmc(&p, 1e-4, NULL, &c), FOP_OK);
    CHECK_STATUS(fop_controller_create_foptsmc(&p, 1e-4, NULL, &ref), FOP_OK);
    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0};
    double qs[3], qds[3], qdds[3], tau[3], tau_ref[3], sigma[3];
    trajectory(0.0, qs, qds, qdds);

    /* NaN / Inf / NULL: rejected with a message, outputs and state untouched. */
    double qnan[3] = {-0.2, NAN, -0.2}, qdinf[3] = {0, INFINITY, 0};
    tau[0] = 123.0;
    CHECK_STATUS(fop_controller_step(c, qnan, qd, qs, qds, qdds, tau, sigma), FOP_ERR_NONFINITE);
    CHECK(strstr(fop_controller_error(c), "q contains") != NULL);
    CHECK(tau[0] == 123.0);
    CHECK_STATUS(fop_controller_step(c, q, qdinf, qs, qds, qdds, tau, sigma), FOP_ERR_NONFINITE);
    CHECK(strstr(fop_controller_error(c), "qd contains") != NULL);
    CHECK_STATUS(fop_controller_step(c, q, qd, NULL, qds, qdds, tau, sigma), FOP_ERR_NULL);
    CHECK_STATUS(fop_controller_step(c, q, qd, qs, qds, qdds, NULL, sigma), FOP_ERR_NULL);
    CHECK_STATUS(fop_controller_step(NULL, q, qd, qs, qds, qdds, tau, sigma), FOP_ERR_NULL);
    /* The rejected calls did not advance the fractional memory: same output as a fresh one. */
    for (int k = 0; k < 50; ++k) {
        trajectory(k * 1e-4, qs, qds, qdds);
        CHECK_STATUS(fop_controller_step(c, q, qd, qs, qds, qdds, tau, sigma), FOP_OK);
        CHECK_STATUS(fop_controller_step(ref, q, qd, qs, qds, qdds, tau_ref, NULL), FOP_OK);
        for (int i = 0; i < 3; ++i) CHECK(tau[i] == tau_ref[i]);
    }

    /* Closed loop: twice from reset gives the same bits; bad configurations are refused. */
    fop_plant *plant = NULL;
    CHECK_STATUS(fop_plant_create(&plant), FOP_OK);
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = 0.5;
    long long n = fop_loop_samples(&cfg, 1e-4);
    CHECK(n == 5001);
    double *e1 = calloc(3 * n, sizeof(double)), *e2 = calloc(3 * n, sizeof(double));
    fop_log log1 = {n, NULL, NULL, NULL, NULL, NULL, e1, NULL, NULL};
    fop_log log2 = {n, NULL, NULL, NULL, NULL, NULL, e2, NULL, NULL};
    long long written = 0;
    CHECK_STATUS(fop_loop_run(c, plant, &cfg, &log1, &written), FOP_OK);
    CHECK(written == n);
    CHECK_STATUS(fop_loop_run(c, plant, &cfg, &log2, &written), FOP_OK);
    CHECK(memcmp(e1, e2, sizeof(double) * 3 * n) == 0);
    fop_log small = {n - 1, NULL, NULL, NULL, NULL, NULL, e1, NULL, NULL};
    CHECK_STATUS(fop_loop_run(c, plant, &cfg, &small, &written), FOP_ERR_SIZE);
    fop_loop_config nanq = cfg;
    nanq.q0[1] = NAN;
    CHECK_STATUS(fop_loop_run(c, plant, &nanq, &log1, &written), FOP_ERR_NONFINITE);
    fop_loop_config sub0 = cfg;
    sub0.substeps = 0;
    CHECK_STATUS(fop_loop_run(c, plant, &sub0, &log1, &written), FOP_ERR_CONFIG);

    /* Plant: bad input rejected, state untouched. */
    double pq[3] = {0.1, 0.2, 0.3}, pqd[3] = {0, 0, 0}, ptau[3] = {0, NAN, 0};
    CHECK_STATUS(fop_plant_step(plant, pq, pqd, ptau, 1e-4, 1), FOP_ERR_NONFINITE);
    CHECK(pq[0] == 0.1 && pq[1] == 0.2 && pq[2] == 0.3);
    ptau[1] = 0;
    CHECK_STATUS(fop_plant_step(plant, pq, pqd, ptau, 0.0, 1), FOP_ERR_DT);

    /* The comparison controller: validated parameters, converges in the loop, reset. */
    fop_baseline_params bp;
    fop_baseline_params_default(&bp);
    CHECK_STATUS(fop_baseline_params_check(&bp), FOP_OK);
    fop_baseline_params bbad = bp;
    bbad.g1 = 1.2; /* must exceed g2 = 1.5 */
    CHECK_STATUS(fop_controller_create_baseline(&bbad, 1e-4, NULL, &none), FOP_ERR_PARAM);
    CHECK(strstr(fop_last_error(), "g1") != NULL);
    fop_controller *b = NULL;
    CHECK_STATUS(fop_controller_create_baseline(&bp, 1e-4, NULL, &b), FOP_OK);
    CHECK(fop_controller_kind_of(b) == FOP_CONTROLLER_BASELINE);
    CHECK(fop_controller_kind_of(c) == FOP_CONTROLLER_FOPTSMC);
    fop_loop_config bcfg;
    fop_loop_config_default(&bcfg);
    bcfg.t_final = 3.0;
    long long bn = fop_loop_samples(&bcfg, 1e-4);
    double *be = calloc(3 * bn, sizeof(double));
    fop_log blog = {bn, NULL, NULL, NULL, NULL, NULL, be, NULL, NULL};
    CHECK_STATUS(fop_loop_run(b, plant, &bcfg, &blog, &written), FOP_OK);
    CHECK(fabs(be[3 * (bn - 1)]) < 1e-4 && fabs(be[3 * (bn - 1) + 1]) < 1e-4);
    double be_last = be[3 * (bn - 1)];
    CHECK_STATUS(fop_loop_run(b, plant, &bcfg, &blog, &written), FOP_OK);
    CHECK(be[3 * (bn - 1)] == be_last); /* reset inside the loop: khat and memory cleared */
    free(be);
    fop_controller_destroy(b);

    /* Bounded resources and aliasing (issue "Hardening"): substeps are capped, tau and
     * sigma may not overlap; neither changes any state. */
    {
        fop_loop_config big;
        fop_loop_config_default(&big);
        big.t_final = 1e-4;
        big.substeps = 2147483647;
        long long w = -1;
        CHECK_STATUS(fop_loop_run(c, plant, &big, NULL, &w), FOP_ERR_CONFIG);
        CHECK(strstr(fop_last_error(), "substeps") != NULL);
        double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0, 0, 0}, u[3] = {0, 0, 0};
        CHECK_STATUS(fop_plant_step(plant, q, qd, u, 1e-4, FOP_MAX_SUBSTEPS + 1), FOP_ERR_CONFIG);
        double qs[3], qds[3], qdds[3], buf[4];
        fop_paper_trajectory(0.0, qs, qds, qdds);
        CHECK_STATUS(fop_controller_step(c, q, qd, qs, qds, qdds, buf, buf), FOP_ERR_CONFIG);
        CHECK_STATUS(fop_controller_step(c, q, qd, qs, qds, qdds, buf, buf + 1), FOP_ERR_CONFIG);
        CHECK(strstr(fop_controller_error(c), "overlap") != NULL);
        fop_frac *f = NULL;
        fop_frac_config huge = {FOP_FRAC_GL, 10000000, 0, 0};
        CHECK_STATUS(fop_frac_create(0.5, 1e-4, 64, &huge, &f), FOP_ERR_CONFIG);
        CHECK(f == NULL && strstr(fop_last_error(), "MiB") != NULL);
    }

    free(e1);
    free(e2);
    fop_plant_destroy(plant);
    fop_controller_destroy(c);
    fop_controller_destroy(ref);
    /* The baseline's adaptive gain khat += dt khat_dot must stay finite: an overflowing
     * update is refused (FOP_ERR_NUMERIC, state unchanged) instead of being committed and
     * poisoning every later step (found by the fuzz driver's huge dt values). */
    {
        fop_controller *b = NULL, *twin = NULL;
        CHECK_STATUS(fop_controller_create_baseline(NULL, 1.7e308, NULL, &b), FOP_OK);
        CHECK_STATUS(fop_controller_create_baseline(NULL, 1.7e308, NULL, &twin), FOP_OK);
        const double qb[3] = {0.5, 0.5, 0.5}, zb[3] = {0, 0, 0}, small[3] = {1e-300, 0, 0};
        double tb[3], sb[3], tt[3], st[3];
        CHECK_STATUS(fop_controller_step(b, qb, zb, zb, zb, zb, tb, sb), FOP_ERR_NUMERIC);
        CHECK(strstr(fop_controller_error(b), "adaptive gain") != NULL);
        /* State unchanged: the next step matches a fresh controller's bit for bit. */
        int sb_ = fop_controller_step(b, small, zb, zb, zb, zb, tb, sb);
        int st_ = fop_controller_step(twin, small, zb, zb, zb, zb, tt, st);
        CHECK(sb_ == st_);
        if (sb_ == FOP_OK && st_ == FOP_OK) CHECK(memcmp(tb, tt, sizeof tb) == 0);
        fop_controller_destroy(b);
        fop_controller_destroy(twin);
    }
    return CHECK_REPORT("test_controller");
}
