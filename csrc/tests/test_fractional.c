/* Fractional engine: analytic Riemann-Liouville values, SOE against the full GL sum,
 * the differencing identity, errors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "foptsmc.h"

/* D^q of samples f(k h), k = 0..n, at t = n h, through the engine. */
static double run(double alpha, int want_1alpha, const fop_frac_config *cfg, double h,
                  long n, double (*f)(double)) {
    fop_frac *e = NULL;
    if (fop_frac_create(alpha, h, 1, cfg, &e) != FOP_OK) {
        fprintf(stderr, "create failed: %s\n", fop_last_error());
        ++check_failures;
        return NAN;
    }
    double da = 0, d1a = 0;
    for (long k = 0; k <= n; ++k) {
        double x = f(k * h);
        fop_frac_step(e, &x, &da, &d1a);
    }
    fop_frac_destroy(e);
    return want_1alpha ? d1a : da;
}

static double step_fn(double t) { (void)t; return 1.0; }
static double sq_fn(double t) { return t * t; }

int main(void) {
    fop_frac_config soe;
    fop_frac_config_default(&soe);
    const double h = 1e-4;
    /* docs/background.md: D^0.01 H(1) = 0.9941622992, D^1.01 t^2 (1) = 2.0084086853.
     * GL is first order: relative error ~ C h / t; at h = 1e-4, t = 1 the reference reports
     * ~1e-6 (q = 0.01) and ~1e-4 (q = 1.01); tolerances are 5x those. */
    CHECK_CLOSE(run(0.01, 0, &soe, h, 10000, step_fn), 0.9941622992, 5e-6);
    CHECK_CLOSE(run(0.01, 1, &soe, h, 10000, sq_fn), 2.0084086853, 5e-4);

    /* SOE against the direct full-memory sum (GL with memory >= samples) on a chattering
     * sign sequence with a long constant stretch. */
    const long n = 30000;
    double *x = malloc(sizeof(double) * n);
    unsigned s = 12345u;
    for (long k = 0; k < n; ++k) {
        s = s * 1103515245u + 12345u;
        x[k] = (k > 5000 && k < 20000) ? 1.0 : (((s >> 16) & 1u) ? 1.0 : -1.0);
    }
    fop_frac_config full = {FOP_FRAC_GL, (int)n, 0, 0};
    fop_frac *a = NULL, *b = NULL;
    CHECK_STATUS(fop_frac_create(0.01, h, 1, &soe, &a), FOP_OK);
    CHECK_STATUS(fop_frac_create(0.01, h, 1, &full, &b), FOP_OK);
    double err_a = 0, err_1a = 0;
    for (long k = 0; k < n; ++k) {
        double ya, y1a, za, z1a;
        fop_frac_step(a, &x[k], &ya, &y1a);
        fop_frac_step(b, &x[k], &za, &z1a);
        if (fabs(ya - za) > err_a) err_a = fabs(ya - za);
        if (fabs(y1a - z1a) > err_1a) err_1a = fabs(y1a - z1a);
    }
    printf("soe vs full GL over %ld samples: max |err| D^a = %.3g, D^(1+a) = %.3g (K = %d)\n",
           n, err_a, err_1a, fop_frac_terms(a));
    CHECK(err_a < 1e-9);  /* designed for 1e-10 relative kernel accuracy */
    CHECK(fop_frac_samples(a) == n);
    fop_frac_reset(a);
    CHECK(fop_frac_samples(a) == 0);

    /* The design rule for orders across (0, 1): the response to a unit impulse is
     * dt^-alpha times the engine's kernel; against the exact GL weights it is exact inside
     * the window and within 3 x the design tolerance (1e-10) beyond it, with at most 60 %
     * of the trapezoid-only design's 108 terms at the controller's alpha = 0.01. */
    {
        const double alphas[] = {0.01, 0.3, 0.7, 0.99};
        const long m = 100000;
        for (int ia = 0; ia < 4; ++ia) {
            const double al = alphas[ia];
            fop_frac *e = NULL;
            CHECK_STATUS(fop_frac_create(al, h, 1, &soe, &e), FOP_OK);
            if (!e) continue;
            double w = 1.0, worst_in = 0.0, worst_out = 0.0;
            const double scale = pow(h, -al);
            for (long k = 0; k < m; ++k) {
                if (k > 0) w *= 1.0 - (al + 1.0) / (double)k;
                double xi = k == 0 ? 1.0 : 0.0, y;
                fop_frac_step(e, &xi, &y, NULL);
                const double rel = fabs(y / scale / w - 1.0);
                if (k < fop_frac_window(e)) {
                    if (rel > worst_in) worst_in = rel;
                } else if (rel > worst_out) {
                    worst_out = rel;
                }
            }
            printf("alpha = %g: K = %d, kernel rel. error %.2g (window), %.2g (tail)\n", al,
                   fop_frac_terms(e), worst_in, worst_out);
            CHECK(worst_in < 1e-14);
            CHECK(worst_out < 3e-10);
            if (ia == 0) CHECK(fop_frac_terms(e) <= 64);
            fop_frac_destroy(e);
        }
    }

    /* Bad input: state unchanged after a rejected sample. */
    double nan_x = NAN, y;
    CHECK_STATUS(fop_frac_step(a, &nan_x, &y, NULL), FOP_ERR_NONFINITE);
    CHECK(fop_frac_samples(a) == 0);
    CHECK(strlen(fop_frac_error(a)) > 0);
    fop_frac_destroy(a);
    fop_frac_destroy(b);
    free(x);

    fop_frac *bad = NULL;
    CHECK_STATUS(fop_frac_create(1.0, h, 1, NULL, &bad), FOP_ERR_PARAM);
    CHECK(bad == NULL);
    CHECK(strstr(fop_last_error(), "alpha") != NULL);
    CHECK_STATUS(fop_frac_create(0.5, 0.0, 1, NULL, &bad), FOP_ERR_DT);
    CHECK_STATUS(fop_frac_create(0.5, -1e-4, 1, NULL, &bad), FOP_ERR_DT);
    CHECK_STATUS(fop_frac_create(0.5, h, 0, NULL, &bad), FOP_ERR_CONFIG);
    fop_frac_config wrong = {7, 0, 0, 0};
    CHECK_STATUS(fop_frac_create(0.5, h, 1, &wrong, &bad), FOP_ERR_CONFIG);
    fop_frac_config neg = {FOP_FRAC_GL, -3, 0, 0};
    CHECK_STATUS(fop_frac_create(0.5, h, 1, &neg, &bad), FOP_ERR_CONFIG);
    CHECK_STATUS(fop_frac_create(0.5, h, 1, NULL, NULL), FOP_ERR_NULL);

    /* Outputs are checked: dt^-alpha overflowing is refused at create (issue "Hardening",
     * GL with dt = 1e-320), and an overflowing derivative is an error that commits nothing:
     * the valid samples after it stay finite. */
    fop_frac_config gl1 = {FOP_FRAC_GL, 0, 0, 0};
    CHECK_STATUS(fop_frac_create(0.99, 1e-320, 1, &gl1, &bad), FOP_ERR_DT);
    CHECK(bad == NULL);
    CHECK(strstr(fop_last_error(), "overflows") != NULL);
    for (int method = 0; method < 2; ++method) {
        fop_frac_config cfg = {method, 0, 0, 0};
        fop_frac *f = NULL;
        CHECK_STATUS(fop_frac_create(0.5, h, 1, &cfg, &f), FOP_OK);
        double big = 1e308, one = 1.0, da = 0, d1a = 0;
        CHECK_STATUS(fop_frac_step(f, &one, &da, &d1a), FOP_OK);
        CHECK_STATUS(fop_frac_step(f, &big, &da, &d1a), FOP_ERR_NUMERIC);
        CHECK(fop_frac_samples(f) == 1);
        CHECK(strstr(fop_frac_error(f), "overflows") != NULL);
        int finite = 1;
        for (int k = 0; k < 200; ++k) {
            CHECK_STATUS(fop_frac_step(f, &one, &da, &d1a), FOP_OK);
            finite = finite && isfinite(da) && isfinite(d1a);
        }
        CHECK(finite);
        CHECK(strlen(fop_frac_error(f)) == 0); /* a success clears the old message */
        fop_frac_destroy(f);
    }
    /* Past the SOE design horizon: samples x dt > horizon (0.01 s at dt = 1e-3: 0 up to
     * 10 samples, 1 from the 11th); reset starts over; GL has no horizon; NULL is 0. */
    {
        fop_frac_config short_h = {FOP_FRAC_SOE, 0, 0.01, 0};
        fop_frac *f = NULL;
        CHECK_STATUS(fop_frac_create(0.5, 1e-3, 2, &short_h, &f), FOP_OK);
        double xs[2] = {1.0, -1.0}, da[2], d1a[2], nan2[2] = {NAN, 0.0};
        CHECK(fop_frac_past_horizon(f) == 0);
        for (int k = 0; k < 10; ++k) CHECK_STATUS(fop_frac_step(f, xs, da, d1a), FOP_OK);
        CHECK(fop_frac_samples(f) == 10);
        CHECK(fop_frac_past_horizon(f) == 0);
        /* A rejected sample consumes nothing and does not move past the horizon. */
        CHECK_STATUS(fop_frac_step(f, nan2, da, d1a), FOP_ERR_NONFINITE);
        CHECK(fop_frac_past_horizon(f) == 0);
        CHECK_STATUS(fop_frac_step(f, xs, da, d1a), FOP_OK);
        CHECK(fop_frac_samples(f) == 11);
        CHECK(fop_frac_past_horizon(f) == 1);
        CHECK_STATUS(fop_frac_run(f, xs, 1, da, d1a, NULL), FOP_OK);
        CHECK(fop_frac_past_horizon(f) == 1); /* stays past it */
        fop_frac_reset(f);
        CHECK(fop_frac_past_horizon(f) == 0);
        fop_frac_destroy(f);

        /* Default horizon (3600 s): far from it. */
        CHECK_STATUS(fop_frac_create(0.5, 1e-3, 1, NULL, &f), FOP_OK);
        for (int k = 0; k < 100; ++k) CHECK_STATUS(fop_frac_step(f, xs, da, d1a), FOP_OK);
        CHECK(fop_frac_past_horizon(f) == 0);
        fop_frac_destroy(f);

        /* GL: never (its config horizon is ignored). */
        fop_frac_config gl_h = {FOP_FRAC_GL, 4, 0.01, 0};
        CHECK_STATUS(fop_frac_create(0.5, 1e-3, 1, &gl_h, &f), FOP_OK);
        for (int k = 0; k < 50; ++k) CHECK_STATUS(fop_frac_step(f, xs, da, d1a), FOP_OK);
        CHECK(fop_frac_past_horizon(f) == 0);
        fop_frac_destroy(f);
        CHECK(fop_frac_past_horizon(NULL) == 0);
    }
    return CHECK_REPORT("test_fractional");
}
