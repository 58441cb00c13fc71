/* Desired trajectories: the paper's, sinusoids (against libm) and sampled tables (exact at
 * the grid, cubic Hermite between, held outside), and the error codes of create / eval. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

static void test_paper(void) {
    const fop_trajectory *tr = fop_trajectory_paper();
    CHECK(tr != NULL);
    CHECK(fop_trajectory_paper() == tr);
    CHECK(fop_trajectory_nq(tr) == 3);
    const double ts[] = {0.0, 1e-4, 0.37, 1.0, 2.5, 5.0, 9.9999, 10.0, 42.0};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; ++k) {
        double q[3], qd[3], qdd[3], q_ref[3], qd_ref[3], qdd_ref[3];
        CHECK_STATUS(fop_trajectory_eval(tr, ts[k], q, qd, qdd), FOP_OK);
        CHECK_STATUS(fop_paper_trajectory(ts[k], q_ref, qd_ref, qdd_ref), FOP_OK);
        CHECK(memcmp(q, q_ref, sizeof q) == 0);
        CHECK(memcmp(qd, qd_ref, sizeof qd) == 0);
        CHECK(memcmp(qdd, qdd_ref, sizeof qdd) == 0);
    }
    /* Destroying the built-in trajectory is a no-op. */
    fop_trajectory_destroy((fop_trajectory *)tr);
    fop_trajectory_destroy(NULL);
    double q[3], qd[3], qdd[3];
    CHECK_STATUS(fop_trajectory_eval(fop_trajectory_paper(), 0.5, q, qd, qdd), FOP_OK);
}

static void test_sinusoid_n(int nq, int with_phase) {
    double c[FOP_MAX_JOINTS], a[FOP_MAX_JOINTS], w[FOP_MAX_JOINTS], ph[FOP_MAX_JOINTS];
    for (int i = 0; i < nq; ++i) {
        c[i] = 0.1 * i - 0.3;
        a[i] = 0.2 + 0.05 * i;
        w[i] = 0.5 + 0.7 * i;
        ph[i] = with_phase ? 0.3 * i - 1.0 : 0.0;
    }
    fop_trajectory *tr = NULL;
    CHECK_STATUS(fop_trajectory_create_sinusoid(nq, c, a, w, with_phase ? ph : NULL, &tr),
                 FOP_OK);
    CHECK(tr != NULL);
    if (!tr) return;
    CHECK(fop_trajectory_nq(tr) == nq);
    const double ts[] = {0.0, 1e-3, 0.25, 1.0, 3.14159, 7.5, 100.0};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; ++k) {
        const double t = ts[k];
        double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], qdd[FOP_MAX_JOINTS];
        CHECK_STATUS(fop_trajectory_eval(tr, t, q, qd, qdd), FOP_OK);
        for (int i = 0; i < nq; ++i) {
            const double arg = w[i] * t + ph[i];
            CHECK_CLOSE(q[i], c[i] + a[i] * sin(arg), 1e-12);
            CHECK_CLOSE(qd[i], a[i] * w[i] * cos(arg), 1e-12);
            CHECK_CLOSE(qdd[i], -a[i] * w[i] * w[i] * sin(arg), 1e-12);
        }
    }
    fop_trajectory_destroy(tr);
}

static void test_sinusoid(void) {
    test_sinusoid_n(1, 1);
    test_sinusoid_n(7, 1);
    test_sinusoid_n(12, 1);
    test_sinusoid_n(12, 0); /* phase NULL: zeros */
    test_sinusoid_n(FOP_MAX_JOINTS, 1);

    /* The inputs are copied. */
    double c[2] = {1, 2}, a[2] = {0.5, 0.5}, w[2] = {1, 1};
    fop_trajectory *tr = NULL;
    CHECK_STATUS(fop_trajectory_create_sinusoid(2, c, a, w, NULL, &tr), FOP_OK);
    c[0] = 99;
    double q[2], qd[2], qdd[2];
    CHECK_STATUS(fop_trajectory_eval(tr, 0.0, q, qd, qdd), FOP_OK);
    CHECK(q[0] == 1.0 && q[1] == 2.0);
    CHECK(qd[0] == 0.5 && qdd[0] == 0.0);

    /* eval errors. */
    CHECK_STATUS(fop_trajectory_eval(NULL, 0.0, q, qd, qdd), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_eval(tr, 0.0, NULL, qd, qdd), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_eval(tr, 0.0, q, NULL, qdd), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_eval(tr, 0.0, q, qd, NULL), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_eval(tr, NAN, q, qd, qdd), FOP_ERR_NONFINITE);
    CHECK_STATUS(fop_trajectory_eval(tr, INFINITY, q, qd, qdd), FOP_ERR_NONFINITE);
    CHECK_STATUS(fop_trajectory_eval(tr, -INFINITY, q, qd, qdd), FOP_ERR_NONFINITE);
    fop_trajectory_destroy(tr);

    /* A non-finite result (a w^2 overflows) is reported. */
    double big_a[1] = {1e200}, big_w[1] = {1e100}, zero[1] = {0}, ph[1] = {1.0};
    tr = NULL;
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, zero, big_a, big_w, ph, &tr), FOP_OK);
    CHECK_STATUS(fop_trajectory_eval(tr, 0.0, q, qd, qdd), FOP_ERR_NONFINITE);
    fop_trajectory_destroy(tr);

    /* create errors. */
    fop_trajectory *bad = (fop_trajectory *)&bad;
    double cc[1] = {0}, aa[1] = {1}, ww[1] = {1}, nan1[1] = {NAN}, inf1[1] = {INFINITY};
    CHECK_STATUS(fop_trajectory_create_sinusoid(0, cc, aa, ww, NULL, &bad), FOP_ERR_CONFIG);
    CHECK(bad == NULL);
    CHECK_MSG("nq");
    CHECK_STATUS(fop_trajectory_create_sinusoid(-1, cc, aa, ww, NULL, &bad), FOP_ERR_CONFIG);
    CHECK_STATUS(fop_trajectory_create_sinusoid(FOP_MAX_JOINTS + 1, cc, aa, ww, NULL, &bad),
                 FOP_ERR_CONFIG);
    CHECK_MSG("nq");
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, NULL, aa, ww, NULL, &bad), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, cc, NULL, ww, NULL, &bad), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, cc, aa, NULL, NULL, &bad), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, cc, aa, ww, NULL, NULL), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, nan1, aa, ww, NULL, &bad), FOP_ERR_NONFINITE);
    CHECK_MSG("center");
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, cc, inf1, ww, NULL, &bad), FOP_ERR_NONFINITE);
    CHECK_MSG("amplitude");
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, cc, aa, nan1, NULL, &bad), FOP_ERR_NONFINITE);
    CHECK_MSG("omega");
    CHECK_STATUS(fop_trajectory_create_sinusoid(1, cc, aa, ww, nan1, &bad), FOP_ERR_NONFINITE);
    CHECK_MSG("phase");
    CHECK(bad == NULL);
}

/* Joint i of the sampled test signal: q = sin(t + i) (+ i), qd = cos, qdd = -sin. */
static double f_q(double t, int i) { return sin(t + i) + i; }
static double f_qd(double t, int i) { return cos(t + i); }
static double f_qdd(double t, int i) { return -sin(t + i); }

/* Sample f on t0 + k h (k < n) for nq joints into freshly allocated arrays and create. */
static fop_trajectory *make_samples(int nq, long long n, double t0, double h) {
    double *q = malloc(sizeof(double) * n * nq), *qd = malloc(sizeof(double) * n * nq),
           *qdd = malloc(sizeof(double) * n * nq);
    for (long long k = 0; k < n; ++k)
        for (int i = 0; i < nq; ++i) {
            const double t = t0 + (double)k * h;
            q[k * nq + i] = f_q(t, i);
            qd[k * nq + i] = f_qd(t, i);
            qdd[k * nq + i] = f_qdd(t, i);
        }
    fop_trajectory *tr = NULL;
    CHECK_STATUS(fop_trajectory_create_samples(nq, n, t0, h, q, qd, qdd, &tr), FOP_OK);
    /* The arrays are copied: overwrite them before use. */
    memset(q, 0, sizeof(double) * n * nq);
    memset(qd, 0, sizeof(double) * n * nq);
    memset(qdd, 0, sizeof(double) * n * nq);
    free(q);
    free(qd);
    free(qdd);
    return tr;
}

static void test_samples_grid(int nq, long long n, double t0, double h, int exact_grid) {
    fop_trajectory *tr = make_samples(nq, n, t0, h);
    CHECK(tr != NULL);
    if (!tr) return;
    CHECK(fop_trajectory_nq(tr) == nq);
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], qdd[FOP_MAX_JOINTS];
    const double t_end = t0 + (double)(n - 1) * h;

    /* At the grid points: the samples (bit-exact when t0 + k h is exact in binary). */
    double grid_err = 0;
    for (long long k = 0; k < n; k += 7) {
        const double t = t0 + (double)k * h;
        CHECK_STATUS(fop_trajectory_eval(tr, t, q, qd, qdd), FOP_OK);
        for (int i = 0; i < nq; ++i) {
            const double d[3] = {q[i] - f_q(t, i), qd[i] - f_qd(t, i), qdd[i] - f_qdd(t, i)};
            for (int j = 0; j < 3; ++j) {
                if (exact_grid) CHECK(d[j] == 0.0);
                if (fabs(d[j]) > grid_err) grid_err = fabs(d[j]);
            }
        }
    }
    CHECK(grid_err <= 1e-14);

    /* Between the grid points: Hermite errors O(h^4) for q and qd, linear O(h^2) for qdd. */
    double eq = 0, eqd = 0, eqdd = 0;
    const double fr[] = {0.1, 0.25, 0.5, 0.73, 0.9};
    for (long long k = 0; k + 1 < n; k += 3)
        for (size_t j = 0; j < sizeof fr / sizeof fr[0]; ++j) {
            const double t = t0 + ((double)k + fr[j]) * h;
            CHECK_STATUS(fop_trajectory_eval(tr, t, q, qd, qdd), FOP_OK);
            for (int i = 0; i < nq; ++i) {
                eq = fmax(eq, fabs(q[i] - f_q(t, i)));
                eqd = fmax(eqd, fabs(qd[i] - f_qd(t, i)));
                eqdd = fmax(eqdd, fabs(qdd[i] - f_qdd(t, i)));
            }
        }
    /* |f''''| <= 1: q error <= h^4 / 384 (+ rounding); qdd error <= h^2 / 8. */
    CHECK(eq < 1e-9);
    CHECK(eq < h * h * h * h / 384 + 1e-14);
    CHECK(eqd < 1e-9);
    CHECK(eqd < h * h * h * h / 384 + 1e-14);
    CHECK(eqdd < h * h / 8 * 1.01 + 1e-15);
    /* And cubic Hermite is really used, not linear interpolation (which errs ~ h^2 / 8). */
    CHECK(eq < h * h / 8 * 1e-3);

    /* Outside [t0, t_end]: the first / last pose held (bit-exact), at rest. */
    const double before[] = {t0 - h * 0.5, t0 - 1.0, t0 - 1e6};
    for (size_t j = 0; j < 3; ++j) {
        CHECK_STATUS(fop_trajectory_eval(tr, before[j], q, qd, qdd), FOP_OK);
        for (int i = 0; i < nq; ++i) {
            CHECK(q[i] == f_q(t0, i));
            CHECK(qd[i] == 0.0);
            CHECK(qdd[i] == 0.0);
        }
    }
    const double after[] = {t_end + h * 0.5, t_end + 1.0, t_end + 1e6};
    for (size_t j = 0; j < 3; ++j) {
        CHECK_STATUS(fop_trajectory_eval(tr, after[j], q, qd, qdd), FOP_OK);
        for (int i = 0; i < nq; ++i) {
            const double te = t0 + (double)(n - 1) * h; /* the sample's own time */
            CHECK(q[i] == f_q(te, i));
            CHECK(qd[i] == 0.0);
            CHECK(qdd[i] == 0.0);
        }
    }
    fop_trajectory_destroy(tr);
}

static void test_samples(void) {
    /* h = 1e-3 as a robot program would give it. */
    test_samples_grid(1, 2001, 0.0, 1e-3, 0);
    test_samples_grid(3, 3001, 0.5, 1e-3, 0);
    /* A dyadic grid: t0 + k h is exact, so the grid points must be reproduced exactly. */
    test_samples_grid(7, 1025, 0.25, 1.0 / 1024.0, 1);
    /* Two samples only: one Hermite segment (coarse h: loose bound on q only). */
    {
        fop_trajectory *tr = make_samples(2, 2, 0.0, 0.1);
        double q[2], qd[2], qdd[2];
        CHECK_STATUS(fop_trajectory_eval(tr, 0.05, q, qd, qdd), FOP_OK);
        for (int i = 0; i < 2; ++i) {
            CHECK_CLOSE(q[i], f_q(0.05, i), 0.1 * 0.1 * 0.1 * 0.1 / 384 * 1.01);
            CHECK_CLOSE(qdd[i], 0.5 * (f_qdd(0.0, i) + f_qdd(0.1, i)), 1e-15);
        }
        fop_trajectory_destroy(tr);
    }
    /* Negative t0 works too. */
    test_samples_grid(2, 501, -0.25, 1e-3, 0);

    /* create errors. */
    double q[6] = {0, 0, 0, 0, 0, 0}, qd[6] = {0}, qdd[6] = {0};
    fop_trajectory *bad = (fop_trajectory *)&bad;
    CHECK_STATUS(fop_trajectory_create_samples(0, 2, 0, 1e-3, q, qd, qdd, &bad), FOP_ERR_CONFIG);
    CHECK(bad == NULL);
    CHECK_MSG("nq");
    CHECK_STATUS(fop_trajectory_create_samples(FOP_MAX_JOINTS + 1, 2, 0, 1e-3, q, qd, qdd, &bad),
                 FOP_ERR_CONFIG);
    CHECK_MSG("nq");
    CHECK_STATUS(fop_trajectory_create_samples(3, 1, 0, 1e-3, q, qd, qdd, &bad), FOP_ERR_CONFIG);
    CHECK_MSG("n = 1");
    CHECK_STATUS(fop_trajectory_create_samples(3, 0, 0, 1e-3, q, qd, qdd, &bad), FOP_ERR_CONFIG);
    CHECK_STATUS(fop_trajectory_create_samples(3, -5, 0, 1e-3, q, qd, qdd, &bad), FOP_ERR_CONFIG);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 0.0, q, qd, qdd, &bad), FOP_ERR_DT);
    CHECK_MSG("h");
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, -1e-3, q, qd, qdd, &bad), FOP_ERR_DT);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, NAN, q, qd, qdd, &bad), FOP_ERR_DT);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, INFINITY, q, qd, qdd, &bad), FOP_ERR_DT);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, NAN, 1e-3, q, qd, qdd, &bad),
                 FOP_ERR_NONFINITE);
    CHECK_MSG("t0");
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 1e-3, NULL, qd, qdd, &bad), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 1e-3, q, NULL, qdd, &bad), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 1e-3, q, qd, NULL, &bad), FOP_ERR_NULL);
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 1e-3, q, qd, qdd, NULL), FOP_ERR_NULL);
    /* A NaN / Inf in any of the three arrays, anywhere (here: the last entry). */
    double *arrays[3] = {q, qd, qdd};
    for (int j = 0; j < 3; ++j) {
        arrays[j][5] = j == 1 ? INFINITY : NAN;
        CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 1e-3, q, qd, qdd, &bad),
                     FOP_ERR_NONFINITE);
        CHECK_MSG("sample 1");
        CHECK(bad == NULL);
        arrays[j][5] = 0;
    }
    fop_trajectory *ok = NULL;
    CHECK_STATUS(fop_trajectory_create_samples(3, 2, 0, 1e-3, q, qd, qdd, &ok), FOP_OK);
    CHECK(strcmp(fop_last_error(), "") == 0);
    double v[3], vd[3], vdd[3];
    CHECK_STATUS(fop_trajectory_eval(ok, NAN, v, vd, vdd), FOP_ERR_NONFINITE);
    CHECK_STATUS(fop_trajectory_eval(ok, 0.0, v, NULL, vdd), FOP_ERR_NULL);
    fop_trajectory_destroy(ok);
}

int main(void) {
    test_paper();
    test_sinusoid();
    test_samples();
    return CHECK_REPORT("test_trajectory");
}
