/* Model values of Armstrong, Khatib & Burdick (1986) (docs/background.md) through the
 * public API. */
#include <float.h>
#include "check.h"
#include "foptsmc.h"

/* The PUMA's plant with its inertia matrix spoiled after evaluation (mode 1: an indefinite
 * M, the (2,2) entry made negative; mode 2: M singular, all ones; mode 3: a NaN pivot). */
static int spoil_mode = 0;
static int (*plant_eval)(const double **, double **, long long *, double *, int);
static int spoiled_plant(const double **arg, double **res, long long *iw, double *w, int mem) {
    int r = plant_eval(arg, res, iw, w, mem);
    if (res[0]) {
        if (spoil_mode == 1) res[0][4] = -res[0][4];
        if (spoil_mode == 2)
            for (int i = 0; i < 9; ++i) res[0][i] = 1.0;
        if (spoil_mode == 3) res[0][8] = NAN;
    }
    return r;
}

/* qdd from the plant of a robot against a direct solve of M qdd = force (Cramer, n = 3). */
static void check_not_positive_definite(void) {
    fop_robot_desc d = *fop_robot_desc_puma560();
    plant_eval = d.plant.eval;
    d.plant.eval = spoiled_plant;
    fop_robot *r = NULL;
    CHECK_STATUS(fop_robot_create(&d, &r), FOP_OK);
    fop_plant *p = NULL;
    CHECK_STATUS(fop_plant_create_for(r, &p), FOP_OK);
    double q[3] = {0.1, -0.2, 0.3}, qd[3] = {0.5, 0.1, -0.4}, tau[3] = {1, 2, 3}, qdd[3];
    for (spoil_mode = 1; spoil_mode <= 3; ++spoil_mode) {
        double q1[3] = {q[0], q[1], q[2]}, qd1[3] = {qd[0], qd[1], qd[2]};
        CHECK_STATUS(fop_plant_step(p, q1, qd1, tau, 1e-4, 1), FOP_ERR_NUMERIC);
        CHECK(strstr(fop_plant_error(p), spoil_mode == 3 ? "not finite" : "not positive definite")
              != NULL);
        for (int i = 0; i < 3; ++i) CHECK(q1[i] == q[i] && qd1[i] == qd[i]); /* unchanged */
        CHECK_STATUS(fop_plant_acceleration(p, q, qd, tau, qdd), FOP_ERR_NUMERIC);
    }
    spoil_mode = 0;
    CHECK_STATUS(fop_plant_acceleration(p, q, qd, tau, qdd), FOP_OK);
    /* The solve itself: without the disturbance, M qdd = tau - h to rounding. */
    CHECK_STATUS(fop_plant_set_disturbance_scale(p, 0.0), FOP_OK);
    CHECK_STATUS(fop_plant_acceleration(p, q, qd, tau, qdd), FOP_OK);
    double m[9], h[3];
    CHECK_STATUS(fop_robot_mass(r, q, m), FOP_OK);
    CHECK_STATUS(fop_robot_bias(r, q, qd, h), FOP_OK);
    for (int i = 0; i < 3; ++i) {
        double mq = 0;
        for (int j = 0; j < 3; ++j) mq += m[i + 3 * j] * qdd[j];
        CHECK_CLOSE(mq, tau[i] - h[i], 1e-12 * (1 + fabs(tau[i] - h[i])));
    }
    fop_plant_destroy(p);
    fop_robot_destroy(r);
}

int main(void) {
    check_not_positive_definite();
    const double q0[3] = {0, 0, 0}, ones[3] = {1, 1, 1};
    double m[9], c[9], g[3];
    const double m_ref[9] = {3.928, -0.110631, -0.134431, -0.110631, 6.7735,
                             0.3245, -0.134431, 0.3245, 1.1625};
    CHECK_STATUS(fop_model_mass(q0, m), FOP_OK);
    for (int i = 0; i < 9; ++i) CHECK_CLOSE(m[i], m_ref[i], 1e-12);
    CHECK_STATUS(fop_model_gravity(q0, g), FOP_OK);
    CHECK_CLOSE(g[0], 0.0, 1e-12);
    CHECK_CLOSE(g[1], -36.951, 1e-12);
    CHECK_CLOSE(g[2], 0.249, 1e-12);
    CHECK_STATUS(fop_model_coriolis(q0, ones, c), FOP_OK);
    const double h_ref[3] = {2.110768, 0.764288, -0.735772};
    for (int i = 0; i < 3; ++i) {
        double h = 0;
        for (int j = 0; j < 3; ++j) h += c[i + 3 * j] * ones[j]; /* column-major */
        CHECK_CLOSE(h, h_ref[i], 1e-6);
    }
    const double bad[3] = {0, NAN, 0};
    CHECK_STATUS(fop_model_mass(bad, m), FOP_ERR_NONFINITE);
    CHECK_STATUS(fop_model_mass(NULL, m), FOP_ERR_NULL);

    /* Outputs are checked: finite inputs whose results overflow are FOP_ERR_NUMERIC, never
     * FOP_OK with Inf or NaN. */
    const double huge_qd[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, huge_q[3] = {0, 1.79e308, 1.79e308};
    CHECK_STATUS(fop_model_coriolis(q0, huge_qd, c), FOP_ERR_NUMERIC);
    /* M(q) needs only sin and cos of q2 and q3 (q2 + q3 by the angle-sum identities), so
     * it is finite for every finite q, 1.79e308 included. */
    CHECK_STATUS(fop_model_mass(huge_q, m), FOP_OK);
    for (int i = 0; i < 9; ++i) CHECK(isfinite(m[i]));
    double h_big[3];
    CHECK_STATUS(fop_robot_bias(fop_robot_puma560(), q0, huge_qd, h_big), FOP_ERR_NUMERIC);
    CHECK(strstr(fop_last_error(), "not finite") != NULL);
    double qd_big[3] = {1e200, 1e200, 1e200}, tau0[3] = {0, 0, 0}, qdd[3];
    fop_plant *plant = NULL;
    CHECK_STATUS(fop_plant_create(&plant), FOP_OK);
    CHECK_STATUS(fop_plant_acceleration(plant, q0, qd_big, tau0, qdd), FOP_ERR_NUMERIC);
    CHECK_STATUS(fop_plant_acceleration(plant, q0, q0, tau0, qdd), FOP_OK);
    fop_plant_destroy(plant);
    double qs[3], qds[3], qdds[3];
    CHECK_STATUS(fop_paper_trajectory(1.79e308, qs, qds, qdds), FOP_ERR_NUMERIC);
    /* No C++ exception escapes: an absurd request is capped, not an abort. */
    CHECK(fop_bench_timer_overhead(1LL << 62) >= 0.0);
    return CHECK_REPORT("test_model");
}
