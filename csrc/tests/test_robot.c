/* Robots: the built-in PUMA 560, its descriptor through fop_robot_create, model terms
 * against fop_model_*, error codes, and descriptor validation (one corruption at a time). */
#include <limits.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

/* Work sizes a corrupted descriptor might report (issue 21: LLONG_MAX overflowed the
 * workspace's size + 1, undefined behaviour found by UBSan). */
static int huge_work(long long *a, long long *r, long long *iw, long long *w) {
    *a = LLONG_MAX;
    *r = 1;
    *iw = 1;
    *w = LLONG_MAX;
    return 0;
}
static int negative_work(long long *a, long long *r, long long *iw, long long *w) {
    *a = 1;
    *r = 1;
    *iw = -1;
    *w = 4;
    return 0;
}

/* fop_robot_create of a corrupted descriptor: the expected status, out reset to NULL and a
 * message naming the problem. */
static void expect_refused(const fop_robot_desc *d, int expected, const char *word, int line) {
    fop_robot *r = (fop_robot *)(void *)&r; /* any non-NULL value: must be reset */
    int s = fop_robot_create(d, &r);
    if (s != expected) {
        fprintf(stderr, "%s:%d: fop_robot_create returned %d (%s), expected %d; last error: %s\n",
                __FILE__, line, s, fop_status_string(s), expected, fop_last_error());
        ++check_failures;
    }
    if (r != NULL) {
        fprintf(stderr, "%s:%d: out not reset to NULL on failure\n", __FILE__, line);
        ++check_failures;
        if (s == FOP_OK) fop_robot_destroy(r);
    }
    if (word && strstr(fop_last_error(), word) == NULL) {
        fprintf(stderr, "%s:%d: last error \"%s\" does not mention \"%s\"\n", __FILE__, line,
                fop_last_error(), word);
        ++check_failures;
    }
}
#define EXPECT_REFUSED(d, expected, word) expect_refused((d), (expected), (word), __LINE__)

/* A sparse 3 x 3 pattern (CasADi compressed column storage: diagonal only). */
static const long long sparse_diag[] = {3, 3, 0, 0, 1, 2, 3, 0, 1, 2};
static const long long *sparse_out(long long i) {
    (void)i;
    return sparse_diag;
}

/* Model terms of robot r at (q, qd) against the fop_model_* functions (PUMA 560). */
static void check_model_terms(const fop_robot *r, const double *q, const double *qd) {
    double m[9], m_ref[9], h[3], g[3], g_ref[3], c[9], c_ref[9];
    CHECK_STATUS(fop_robot_mass(r, q, m), FOP_OK);
    CHECK_STATUS(fop_model_mass(q, m_ref), FOP_OK);
    for (int i = 0; i < 9; ++i) CHECK_CLOSE(m[i], m_ref[i], 1e-12);
    /* Symmetric. */
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) CHECK_CLOSE(m[i + 3 * j], m[j + 3 * i], 1e-12);
    CHECK_STATUS(fop_robot_gravity(r, q, g), FOP_OK);
    CHECK_STATUS(fop_model_gravity(q, g_ref), FOP_OK);
    for (int i = 0; i < 3; ++i) CHECK_CLOSE(g[i], g_ref[i], 1e-12);
    CHECK_STATUS(fop_robot_coriolis(r, q, qd, c), FOP_OK);
    CHECK_STATUS(fop_model_coriolis(q, qd, c_ref), FOP_OK);
    for (int i = 0; i < 9; ++i) CHECK_CLOSE(c[i], c_ref[i], 1e-12);
    CHECK_STATUS(fop_robot_bias(r, q, qd, h), FOP_OK);
    for (int i = 0; i < 3; ++i) {
        double ref = g[i];
        for (int j = 0; j < 3; ++j) ref += c[i + 3 * j] * qd[j]; /* column-major */
        CHECK_CLOSE(h[i], ref, 1e-12);
    }
}

int main(void) {
    /* --- the built-in robot ------------------------------------------------------------ */
    const fop_robot *puma = fop_robot_puma560();
    CHECK(puma != NULL);
    CHECK(fop_robot_puma560() == puma); /* one instance */
    CHECK(fop_robot_nq(puma) == 3);
    CHECK(strcmp(fop_robot_name(puma), "puma560") == 0);
    const fop_robot_desc *pd = fop_robot_desc_puma560();
    CHECK(pd != NULL);
    CHECK(fop_robot_desc_of(puma) == pd);
    CHECK(pd->abi_version == FOP_ROBOT_ABI_VERSION);
    CHECK(pd->nq == 3);
    CHECK(pd->joint_names != NULL);
    for (int i = 0; i < 3 && pd->joint_names; ++i) CHECK(pd->joint_names[i] != NULL);
    CHECK(pd->coriolis.eval != NULL);
    CHECK(pd->casadi_version != NULL &&
          strcmp(pd->casadi_version, fop_generated_casadi_version()) == 0);
    /* Accessors on NULL. */
    CHECK(fop_robot_nq(NULL) == 0);
    CHECK(fop_robot_name(NULL) != NULL);
    CHECK(fop_robot_desc_of(NULL) == NULL);
    fop_robot_destroy(NULL);
    fop_robot_destroy((fop_robot *)puma); /* the built-in one is never freed: a no-op */
    CHECK(fop_robot_nq(fop_robot_puma560()) == 3);

    /* --- the descriptor passes fop_robot_create ---------------------------------------- */
    fop_robot *made = NULL;
    CHECK_STATUS(fop_robot_create(pd, &made), FOP_OK);
    CHECK(made != NULL && made != puma);
    CHECK(fop_robot_nq(made) == 3);
    CHECK(strcmp(fop_robot_name(made), "puma560") == 0);
    CHECK(fop_robot_desc_of(made) == pd);
    CHECK(strcmp(fop_last_error(), "") == 0);

    /* --- model terms equal fop_model_* and h = C qd + G ------------------------------- */
    const double q0[3] = {0, 0, 0}, qd1[3] = {1, -0.5, 0.3};
    const double q1[3] = {0.4, -1.1, 2.3}, qd2[3] = {-2.0, 0.7, 1.5};
    check_model_terms(puma, q0, qd1);
    check_model_terms(puma, q1, qd2);
    check_model_terms(made, q0, qd1);
    check_model_terms(made, q1, qd2);
    {
        /* The built-in and the created robot give the same bits. */
        double m1[9], m2[9], h1[3], h2[3];
        CHECK_STATUS(fop_robot_mass(puma, q1, m1), FOP_OK);
        CHECK_STATUS(fop_robot_mass(made, q1, m2), FOP_OK);
        CHECK(memcmp(m1, m2, sizeof m1) == 0);
        CHECK_STATUS(fop_robot_bias(puma, q1, qd2, h1), FOP_OK);
        CHECK_STATUS(fop_robot_bias(made, q1, qd2, h2), FOP_OK);
        CHECK(memcmp(h1, h2, sizeof h1) == 0);
        /* h at qd = 0 is G. */
        double g[3];
        CHECK_STATUS(fop_robot_bias(puma, q1, q0, h1), FOP_OK);
        CHECK_STATUS(fop_robot_gravity(puma, q1, g), FOP_OK);
        for (int i = 0; i < 3; ++i) CHECK_CLOSE(h1[i], g[i], 1e-12);
    }

    /* --- error codes of the model functions -------------------------------------------- */
    {
        double m[9], v[3];
        const double qnan[3] = {0, NAN, 0}, qinf[3] = {INFINITY, 0, 0};
        CHECK_STATUS(fop_robot_mass(NULL, q0, m), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_mass(puma, NULL, m), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_mass(puma, q0, NULL), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_bias(NULL, q0, qd1, v), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_bias(puma, q0, NULL, v), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_bias(puma, NULL, qd1, v), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_bias(puma, q0, qd1, NULL), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_gravity(NULL, q0, v), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_gravity(puma, NULL, v), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_gravity(puma, q0, NULL), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_coriolis(NULL, q0, qd1, m), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_coriolis(puma, q0, NULL, m), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_coriolis(puma, q0, qd1, NULL), FOP_ERR_NULL);
        CHECK_STATUS(fop_robot_mass(puma, qnan, m), FOP_ERR_NONFINITE);
        CHECK_MSG("NaN");
        CHECK_STATUS(fop_robot_mass(puma, qinf, m), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_robot_gravity(puma, qnan, v), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_robot_bias(puma, qnan, qd1, v), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_robot_bias(puma, q0, qnan, v), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_robot_coriolis(puma, q0, qinf, m), FOP_ERR_NONFINITE);
        CHECK_STATUS(fop_robot_coriolis(made, qnan, qd1, m), FOP_ERR_NONFINITE);
        /* A successful call clears the message. */
        CHECK_STATUS(fop_robot_gravity(puma, q0, v), FOP_OK);
        CHECK(strcmp(fop_last_error(), "") == 0);
    }

    /* --- fop_robot_create argument errors ---------------------------------------------- */
    CHECK_STATUS(fop_robot_create(pd, NULL), FOP_ERR_NULL);
    EXPECT_REFUSED(NULL, FOP_ERR_NULL, "desc");

    /* --- descriptor validation: one corruption at a time ------------------------------- */
    {
        fop_robot_desc d;
        d = *pd;
        d.abi_version = FOP_ROBOT_ABI_VERSION + 1;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "ABI");
        d = *pd;
        d.abi_version = 0;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "ABI");

        d = *pd;
        d.nq = 0;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "nq");
        d = *pd;
        d.nq = -3;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "nq");
        d = *pd;
        d.nq = FOP_MAX_JOINTS + 1;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "nq");

        /* nq = 4 with consistent 4-long arrays: only the functions' sizes disagree (the
         * first function checked is mass). */
        static const char *const names4[4] = {"a", "b", "c", "d"};
        static const double limit4[4] = {1, 2, 3, 4}, home4[4] = {0, 0, 0, 0};
        d = *pd;
        d.nq = 4;
        d.joint_names = names4;
        d.torque_limit = limit4;
        d.home = home4;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "mass");
        CHECK_MSG("4 x 1");
        /* nq = 2 (fewer than the arrays hold: no out-of-bounds read either way). */
        d = *pd;
        d.nq = 2;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "mass");

        d = *pd;
        d.name = NULL;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "name");

        d = *pd;
        d.joint_names = NULL;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "joint");
        static const char *const names_hole[3] = {"joint1", NULL, "joint3"};
        d = *pd;
        d.joint_names = names_hole;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "joint name 1");

        /* Each required function missing in turn names that function. */
        const struct {
            size_t offset;
            const char *word;
        } required[] = {
            {offsetof(fop_robot_desc, mass), "mass"},
            {offsetof(fop_robot_desc, bias), "bias"},
            {offsetof(fop_robot_desc, gravity), "gravity"},
            {offsetof(fop_robot_desc, plant), "plant"},
            {offsetof(fop_robot_desc, inverse_dynamics), "inverse_dynamics"},
        };
        for (size_t k = 0; k < sizeof required / sizeof required[0]; ++k) {
            d = *pd;
            fop_function *f = (fop_function *)(void *)((char *)&d + required[k].offset);
            f->eval = NULL;
            EXPECT_REFUSED(&d, FOP_ERR_ROBOT, required[k].word);
            CHECK_MSG("missing");
        }
        /* An entry point other than eval missing. */
        d = *pd;
        d.plant.work = NULL;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "plant");
        d = *pd;
        d.inverse_dynamics.sparsity_in = NULL;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "inverse_dynamics");
        /* Work sizes out of range: refused with the sizes named, nothing allocated. */
        d = *pd;
        d.mass.work = huge_work;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "outside [0,");
        d = *pd;
        d.plant.work = negative_work;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "-1");

        /* Swapped functions: wrong input / output counts, or wrong sizes. */
        d = *pd;
        d.mass = pd->bias; /* 2 inputs instead of 1 */
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "mass");
        CHECK_MSG("inputs");
        d = *pd;
        d.gravity = pd->mass; /* right counts, output 3 x 3 instead of 3 x 1 */
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "gravity");
        CHECK_MSG("output");
        d = *pd;
        d.inverse_dynamics = pd->plant; /* 5 inputs and 2 outputs instead of 3 and 1 */
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "inverse_dynamics");
        d = *pd;
        d.coriolis = pd->bias; /* the optional one is still checked when present */
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "coriolis");

        /* A sparse output pattern is refused. */
        d = *pd;
        d.mass.sparsity_out = sparse_out;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "sparse");

        /* Limits: torque and velocity limits must be > 0, positions not NaN. */
        static const double neg[3] = {97.6, -1.0, 89.4}, zero[3] = {0, 1, 1};
        static const double nan3[3] = {0, 0, NAN};
        d = *pd;
        d.torque_limit = neg;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "torque_limit");
        d = *pd;
        d.velocity_limit = zero;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "velocity_limit");
        d = *pd;
        d.position_lower = nan3;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "position_lower");
        d = *pd;
        d.home = nan3;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "home");
        /* home is a pose: every entry finite (not only the first). */
        static const double home_inf[3] = {0, INFINITY, 0}, home_ninf[3] = {0, 0, -INFINITY};
        d = *pd;
        d.home = home_inf;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "home");
        d = *pd;
        d.home = home_ninf;
        EXPECT_REFUSED(&d, FOP_ERR_ROBOT, "home");
        /* Infinite position limits mean "unbounded" and are accepted. */
        static const double lower_inf[3] = {-INFINITY, -INFINITY, -INFINITY};
        d = *pd;
        d.position_lower = lower_inf;
        fop_robot *unbounded = NULL;
        CHECK_STATUS(fop_robot_create(&d, &unbounded), FOP_OK);
        fop_robot_destroy(unbounded);

        /* Optional fields may be absent. */
        d = *pd;
        d.torque_limit = d.position_lower = d.position_upper = d.velocity_limit = d.home = NULL;
        fop_robot *r = NULL;
        CHECK_STATUS(fop_robot_create(&d, &r), FOP_OK);
        fop_robot_destroy(r);

        /* coriolis is optional: without it the robot is valid, fop_robot_coriolis says so. */
        fop_function none = FOP_FUNCTION_NONE;
        d = *pd;
        d.coriolis = none;
        r = NULL;
        CHECK_STATUS(fop_robot_create(&d, &r), FOP_OK);
        CHECK(r != NULL);
        if (r) {
            double c[9], h[3];
            CHECK_STATUS(fop_robot_coriolis(r, q1, qd2, c), FOP_ERR_CONFIG);
            CHECK_MSG("C(q, qd)");
            /* Everything else still works: h = C qd + G with C, G of fop_model_*. */
            double cm[9], gm[3], m[9], mm[9];
            CHECK_STATUS(fop_robot_bias(r, q1, qd2, h), FOP_OK);
            CHECK_STATUS(fop_model_coriolis(q1, qd2, cm), FOP_OK);
            CHECK_STATUS(fop_model_gravity(q1, gm), FOP_OK);
            for (int i = 0; i < 3; ++i) {
                double ref = gm[i];
                for (int j = 0; j < 3; ++j) ref += cm[i + 3 * j] * qd2[j];
                CHECK_CLOSE(h[i], ref, 1e-12);
            }
            CHECK_STATUS(fop_robot_mass(r, q1, m), FOP_OK);
            CHECK_STATUS(fop_model_mass(q1, mm), FOP_OK);
            for (int i = 0; i < 9; ++i) CHECK_CLOSE(m[i], mm[i], 1e-12);
            /* Controllers and plants work without C. */
            fop_controller *ctl = NULL;
            fop_plant *pl = NULL;
            CHECK_STATUS(fop_controller_create_foptsmc_for(r, NULL, 1e-4, NULL, &ctl), FOP_OK);
            CHECK_STATUS(fop_plant_create_for(r, &pl), FOP_OK);
            CHECK(fop_controller_robot(ctl) == r);
            CHECK(fop_plant_robot(pl) == r);
            fop_loop_config cfg;
            fop_loop_config_default(&cfg);
            cfg.t_final = 0.01;
            long long written = 0;
            CHECK_STATUS(fop_loop_run(ctl, pl, &cfg, NULL, &written), FOP_OK);
            CHECK(written == fop_loop_samples(&cfg, 1e-4));
            fop_controller_destroy(ctl);
            fop_plant_destroy(pl);
            fop_robot_destroy(r);
        }
        /* Only eval absent (other entry points left) is also "absent". */
        d = *pd;
        d.coriolis.eval = NULL;
        r = NULL;
        CHECK_STATUS(fop_robot_create(&d, &r), FOP_OK);
        if (r) {
            double c[9];
            CHECK_STATUS(fop_robot_coriolis(r, q0, qd1, c), FOP_ERR_CONFIG);
            fop_robot_destroy(r);
        }
    }

    /* --- controllers and plants of the created robot behave like the built-in ones ----- */
    {
        fop_controller *c1 = NULL, *c2 = NULL;
        fop_plant *p1 = NULL, *p2 = NULL;
        CHECK_STATUS(fop_controller_create_foptsmc_for(NULL, NULL, 1e-4, NULL, &c1), FOP_OK);
        CHECK_STATUS(fop_controller_create_foptsmc_for(made, NULL, 1e-4, NULL, &c2), FOP_OK);
        CHECK(fop_controller_robot(c1) == puma);
        CHECK(fop_controller_robot(c2) == made);
        CHECK_STATUS(fop_plant_create_for(NULL, &p1), FOP_OK);
        CHECK_STATUS(fop_plant_create_for(made, &p2), FOP_OK);
        CHECK(fop_plant_robot(p1) == puma);
        CHECK(fop_plant_robot(p2) == made);
        double qa[3] = {-0.2, -0.2, -0.2}, va[3] = {0, 0, 0}, qb[3], vb[3];
        memcpy(qb, qa, sizeof qa);
        memcpy(vb, va, sizeof va);
        double qs[3], qds[3], qdds[3], ta[3], tb[3];
        for (int k = 0; k < 100; ++k) {
            CHECK_STATUS(fop_paper_trajectory(k * 1e-4, qs, qds, qdds), FOP_OK);
            CHECK_STATUS(fop_controller_step(c1, qa, va, qs, qds, qdds, ta, NULL), FOP_OK);
            CHECK_STATUS(fop_controller_step(c2, qb, vb, qs, qds, qdds, tb, NULL), FOP_OK);
            CHECK(memcmp(ta, tb, sizeof ta) == 0);
            CHECK_STATUS(fop_plant_step(p1, qa, va, ta, 1e-4, 1), FOP_OK);
            CHECK_STATUS(fop_plant_step(p2, qb, vb, tb, 1e-4, 1), FOP_OK);
        }
        CHECK(memcmp(qa, qb, sizeof qa) == 0);
        CHECK(memcmp(va, vb, sizeof va) == 0);
        fop_controller_destroy(c1);
        fop_controller_destroy(c2);
        fop_plant_destroy(p1);
        fop_plant_destroy(p2);
    }

    fop_robot_destroy(made);
    return CHECK_REPORT("test_robot");
}
