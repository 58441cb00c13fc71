/* Seeded random fuzz driver of the public C API (no libFuzzer): each case picks an entry
 * point group and calls it with random arguments drawn from a mix of special values
 * (0, +-1, tiny, huge, NaN, +-Inf, random normals), NULL pointers and out-of-range sizes.
 *
 *   fuzz_c_api [seed [cases]]        defaults: seed 20240601, 10000 cases
 *
 * Asserted (each failure is a "violation"; the test fails unless there are none):
 *   - no crash (the sanitizer build makes memory errors fatal);
 *   - every fallible call returns a documented fop_status (0..10);
 *   - on FOP_OK every output is finite;
 *   - inputs known to be invalid (a required NULL, a NaN/Inf where finite values are
 *     required, an invalid count) are refused ("silent acceptance" otherwise);
 *   - a failed step (fop_frac_step, fop_frac_run, fop_controller_step, fop_plant_step)
 *     leaves the object's state unchanged: a twin object created identically is fed only
 *     the accepted inputs, and every accepted step's outputs must match bit for bit.
 * At the end: calls per entry point, successes, errors by code, violations. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "foptsmc.h"

/* ------------------------------------------------------------------------ PRNG (splitmix64) */

static uint64_t rng_state;

static uint64_t next_u64(void) {
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
/* Uniform in [0, 1). */
static double unif(void) { return (double)(next_u64() >> 11) * 0x1.0p-53; }
static double unif_in(double lo, double hi) { return lo + (hi - lo) * unif(); }
/* Uniform integer in [0, n). */
static int below(int n) { return (int)(next_u64() % (uint64_t)n); }
static int chance(double p) { return unif() < p; }
static double normal(void) {
    double u = unif(), v = unif();
    if (u < 1e-300) u = 1e-300;
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* A value from the special mix. */
static double any_double(void) {
    const double sign = chance(0.5) ? 1.0 : -1.0;
    switch (below(14)) {
        case 0: return 0.0;
        case 1: return sign * 0.0;
        case 2: return 1.0;
        case 3: return -1.0;
        case 4: {
            const double tiny[] = {1e-300, DBL_MIN, 5e-324, 1e-310, 1e-30};
            return sign * tiny[below(5)];
        }
        case 5: {
            const double huge[] = {1e300, DBL_MAX, 1e308, 1e200, 1e30};
            return sign * huge[below(5)];
        }
        case 6: return NAN;
        case 7: return INFINITY;
        case 8: return -INFINITY;
        default: return normal() * pow(10.0, unif_in(-3.0, 3.0));
    }
}
/* Mostly a moderate value, sometimes anything. */
static double mostly(double scale, double p_any) {
    return chance(p_any) ? any_double() : scale * normal();
}
static int is_bad(double x) { return !isfinite(x); }

/* A count: mostly in [lo, hi], sometimes 0, negative or huge. */
static int any_count(int lo, int hi) {
    if (chance(0.8)) return lo + below(hi - lo + 1);
    const int special[] = {0, -1, -2, INT_MIN, INT_MAX, hi + 1, lo - 1, 1 << 20, -(1 << 20)};
    return special[below(9)];
}

/* ---------------------------------------------------------------------------- statistics */

enum {
    E_FRAC_CREATE, E_FRAC_STEP, E_FRAC_RUN, E_FRAC_RESET, E_FRAC_PAST_HORIZON,
    E_CTL_CREATE, E_CTL_CREATE_FOR, E_CTL_STEP, E_CTL_RESET,
    E_PLANT_CREATE, E_PLANT_STEP, E_PLANT_ACC, E_PLANT_SCALE, E_PLANT_SET_TIME,
    E_TRAJ_SIN, E_TRAJ_SAMPLES, E_TRAJ_EVAL,
    E_ROBOT_CREATE, E_ROBOT_MASS, E_ROBOT_BIAS, E_ROBOT_GRAVITY, E_ROBOT_CORIOLIS,
    E_MODEL_MASS, E_MODEL_CORIOLIS, E_MODEL_GRAVITY, E_PAPER_TRAJ,
    E_LOOP_SAMPLES, E_LOOP_RUN, E_PT_BOUND, E_FOPTSMC_CHECK, E_BASELINE_CHECK,
    E_TRAJ_SMOOTH, E_LAW_CREATE, E_LAW_SET_PARAMS, E_LAW_SET_APPLIED, E_LAW_STEP, E_LAW_CHECK,
    E_COUNT
};
static const char *const entry_names[E_COUNT] = {
    "fop_frac_create", "fop_frac_step", "fop_frac_run", "fop_frac_reset",
    "fop_frac_past_horizon", "fop_controller_create_*", "fop_controller_create_*_for",
    "fop_controller_step", "fop_controller_reset", "fop_plant_create(_for)", "fop_plant_step",
    "fop_plant_acceleration", "fop_plant_set_disturbance_scale", "fop_plant_set_time",
    "fop_trajectory_create_sinusoid", "fop_trajectory_create_samples", "fop_trajectory_eval",
    "fop_robot_create", "fop_robot_mass", "fop_robot_bias", "fop_robot_gravity",
    "fop_robot_coriolis", "fop_model_mass", "fop_model_coriolis", "fop_model_gravity",
    "fop_paper_trajectory", "fop_loop_samples", "fop_loop_run",
    "fop_foptsmc_predefined_time_bound", "fop_foptsmc_params_check",
    "fop_baseline_params_check", "fop_trajectory_create_smooth_start",
    "fop_controller_create (every law)", "fop_controller_set_params",
    "fop_controller_set_applied_torque", "fop_controller_step (every law)",
    "fop_law_check (mutated)"};

enum { N_CODES = 11 };
static long long calls[E_COUNT], oks[E_COUNT], errs[E_COUNT][N_CODES];
static long long violations, silent_acceptances, bad_status, nonfinite_ok, twin_mismatch,
    state_changed;
static long long case_index;
static uint64_t seed;

static void violation(long long *kind, const char *what, const char *detail) {
    ++violations;
    ++*kind;
    if (violations <= 30)
        fprintf(stderr, "VIOLATION (seed %llu, case %lld): %s: %s\n", (unsigned long long)seed,
                case_index, what, detail);
}

/* Count a call's status; a status outside 0..10 is a violation. */
static int record(int e, int s) {
    ++calls[e];
    if (s < 0 || s >= N_CODES) {
        char buf[64];
        snprintf(buf, sizeof buf, "returned %d", s);
        violation(&bad_status, entry_names[e], buf);
        return s;
    }
    if (s == FOP_OK) ++oks[e];
    else ++errs[e][s];
    return s;
}

/* The call was given an invalid input: it must not return FOP_OK. */
static void expect_refused(int e, int s, const char *why) {
    if (s == FOP_OK) violation(&silent_acceptances, entry_names[e], why);
}

static int finite_all(const double *x, long long n) {
    for (long long i = 0; i < n; ++i)
        if (!isfinite(x[i])) return 0;
    return 1;
}
static void expect_finite(int e, const double *x, long long n, const char *what) {
    if (x && !finite_all(x, n)) violation(&nonfinite_ok, entry_names[e], what);
}

/* ----------------------------------------------------------------------- random arguments */

static void random_frac_config(fop_frac_config *cfg) {
    fop_frac_config_default(cfg);
    cfg->method = chance(0.9) ? below(2) : any_count(-3, 5);
    if (chance(0.5)) {
        const int mem[] = {0, 1, 2, 3, 5, 16, 64, 200, 1000, -1, -1000, 100001, 10000001,
                           INT_MAX, INT_MIN};
        cfg->memory = mem[below(15)];
    }
    if (chance(0.3)) {
        const double hz[] = {0.0, 1e-3, 0.01, 1.0, 3600.0, 1e6, -1.0, NAN, INFINITY, 1e300,
                             1e-300, DBL_MAX};
        cfg->horizon = hz[below(12)];
    }
    if (chance(0.3)) {
        const double tol[] = {0.0, 1e-10, 1e-14, 1e-2, 1e-6, 1e-15, 0.5, -1e-10, NAN, INFINITY};
        cfg->tolerance = tol[below(10)];
    }
}

static double random_dt(void) {
    if (chance(0.75)) {
        const double dts[] = {1e-4, 1e-3, 1e-2, 5e-4};
        return chance(0.5) ? dts[below(4)] : unif_in(1e-5, 2e-2);
    }
    return any_double();
}

static double random_alpha(void) {
    if (chance(0.75)) return unif_in(0.001, 0.999);
    const double a[] = {0.0, 1.0, -0.5, 1.5, 1e-300, 0.999999999, 1e-12};
    return chance(0.5) ? a[below(7)] : any_double();
}

static void random_foptsmc_params(fop_foptsmc_params *p) {
    fop_foptsmc_params_default(p);
    double *f = &p->a1;
    const int nf = (int)(sizeof *p / sizeof(double));
    const int mode = below(3);
    for (int i = 0; i < nf; ++i) {
        if (mode == 1 && chance(0.15)) f[i] = any_double();
        if (mode == 2) f[i] = chance(0.5) ? fabs(mostly(1.0, 0.2)) : unif();
    }
}

static void random_baseline_params(fop_baseline_params *p) {
    fop_baseline_params_default(p);
    double *f = &p->k1;
    const int nf = (int)(sizeof *p / sizeof(double));
    const int mode = below(3);
    for (int i = 0; i < nf; ++i) {
        if (mode == 1 && chance(0.15)) f[i] = any_double();
        if (mode == 2) f[i] = chance(0.5) ? fabs(mostly(1.0, 0.2)) : unif_in(0.0, 3.0);
    }
}

/* Fill v[0..n) with moderate values; with probability p_bad per entry a special one.
 * Returns 1 if any entry is not finite. */
static int fill(double *v, int n, double scale, double p_bad) {
    int bad = 0;
    for (int i = 0; i < n; ++i) {
        v[i] = chance(p_bad) ? any_double() : scale * normal();
        bad |= is_bad(v[i]);
    }
    return bad;
}

/* ------------------------------------------------------------------ robots for the cases */

static const fop_robot_desc *puma_desc;
static int (*real_law_eval)(const double **, double **, long long *, double *, int);
static int (*real_surface_eval)(const double **, double **, long long *, double *, int);
static int (*real_plant_eval)(const double **, double **, long long *, double *, int);
static int (*real_switch_eval)(const double **, double **, long long *, double *, int);

/* Generated functions that fail on some inputs (exercise FOP_ERR_GENERATED in steps).  The
 * FoPtSMC step calls its law's two halves: the first fails for q[0] > 2.5, the second for
 * 1.5 < q[0] <= 2.5. */
static int failing_law(const double **arg, double **res, long long *iw, double *w, int mem) {
    if (arg[0] && arg[0][0] > 1.5) return 1;
    return real_law_eval(arg, res, iw, w, mem);
}
static int failing_surface(const double **arg, double **res, long long *iw, double *w,
                           int mem) {
    if (arg[0] && arg[0][0] > 2.5) return 1;
    return real_surface_eval(arg, res, iw, w, mem);
}
static int failing_plant(const double **arg, double **res, long long *iw, double *w, int mem) {
    if (arg[1] && arg[1][0] > 1.5) return 1; /* q[0], also at RK4 stages */
    return real_plant_eval(arg, res, iw, w, mem);
}
static int failing_switch(const double **arg, double **res, long long *iw, double *w, int mem) {
    if (arg[0] && arg[0][1] > 1.5) return 1;
    return real_switch_eval(arg, res, iw, w, mem);
}
static int failing_work(long long *a, long long *r, long long *iw, long long *w) {
    (void)a, (void)r, (void)iw, (void)w;
    return 1;
}
static long long n_big(void) { return 1000; }
static const long long *no_sparsity(long long i) { (void)i; return NULL; }
static const long long sparse_diag[] = {3, 3, 0, 0, 1, 2, 3, 0, 1, 2};
static const long long *sparse(long long i) { (void)i; return sparse_diag; }

/* A robot made from the PUMA 560 descriptor with a failing plant function (valid), and the
 * built-in laws with failing functions, which controllers of that robot use. */
static fop_robot_desc failing_desc;
static fop_robot *failing_robot;
static fop_law_desc failing_foptsmc, failing_baseline;

static const fop_robot *random_robot(void) {
    switch (below(4)) {
        case 0: return NULL;
        case 1: return fop_robot_puma560();
        case 2: return failing_robot;
        default: return fop_robot_puma560();
    }
}

/* --------------------------------------------------------------------------- frac cases */

enum { MAXCH = 64, RUN_N = 16 };

static void frac_compare(fop_frac *f, fop_frac *twin, const double *cfg_dt_h, int soe) {
    const long long ns = fop_frac_samples(f);
    if (ns != fop_frac_samples(twin))
        violation(&twin_mismatch, "fop_frac_samples", "engine and twin differ");
    int ph = fop_frac_past_horizon(f);
    ++calls[E_FRAC_PAST_HORIZON];
    ++oks[E_FRAC_PAST_HORIZON];
    if (ph != 0 && ph != 1) violation(&bad_status, "fop_frac_past_horizon", "not 0 or 1");
    if (ph != fop_frac_past_horizon(twin))
        violation(&twin_mismatch, "fop_frac_past_horizon", "engine and twin differ");
    const int expected = soe ? ((double)ns * cfg_dt_h[0] > cfg_dt_h[1]) : 0;
    if (ph != expected) {
        char buf[128];
        snprintf(buf, sizeof buf, "%d at %lld samples, dt %g, horizon %g (soe %d)", ph, ns,
                 cfg_dt_h[0], cfg_dt_h[1], soe);
        violation(&twin_mismatch, "fop_frac_past_horizon", buf);
    }
}

static void case_frac(void) {
    const double alpha = random_alpha(), dt = random_dt();
    const int channels = chance(0.8) ? 1 + below(8) : any_count(1, MAXCH);
    fop_frac_config cfg;
    random_frac_config(&cfg);
    const int use_cfg = chance(0.8);
    fop_frac *f = NULL, *twin = NULL;
    fop_frac **out = chance(0.02) ? NULL : &f;
    int s = record(E_FRAC_CREATE, fop_frac_create(alpha, dt, channels, use_cfg ? &cfg : NULL, out));
    if (!out) {
        expect_refused(E_FRAC_CREATE, s, "out is NULL");
        return;
    }
    if (is_bad(alpha) || is_bad(dt) || !(alpha > 0 && alpha < 1) || !(dt > 0))
        expect_refused(E_FRAC_CREATE, s, "alpha or dt out of range");
    if (channels < 1 || channels > MAXCH) expect_refused(E_FRAC_CREATE, s, "bad channels");
    if (s != FOP_OK) {
        if (f) violation(&silent_acceptances, "fop_frac_create", "out not NULL on failure");
        if (!fop_last_error()[0]) violation(&bad_status, "fop_frac_create", "no message");
        return;
    }
    if (fop_frac_create(alpha, dt, channels, use_cfg ? &cfg : NULL, &twin) != FOP_OK) {
        violation(&twin_mismatch, "fop_frac_create", "twin creation failed");
        fop_frac_destroy(f);
        return;
    }
    const int soe = !use_cfg || cfg.method == FOP_FRAC_SOE;
    const double dt_h[2] = {dt, (use_cfg && cfg.horizon != 0.0) ? cfg.horizon : 3600.0};
    if (soe != (fop_frac_terms(f) > 0))
        violation(&twin_mismatch, "fop_frac_terms", "SOE without terms or GL with terms");

    static double x[RUN_N * MAXCH], da[RUN_N * MAXCH], d1a[RUN_N * MAXCH];
    static double tda[MAXCH], td1a[MAXCH];
    /* A long window (up to 10^5 taps x channels) is slow under the sanitizers: few steps. */
    const int ops = fop_frac_window(f) * channels > 20000 ? 1 + below(3) : 1 + below(14);
    for (int op = 0; op < ops; ++op) {
        const int what = below(10);
        if (what < 6) { /* one step */
            const int null_x = chance(0.03);
            int bad = fill(x, channels, chance(0.5) ? 1.0 : 1e3, chance(0.3) ? 0.1 : 0.0);
            if (chance(0.3)) { /* sign-like input, as in the controllers */
                for (int c = 0; c < channels; ++c) x[c] = chance(0.5) ? 1.0 : -1.0;
                bad = 0;
                if (chance(0.1)) { x[below(channels)] = any_double(); bad = !finite_all(x, channels); }
            }
            double *pa = chance(0.8) ? da : NULL, *p1 = chance(0.8) ? d1a : NULL;
            s = record(E_FRAC_STEP, fop_frac_step(f, null_x ? NULL : x, pa, p1));
            if (null_x) expect_refused(E_FRAC_STEP, s, "x is NULL");
            if (bad) expect_refused(E_FRAC_STEP, s, "x contains NaN or Inf");
            if (s == FOP_OK) {
                expect_finite(E_FRAC_STEP, pa, channels, "D^alpha not finite on FOP_OK");
                expect_finite(E_FRAC_STEP, p1, channels, "D^(1+alpha) not finite on FOP_OK");
                if (fop_frac_step(twin, x, tda, td1a) != FOP_OK)
                    violation(&twin_mismatch, "fop_frac_step", "twin refused an accepted sample");
                else if ((pa && memcmp(pa, tda, sizeof(double) * channels) != 0) ||
                         (p1 && memcmp(p1, td1a, sizeof(double) * channels) != 0))
                    violation(&state_changed, "fop_frac_step",
                              "outputs differ from the twin's (a failed step changed the state)");
            } else if (!fop_frac_error(f)[0]) {
                violation(&bad_status, "fop_frac_error", "empty after a failed step");
            }
        } else if (what < 8) { /* a run */
            long long n = chance(0.85) ? below(RUN_N + 1) : (chance(0.5) ? -1 - below(3) : LLONG_MIN);
            const int null_x = chance(0.05);
            int bad_at = -1;
            for (int k = 0; k < RUN_N * channels; ++k) x[k] = chance(0.5) ? 1.0 : -1.0;
            if (chance(0.3)) {
                bad_at = below(RUN_N);
                x[bad_at * channels + below(channels)] = chance(0.5) ? NAN : any_double();
                if (finite_all(x + bad_at * channels, channels)) bad_at = -1;
            }
            if (chance(0.1) && (bad_at >= 0 || null_x)) n = chance(0.5) ? LLONG_MAX : (1LL << 40);
            long long n_done = -7;
            long long *pd = chance(0.8) ? &n_done : NULL;
            double *pa = chance(0.8) ? da : NULL, *p1 = chance(0.8) ? d1a : NULL;
            const long long before = fop_frac_samples(f);
            s = record(E_FRAC_RUN, fop_frac_run(f, null_x ? NULL : x, n, pa, p1, pd));
            const long long done = fop_frac_samples(f) - before;
            if (pd && n_done != done)
                violation(&twin_mismatch, "fop_frac_run", "n_done differs from samples consumed");
            if (n < 0) expect_refused(E_FRAC_RUN, s, "negative n");
            if (null_x && n > 0) expect_refused(E_FRAC_RUN, s, "x is NULL");
            if (bad_at >= 0 && n > bad_at) {
                expect_refused(E_FRAC_RUN, s, "x contains NaN or Inf");
                if (done > bad_at)
                    violation(&silent_acceptances, "fop_frac_run", "consumed a non-finite sample");
            }
            if (s == FOP_OK && done != (n > 0 ? n : 0))
                violation(&twin_mismatch, "fop_frac_run", "FOP_OK without consuming n samples");
            for (long long k = 0; k < done; ++k) {
                const double *xk = x + k * channels;
                if (fop_frac_step(twin, xk, tda, td1a) != FOP_OK) {
                    violation(&twin_mismatch, "fop_frac_run", "twin refused a consumed sample");
                    break;
                }
                if (pa && !finite_all(pa + k * channels, channels))
                    violation(&nonfinite_ok, "fop_frac_run", "non-finite output of a consumed sample");
                if ((pa && memcmp(pa + k * channels, tda, sizeof(double) * channels) != 0) ||
                    (p1 && memcmp(p1 + k * channels, td1a, sizeof(double) * channels) != 0)) {
                    violation(&state_changed, "fop_frac_run", "outputs differ from the twin's");
                    break;
                }
            }
        } else if (what == 8) {
            ++calls[E_FRAC_RESET];
            ++oks[E_FRAC_RESET];
            fop_frac_reset(f);
            fop_frac_reset(twin);
            if (fop_frac_samples(f) != 0) violation(&twin_mismatch, "fop_frac_reset", "samples != 0");
        } else {
            /* NULL engine calls. */
            s = record(E_FRAC_STEP, fop_frac_step(NULL, x, da, d1a));
            expect_refused(E_FRAC_STEP, s, "engine is NULL");
            s = record(E_FRAC_RUN, fop_frac_run(NULL, x, 1, da, d1a, NULL));
            expect_refused(E_FRAC_RUN, s, "engine is NULL");
            fop_frac_reset(NULL);
            if (fop_frac_past_horizon(NULL) != 0)
                violation(&bad_status, "fop_frac_past_horizon", "NULL is not 0");
            if (fop_frac_samples(NULL) != -1 || fop_frac_error(NULL) == NULL)
                violation(&bad_status, "fop_frac accessors", "NULL engine");
        }
        frac_compare(f, twin, dt_h, soe);
    }
    fop_frac_destroy(f);
    fop_frac_destroy(twin);
}

/* --------------------------------------------------------------------- controller cases */

static int create_controller(int kind, int use_for, const fop_robot *robot,
                             const fop_foptsmc_params *fp, const fop_baseline_params *bp,
                             double dt, const fop_frac_config *frac, fop_controller **out) {
    if (use_for && robot == failing_robot) {
        /* The generic create with a failing law (the structs are the tables' vectors). */
        const int base = kind == FOP_CONTROLLER_BASELINE;
        const void *p = base ? (const void *)bp : (const void *)fp;
        return fop_controller_create(robot, base ? &failing_baseline : &failing_foptsmc,
                                     (const double *)p,
                                     base ? (int)(sizeof *bp / sizeof(double))
                                          : (int)(sizeof *fp / sizeof(double)),
                                     dt, frac, out);
    }
    if (kind == FOP_CONTROLLER_BASELINE)
        return use_for ? fop_controller_create_baseline_for(robot, bp, dt, frac, out)
                       : fop_controller_create_baseline(bp, dt, frac, out);
    return use_for ? fop_controller_create_foptsmc_for(robot, fp, dt, frac, out)
                   : fop_controller_create_foptsmc(fp, dt, frac, out);
}

static void case_controller(void) {
    const int kind = below(2), use_for = chance(0.5);
    const fop_robot *robot = random_robot();
    fop_foptsmc_params fp;
    fop_baseline_params bp;
    random_foptsmc_params(&fp);
    random_baseline_params(&bp);
    const int null_p = chance(0.15);
    fop_frac_config frac;
    random_frac_config(&frac);
    if (chance(0.5)) { /* controllers mostly run with a sane engine */
        frac.memory = chance(0.5) ? 0 : 1 + below(100);
        frac.horizon = chance(0.8) ? 0.0 : frac.horizon;
    }
    const int null_frac = chance(0.4);
    const double dt = random_dt();
    fop_controller *c = NULL, *twin = NULL;
    const int null_out = chance(0.02);
    const int e = use_for ? E_CTL_CREATE_FOR : E_CTL_CREATE;
    int s = record(e, create_controller(kind, use_for, robot, null_p ? NULL : &fp,
                                        null_p ? NULL : &bp, dt, null_frac ? NULL : &frac,
                                        null_out ? NULL : &c));
    if (null_out) {
        expect_refused(e, s, "out is NULL");
        return;
    }
    if (is_bad(dt) || !(dt > 0)) expect_refused(e, s, "dt out of range");
    if (!null_p) {
        const int chk = kind == FOP_CONTROLLER_BASELINE ? fop_baseline_params_check(&bp)
                                                        : fop_foptsmc_params_check(&fp);
        if (chk != FOP_OK) expect_refused(e, s, "parameters refused by *_params_check");
    }
    if (s != FOP_OK) {
        if (c) violation(&silent_acceptances, entry_names[e], "out not NULL on failure");
        return;
    }
    if (create_controller(kind, use_for, robot, null_p ? NULL : &fp, null_p ? NULL : &bp, dt,
                          null_frac ? NULL : &frac, &twin) != FOP_OK) {
        violation(&twin_mismatch, entry_names[e], "twin creation failed");
        fop_controller_destroy(c);
        return;
    }
    if (fop_controller_kind_of(c) != kind || fop_controller_dt(c) != dt ||
        fop_controller_robot(c) != (use_for && robot ? robot : fop_robot_puma560()))
        violation(&twin_mismatch, "fop_controller accessors", "kind, dt or robot wrong");
    const int n = fop_robot_nq(fop_controller_robot(c));
    double in[5][FOP_MAX_JOINTS], buf[3 * FOP_MAX_JOINTS], sig[FOP_MAX_JOINTS];
    double ttau[FOP_MAX_JOINTS], tsig[FOP_MAX_JOINTS];
    const double scales[5] = {0.5, 1.0, 0.5, 1.0, 2.0};
    const int steps = 1 + below(12);
    for (int k = 0; k < steps; ++k) {
        if (chance(0.05)) {
            ++calls[E_CTL_RESET];
            ++oks[E_CTL_RESET];
            fop_controller_reset(c);
            fop_controller_reset(twin);
            fop_controller_reset(NULL);
            continue;
        }
        int bad = 0, null_in = 0;
        const double p_bad = chance(0.3) ? 0.05 : 0.0;
        const double *ptr[5];
        for (int j = 0; j < 5; ++j) {
            bad |= fill(in[j], n, chance(0.1) ? 1e3 : scales[j], p_bad);
            ptr[j] = in[j];
            if (chance(0.01)) {
                ptr[j] = NULL;
                null_in = 1;
            }
        }
        double *tau = buf + FOP_MAX_JOINTS, *sigma = sig;
        const int sig_mode = below(20);
        int overlap = 0;
        if (sig_mode < 4) sigma = NULL;
        else if (sig_mode == 4) {
            sigma = tau + (below(2 * n - 1) - (n - 1)); /* overlapping */
            overlap = 1;
        }
        const int null_tau = chance(0.01);
        s = record(E_CTL_STEP, fop_controller_step(c, ptr[0], ptr[1], ptr[2], ptr[3], ptr[4],
                                                   null_tau ? NULL : tau, sigma));
        if (null_in || null_tau) expect_refused(E_CTL_STEP, s, "a required pointer is NULL");
        if (bad) expect_refused(E_CTL_STEP, s, "an input contains NaN or Inf");
        if (overlap) expect_refused(E_CTL_STEP, s, "tau and sigma overlap");
        if (s != FOP_OK) {
            if (!fop_controller_error(c)[0])
                violation(&bad_status, "fop_controller_error", "empty after a failed step");
            continue;
        }
        expect_finite(E_CTL_STEP, tau, n, "tau not finite on FOP_OK");
        expect_finite(E_CTL_STEP, sigma, n, "sigma not finite on FOP_OK");
        if (fop_controller_step(twin, in[0], in[1], in[2], in[3], in[4], ttau, tsig) != FOP_OK)
            violation(&twin_mismatch, "fop_controller_step", "twin refused accepted inputs");
        else if (memcmp(tau, ttau, sizeof(double) * n) != 0 ||
                 (sigma && memcmp(sigma, tsig, sizeof(double) * n) != 0))
            violation(&state_changed, "fop_controller_step",
                      "outputs differ from the twin's (a failed step changed the state)");
    }
    s = record(E_CTL_STEP, fop_controller_step(NULL, in[0], in[1], in[2], in[3], in[4], ttau, tsig));
    expect_refused(E_CTL_STEP, s, "controller is NULL");
    fop_controller_destroy(c);
    fop_controller_destroy(twin);
}

/* -------------------------------------------------------------------------- plant cases */

static void case_plant(void) {
    const fop_robot *robot = random_robot();
    const int use_for = chance(0.5);
    fop_plant *p = NULL, *twin = NULL;
    const int null_out = chance(0.02);
    int s = record(E_PLANT_CREATE, use_for ? fop_plant_create_for(robot, null_out ? NULL : &p)
                                           : fop_plant_create(null_out ? NULL : &p));
    if (null_out) {
        expect_refused(E_PLANT_CREATE, s, "out is NULL");
        return;
    }
    if (s != FOP_OK) return;
    if ((use_for ? fop_plant_create_for(robot, &twin) : fop_plant_create(&twin)) != FOP_OK) {
        violation(&twin_mismatch, "fop_plant_create", "twin creation failed");
        fop_plant_destroy(p);
        return;
    }
    const int n = fop_robot_nq(fop_plant_robot(p));
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], tau[FOP_MAX_JOINTS];
    double q0[FOP_MAX_JOINTS], qd0[FOP_MAX_JOINTS], tq[FOP_MAX_JOINTS], tqd[FOP_MAX_JOINTS];
    double qdd[FOP_MAX_JOINTS], tqdd[FOP_MAX_JOINTS];
    const int ops = 1 + below(10);
    for (int op = 0; op < ops; ++op) {
        const int what = below(10);
        const double p_bad = chance(0.3) ? 0.05 : 0.0;
        int bad = fill(q, n, chance(0.1) ? 100.0 : 0.7, p_bad);
        bad |= fill(qd, n, chance(0.1) ? 1e3 : 1.0, p_bad);
        bad |= fill(tau, n, chance(0.2) ? 1e6 : 50.0, p_bad);
        if (what < 6) {
            double dt = chance(0.8) ? (chance(0.5) ? 1e-3 : unif_in(1e-5, 1e-2)) : any_double();
            int substeps;
            if (chance(0.9)) substeps = 1 + below(3);
            else if (chance(0.005)) substeps = FOP_MAX_SUBSTEPS; /* slow: rare */
            else {
                const int sp[] = {0, -1, INT_MIN, INT_MAX, FOP_MAX_SUBSTEPS + 1, 100};
                substeps = sp[below(6)];
            }
            const int nq_null = chance(0.01), nqd_null = chance(0.01), ntau_null = chance(0.01);
            memcpy(q0, q, sizeof q);
            memcpy(qd0, qd, sizeof qd);
            const double t_before = fop_plant_time(p);
            s = record(E_PLANT_STEP, fop_plant_step(p, nq_null ? NULL : q, nqd_null ? NULL : qd,
                                                    ntau_null ? NULL : tau, dt, substeps));
            if (nq_null || nqd_null || ntau_null) expect_refused(E_PLANT_STEP, s, "NULL pointer");
            if (bad) expect_refused(E_PLANT_STEP, s, "an input contains NaN or Inf");
            if (is_bad(dt) || !(dt > 0)) expect_refused(E_PLANT_STEP, s, "dt out of range");
            if (substeps < 1 || substeps > FOP_MAX_SUBSTEPS)
                expect_refused(E_PLANT_STEP, s, "substeps out of range");
            if (s != FOP_OK) {
                if (memcmp(q, q0, sizeof(double) * n) != 0 || memcmp(qd, qd0, sizeof(double) * n) != 0 ||
                    fop_plant_time(p) != t_before)
                    violation(&state_changed, "fop_plant_step", "a failed step changed q, qd or t");
                if (!fop_plant_error(p)[0])
                    violation(&bad_status, "fop_plant_error", "empty after a failed step");
                continue;
            }
            expect_finite(E_PLANT_STEP, q, n, "q not finite on FOP_OK");
            expect_finite(E_PLANT_STEP, qd, n, "qd not finite on FOP_OK");
            memcpy(tq, q0, sizeof q0);
            memcpy(tqd, qd0, sizeof qd0);
            if (fop_plant_step(twin, tq, tqd, tau, dt, substeps) != FOP_OK)
                violation(&twin_mismatch, "fop_plant_step", "twin refused accepted inputs");
            else if (memcmp(q, tq, sizeof(double) * n) != 0 || memcmp(qd, tqd, sizeof(double) * n) != 0 ||
                     fop_plant_time(p) != fop_plant_time(twin))
                violation(&state_changed, "fop_plant_step",
                          "outputs differ from the twin's (a failed call changed the state)");
        } else if (what < 8) {
            const int null_qdd = chance(0.05);
            s = record(E_PLANT_ACC, fop_plant_acceleration(p, q, qd, tau, null_qdd ? NULL : qdd));
            if (null_qdd) expect_refused(E_PLANT_ACC, s, "qdd is NULL");
            if (bad) expect_refused(E_PLANT_ACC, s, "an input contains NaN or Inf");
            if (s == FOP_OK) {
                expect_finite(E_PLANT_ACC, qdd, n, "qdd not finite on FOP_OK");
                if (fop_plant_acceleration(twin, q, qd, tau, tqdd) != FOP_OK ||
                    memcmp(qdd, tqdd, sizeof(double) * n) != 0)
                    violation(&state_changed, "fop_plant_acceleration", "differs from the twin's");
            }
        } else if (what == 8) {
            const double scale = chance(0.5) ? unif_in(0.0, 2.0) : any_double();
            s = record(E_PLANT_SCALE, fop_plant_set_disturbance_scale(p, scale));
            if (is_bad(scale)) expect_refused(E_PLANT_SCALE, s, "scale not finite");
            if (s == FOP_OK && fop_plant_set_disturbance_scale(twin, scale) != FOP_OK)
                violation(&twin_mismatch, "fop_plant_set_disturbance_scale", "twin refused");
            s = record(E_PLANT_SCALE, fop_plant_set_disturbance_scale(NULL, scale));
            expect_refused(E_PLANT_SCALE, s, "plant is NULL");
        } else {
            const double t = chance(0.5) ? unif_in(0.0, 10.0) : any_double();
            ++calls[E_PLANT_SET_TIME];
            ++oks[E_PLANT_SET_TIME];
            fop_plant_set_time(p, t);
            fop_plant_set_time(twin, t);
            fop_plant_set_time(NULL, t);
            if (!isfinite(fop_plant_time(p)) || fop_plant_time(p) != fop_plant_time(twin))
                violation(&twin_mismatch, "fop_plant_set_time", "clock not finite or differs");
        }
    }
    s = record(E_PLANT_STEP, fop_plant_step(NULL, q, qd, tau, 1e-3, 1));
    expect_refused(E_PLANT_STEP, s, "plant is NULL");
    s = record(E_PLANT_ACC, fop_plant_acceleration(NULL, q, qd, tau, qdd));
    expect_refused(E_PLANT_ACC, s, "plant is NULL");
    fop_plant_destroy(p);
    fop_plant_destroy(twin);
}

/* --------------------------------------------------------------------- trajectory cases */

enum { SAMPLES_MAX = 40 };

static void eval_trajectory(const fop_trajectory *tr, double t0, double h) {
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], qdd[FOP_MAX_JOINTS];
    const int n = fop_trajectory_nq(tr);
    const int evals = 1 + below(6);
    for (int k = 0; k < evals; ++k) {
        double t;
        switch (below(4)) {
            case 0: t = any_double(); break;
            case 1: t = t0 + h * below(SAMPLES_MAX + 2); break;
            case 2: t = t0 + h * unif_in(-2.0, SAMPLES_MAX + 2.0); break;
            default: t = unif_in(-1.0, 20.0); break;
        }
        const int which_null = below(12);
        int s = record(E_TRAJ_EVAL, fop_trajectory_eval(tr, t, which_null == 0 ? NULL : q,
                                                        which_null == 1 ? NULL : qd,
                                                        which_null == 2 ? NULL : qdd));
        if (which_null <= 2) expect_refused(E_TRAJ_EVAL, s, "an output is NULL");
        if (is_bad(t)) expect_refused(E_TRAJ_EVAL, s, "t not finite");
        if (s == FOP_OK) {
            expect_finite(E_TRAJ_EVAL, q, n, "q_des not finite on FOP_OK");
            expect_finite(E_TRAJ_EVAL, qd, n, "qd_des not finite on FOP_OK");
            expect_finite(E_TRAJ_EVAL, qdd, n, "qdd_des not finite on FOP_OK");
        }
    }
}

static fop_trajectory *random_sinusoid(int nq, int *status) {
    double c[FOP_MAX_JOINTS], a[FOP_MAX_JOINTS], om[FOP_MAX_JOINTS], ph[FOP_MAX_JOINTS];
    const double p_bad = chance(0.3) ? 0.05 : 0.0;
    const int ok_n = nq >= 1 && nq <= FOP_MAX_JOINTS;
    const int m = ok_n ? nq : FOP_MAX_JOINTS;
    int bad = fill(c, m, 0.5, p_bad);
    bad |= fill(a, m, 0.3, p_bad);
    bad |= fill(om, m, 3.0, p_bad);
    const int null_ph = chance(0.3);
    const int bad_ph = fill(ph, m, 1.0, p_bad);
    if (!null_ph) bad |= bad_ph;
    const int which_null = below(30);
    fop_trajectory *tr = NULL;
    int s = record(E_TRAJ_SIN, fop_trajectory_create_sinusoid(
                                   nq, which_null == 0 ? NULL : c, which_null == 1 ? NULL : a,
                                   which_null == 2 ? NULL : om, null_ph ? NULL : ph,
                                   which_null == 3 ? NULL : &tr));
    if (which_null <= 3) expect_refused(E_TRAJ_SIN, s, "a required pointer is NULL");
    if (ok_n && bad) expect_refused(E_TRAJ_SIN, s, "an input contains NaN or Inf");
    if (!ok_n) expect_refused(E_TRAJ_SIN, s, "nq out of range");
    if (s == FOP_OK && fop_trajectory_nq(tr) != nq)
        violation(&twin_mismatch, "fop_trajectory_nq", "wrong nq");
    if (status) *status = s;
    return s == FOP_OK ? tr : NULL;
}

static fop_trajectory *random_samples(int nq, int *status, double *t0_out, double *h_out) {
    static double q[SAMPLES_MAX * FOP_MAX_JOINTS], qd[SAMPLES_MAX * FOP_MAX_JOINTS],
        qdd[SAMPLES_MAX * FOP_MAX_JOINTS];
    const int ok_n = nq >= 1 && nq <= FOP_MAX_JOINTS;
    long long n;
    if (chance(0.85)) n = 2 + below(SAMPLES_MAX - 1);
    else {
        const long long sp[] = {0, 1, -1, LLONG_MIN, LLONG_MAX, (1LL << 40) + 1,
                                ok_n ? (1LL << 40) / nq + 1 : 0};
        n = sp[below(7)];
    }
    const int n_ok = ok_n && n >= 2 && n <= (1LL << 40) / nq;
    if (n_ok && n > SAMPLES_MAX) n = SAMPLES_MAX; /* never claim more than the buffers hold */
    const double p_bad = chance(0.2) ? 0.01 : 0.0;
    const int m = (int)(n_ok ? n * nq : 0);
    int bad = fill(q, m, 0.5, p_bad);
    bad |= fill(qd, m, 1.0, p_bad);
    bad |= fill(qdd, m, 5.0, p_bad);
    const double t0 = chance(0.8) ? unif_in(-1.0, 1.0) : any_double();
    const double h = chance(0.8) ? unif_in(1e-3, 0.5) : any_double();
    const int which_null = below(30);
    fop_trajectory *tr = NULL;
    int s = record(E_TRAJ_SAMPLES,
                   fop_trajectory_create_samples(nq, n, t0, h, which_null == 0 ? NULL : q,
                                                 which_null == 1 ? NULL : qd,
                                                 which_null == 2 ? NULL : qdd,
                                                 which_null == 3 ? NULL : &tr));
    if (which_null <= 3) expect_refused(E_TRAJ_SAMPLES, s, "a required pointer is NULL");
    if (!n_ok) expect_refused(E_TRAJ_SAMPLES, s, "nq or n out of range");
    if (n_ok && (bad || is_bad(t0) || is_bad(h) || !(h > 0)))
        expect_refused(E_TRAJ_SAMPLES, s, "non-finite samples, t0 or h");
    if (status) *status = s;
    if (t0_out) *t0_out = t0;
    if (h_out) *h_out = h;
    return s == FOP_OK ? tr : NULL;
}

/* Smooth starts nested up to 24 deep into the paper's trajectory, random arguments: deeper
 * than FOP_TRAJECTORY_MAX_DEPTH, a NULL or non-finite q0, a non-finite qd0 or a duration
 * that is not positive and finite must be refused; every accepted one evaluates. */
static void smooth_starts(void) {
    fop_trajectory *nest[32] = {0};
    const fop_trajectory *task = fop_trajectory_paper();
    const int depth = 1 + below(24);
    int made = 0;
    for (int level = 2; level <= depth + 1; ++level) {
        double q0[3], qd0[3];
        const int q0_bad = fill(q0, 3, 0.5, 0.05), qd0_bad = fill(qd0, 3, 0.5, 0.05);
        const int null_q0 = chance(0.02), null_qd0 = chance(0.3);
        const double duration = chance(0.9) ? unif_in(1e-3, 3.0) : any_double();
        fop_trajectory *tr = NULL;
        const int s = record(E_TRAJ_SMOOTH, fop_trajectory_create_smooth_start(
                                                 task, null_q0 ? NULL : q0,
                                                 null_qd0 ? NULL : qd0, duration, &tr));
        if (level > FOP_TRAJECTORY_MAX_DEPTH)
            expect_refused(E_TRAJ_SMOOTH, s, "deeper than FOP_TRAJECTORY_MAX_DEPTH");
        if (null_q0 || q0_bad || (!null_qd0 && qd0_bad) || !isfinite(duration) ||
            !(duration > 0))
            expect_refused(E_TRAJ_SMOOTH, s, "NULL q0, non-finite q0/qd0 or bad duration");
        if (s != FOP_OK) {
            if (tr) violation(&bad_status, "fop_trajectory_create_smooth_start",
                              "*out set on failure");
            break;
        }
        nest[made++] = tr;
        task = tr;
        double q[3], qd[3], qdd[3];
        const double t = chance(0.8) ? unif_in(-1.0, 5.0) : any_double();
        const int se = record(E_TRAJ_EVAL, fop_trajectory_eval(tr, t, q, qd, qdd));
        if (!isfinite(t)) expect_refused(E_TRAJ_EVAL, se, "non-finite t");
        if (se == FOP_OK) {
            expect_finite(E_TRAJ_EVAL, q, 3, "q");
            expect_finite(E_TRAJ_EVAL, qd, 3, "qd");
            expect_finite(E_TRAJ_EVAL, qdd, 3, "qdd");
        }
    }
    while (made > 0) fop_trajectory_destroy(nest[--made]);
}

static void case_trajectory(void) {
    const int nq = chance(0.8) ? 1 + below(6) : any_count(1, FOP_MAX_JOINTS);
    if (chance(0.5)) {
        fop_trajectory *tr = random_sinusoid(nq, NULL);
        if (tr) eval_trajectory(tr, 0.0, 0.1);
        fop_trajectory_destroy(tr);
    } else {
        double t0 = 0, h = 0.1;
        fop_trajectory *tr = random_samples(nq, NULL, &t0, &h);
        if (tr) eval_trajectory(tr, t0, h);
        fop_trajectory_destroy(tr);
    }
    if (chance(0.2)) eval_trajectory(fop_trajectory_paper(), 0.0, 0.1);
    if (chance(0.5)) smooth_starts();
    double q[3], qd[3], qdd[3];
    int s = record(E_TRAJ_EVAL, fop_trajectory_eval(NULL, 0.0, q, qd, qdd));
    expect_refused(E_TRAJ_EVAL, s, "trajectory is NULL");
    fop_trajectory_destroy(NULL);
}

/* -------------------------------------------------------------------------- robot cases */

static const char *const bad_names[FOP_MAX_JOINTS] = {"j1", NULL, "j3"};

static void model_calls(const fop_robot *r, int n);

enum { N_ROBOT_FUNCTIONS = 6 };

static fop_function *function_field(fop_robot_desc *d, int i) {
    fop_function *fs[] = {&d->mass, &d->bias, &d->gravity, &d->coriolis, &d->plant,
                          &d->inverse_dynamics};
    return fs[i];
}

static double *fresh_array(int k, double lo, double hi) {
    static double arrays[5][FOP_MAX_JOINTS];
    double *v = arrays[k];
    for (int i = 0; i < FOP_MAX_JOINTS; ++i) v[i] = chance(0.7) ? unif_in(lo, hi) : any_double();
    return chance(0.2) ? NULL : v;
}

/* What fop_robot_create must refuse in the descriptor's data (functions aside). */
static int desc_data_bad(const fop_robot_desc *d) {
    if (d->abi_version != FOP_ROBOT_ABI_VERSION || d->nq != 3 || !d->name || !d->joint_names ||
        d->joint_names == bad_names || !d->content_hash || !d->casadi_version)
        return 1;
    for (int i = 0; i < 3; ++i) {
        if (d->torque_limit && !(d->torque_limit[i] > 0)) return 1;
        if (d->velocity_limit && !(d->velocity_limit[i] > 0)) return 1;
        if (d->position_lower && isnan(d->position_lower[i])) return 1;
        if (d->position_upper && isnan(d->position_upper[i])) return 1;
        if (d->home && !isfinite(d->home[i])) return 1;
    }
    return 0;
}

static void case_robot(void) {
    fop_robot_desc d = *puma_desc;
    /* fn_bad: a corruption of a function entry, certainly refused only if the (optional)
     * coriolis function was left alone or it was the only corruption. */
    int fn_bad = 0, touched_coriolis = 0, perm[N_ROBOT_FUNCTIONS];
    for (int i = 0; i < N_ROBOT_FUNCTIONS; ++i) perm[i] = i;
    const int corruptions = 1 + below(3);
    char what[96] = "corrupted descriptor:";
    for (int k = 0; k < corruptions; ++k) {
        const int kind = below(14);
        snprintf(what + strlen(what), sizeof what - strlen(what), " %d", kind);
        switch (kind) {
            case 0: d.abi_version = chance(0.5) ? any_count(0, 3) : (int)next_u64(); break;
            case 1: {
                const int nqs[] = {0, -1, 1, 2, 4, 6, 32, 33, INT_MAX, INT_MIN, 3};
                d.nq = nqs[below(11)];
                break;
            }
            case 2: d.name = NULL; break;
            case 3: d.joint_names = chance(0.5) ? NULL : bad_names; break;
            case 4: d.torque_limit = fresh_array(0, 1.0, 100.0); break;
            case 5: d.velocity_limit = fresh_array(1, 1.0, 100.0); break;
            case 6:
                if (below(2)) d.position_lower = fresh_array(2, -3.0, 0.0);
                else d.position_upper = fresh_array(3, 0.0, 3.0);
                break;
            case 7: d.home = fresh_array(4, -1.0, 1.0); break;
            case 8:
                if (below(2)) d.content_hash = NULL; else d.casadi_version = NULL;
                break;
            case 9: { /* a function without an entry point */
                const int fi = below(N_ROBOT_FUNCTIONS);
                fop_function *f = function_field(&d, fi);
                touched_coriolis |= fi == 3;
                switch (below(6)) {
                    case 0: f->eval = NULL; fn_bad |= fi != 3; break;
                    case 1: f->work = NULL; fn_bad = 1; break;
                    case 2: f->n_in = NULL; fn_bad = 1; break;
                    case 3: f->n_out = NULL; fn_bad = 1; break;
                    case 4: f->sparsity_in = NULL; fn_bad = 1; break;
                    default: f->sparsity_out = NULL; fn_bad = 1; break;
                }
                break;
            }
            case 10: { /* another function in its place */
                const int a = below(N_ROBOT_FUNCTIONS), b = below(N_ROBOT_FUNCTIONS);
                const fop_function tmp = *function_field(&d, a);
                *function_field(&d, a) = *function_field(&d, b);
                *function_field(&d, b) = tmp;
                const int pa = perm[a];
                perm[a] = perm[b];
                perm[b] = pa;
                touched_coriolis |= a == 3 || b == 3;
                break;
            }
            case 11: { /* lying counts, shapes or a failing work() */
                const int fi = below(N_ROBOT_FUNCTIONS);
                fop_function *f = function_field(&d, fi);
                touched_coriolis |= fi == 3;
                switch (below(4)) {
                    case 0: f->n_in = n_big; break;
                    case 1: f->n_out = n_big; break;
                    case 2: f->sparsity_out = chance(0.5) ? no_sparsity : sparse; break;
                    default: f->work = failing_work; break;
                }
                fn_bad = 1;
                break;
            }
            case 12: /* valid: no C(q, qd) */
                d.coriolis = (fop_function)FOP_FUNCTION_NONE;
                touched_coriolis = 1;
                break;
            default: d.name = "fuzzed"; break; /* valid */
        }
    }
    /* Swapped functions: every two of the robot's functions differ in shape. */
    for (int i = 0; i < N_ROBOT_FUNCTIONS; ++i)
        if (perm[i] != i) fn_bad = 1;
    const int expect_bad = desc_data_bad(&d) || (fn_bad && (corruptions == 1 || !touched_coriolis));
    fop_robot *r = NULL;
    const int null_out = chance(0.02), null_desc = chance(0.02);
    int s = record(E_ROBOT_CREATE, fop_robot_create(null_desc ? NULL : &d, null_out ? NULL : &r));
    if (null_out || null_desc) expect_refused(E_ROBOT_CREATE, s, "a pointer is NULL");
    if (expect_bad) expect_refused(E_ROBOT_CREATE, s, what);
    if (s != FOP_OK) {
        if (r) violation(&silent_acceptances, "fop_robot_create", "out not NULL on failure");
        if (!fop_last_error()[0]) violation(&bad_status, "fop_robot_create", "no message");
        return;
    }
    if (null_out || null_desc) return;
    const int n = fop_robot_nq(r);
    model_calls(r, n);
    /* A controller and a plant of it, one step each. */
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    if (record(E_CTL_CREATE_FOR, fop_controller_create_foptsmc_for(r, NULL, 1e-3, NULL, &c)) == FOP_OK &&
        record(E_PLANT_CREATE, fop_plant_create_for(r, &p)) == FOP_OK) {
        double q[FOP_MAX_JOINTS] = {0}, qd[FOP_MAX_JOINTS] = {0}, tau[FOP_MAX_JOINTS];
        double zero[FOP_MAX_JOINTS] = {0};
        fill(q, n, 0.5, 0.0);
        s = record(E_CTL_STEP, fop_controller_step(c, q, qd, zero, zero, zero, tau, NULL));
        if (s == FOP_OK) {
            expect_finite(E_CTL_STEP, tau, n, "tau not finite");
            s = record(E_PLANT_STEP, fop_plant_step(p, q, qd, tau, 1e-3, 1));
            if (s == FOP_OK) expect_finite(E_PLANT_STEP, q, n, "q not finite");
        }
    }
    fop_controller_destroy(c);
    fop_plant_destroy(p);
    fop_robot_destroy(r);
}

/* Model terms through a robot and the fop_model_* functions. */
static void model_calls(const fop_robot *r, int n) {
    double q[FOP_MAX_JOINTS], qd[FOP_MAX_JOINTS], out[FOP_MAX_JOINTS * FOP_MAX_JOINTS];
    const int m = n > 0 ? n : 3;
    const double p_bad = chance(0.3) ? 0.1 : 0.0;
    const int bad_q = fill(q, m, chance(0.1) ? 1e4 : 1.0, p_bad);
    const int bad_qd = fill(qd, m, chance(0.1) ? 1e4 : 1.0, p_bad);
    const int nq_null = chance(0.03), nqd_null = chance(0.03), nout_null = chance(0.03);
    const double *pq = nq_null ? NULL : q, *pqd = nqd_null ? NULL : qd;
    double *po = nout_null ? NULL : out;
    int s;
    switch (below(8)) {
        case 0:
            s = record(E_ROBOT_MASS, fop_robot_mass(r, pq, po));
            if (!r || nq_null || nout_null || bad_q) expect_refused(E_ROBOT_MASS, s, "bad input");
            if (s == FOP_OK) expect_finite(E_ROBOT_MASS, out, (long long)n * n, "M not finite");
            break;
        case 1:
            s = record(E_ROBOT_BIAS, fop_robot_bias(r, pq, pqd, po));
            if (!r || nq_null || nqd_null || nout_null || bad_q || bad_qd)
                expect_refused(E_ROBOT_BIAS, s, "bad input");
            if (s == FOP_OK) expect_finite(E_ROBOT_BIAS, out, n, "h not finite");
            break;
        case 2:
            s = record(E_ROBOT_GRAVITY, fop_robot_gravity(r, pq, po));
            if (!r || nq_null || nout_null || bad_q) expect_refused(E_ROBOT_GRAVITY, s, "bad input");
            if (s == FOP_OK) expect_finite(E_ROBOT_GRAVITY, out, n, "G not finite");
            break;
        case 3:
            s = record(E_ROBOT_CORIOLIS, fop_robot_coriolis(r, pq, pqd, po));
            if (!r || nq_null || nqd_null || nout_null || bad_q || bad_qd)
                expect_refused(E_ROBOT_CORIOLIS, s, "bad input");
            if (r && !fop_robot_desc_of(r)->coriolis.eval)
                expect_refused(E_ROBOT_CORIOLIS, s, "no coriolis function");
            if (s == FOP_OK) expect_finite(E_ROBOT_CORIOLIS, out, (long long)n * n, "C not finite");
            break;
        case 4:
            s = record(E_MODEL_MASS, fop_model_mass(pq, po));
            if (nq_null || nout_null || bad_q) expect_refused(E_MODEL_MASS, s, "bad input");
            if (s == FOP_OK) expect_finite(E_MODEL_MASS, out, 9, "M not finite");
            break;
        case 5:
            s = record(E_MODEL_CORIOLIS, fop_model_coriolis(pq, pqd, po));
            if (nq_null || nqd_null || nout_null || bad_q || bad_qd)
                expect_refused(E_MODEL_CORIOLIS, s, "bad input");
            if (s == FOP_OK) expect_finite(E_MODEL_CORIOLIS, out, 9, "C not finite");
            break;
        case 6:
            s = record(E_MODEL_GRAVITY, fop_model_gravity(pq, po));
            if (nq_null || nout_null || bad_q) expect_refused(E_MODEL_GRAVITY, s, "bad input");
            if (s == FOP_OK) expect_finite(E_MODEL_GRAVITY, out, 3, "G not finite");
            break;
        default: {
            const double t = chance(0.5) ? unif_in(-5.0, 20.0) : any_double();
            const int which = below(10);
            s = record(E_PAPER_TRAJ, fop_paper_trajectory(t, which == 0 ? NULL : q,
                                                          which == 1 ? NULL : qd,
                                                          which == 2 ? NULL : out));
            if (which <= 2 || is_bad(t)) expect_refused(E_PAPER_TRAJ, s, "bad input");
            if (s == FOP_OK) {
                expect_finite(E_PAPER_TRAJ, q, 3, "q_des not finite");
                expect_finite(E_PAPER_TRAJ, qd, 3, "qd_des not finite");
                expect_finite(E_PAPER_TRAJ, out, 3, "qdd_des not finite");
            }
            break;
        }
    }
}

static void case_model(void) {
    const fop_robot *r = below(5) == 0 ? NULL : (chance(0.5) ? failing_robot : fop_robot_puma560());
    model_calls(r, fop_robot_nq(r));
}

/* --------------------------------------------------------------------------- loop cases */

/* Continue advancing a chunked loop: after a refused negative chunk (try again), or while
 * the last chunk processed samples. */
static int chunk_more(int status, long long done) {
    return status == FOP_ERR_CONFIG ? 1 : (status == FOP_OK && done > 0);
}

static void case_loop(void) {
    const int kind = below(2);
    fop_foptsmc_params fp;
    fop_baseline_params bp;
    random_foptsmc_params(&fp);
    random_baseline_params(&bp);
    if (chance(0.5)) fop_foptsmc_params_default(&fp);
    if (chance(0.5)) fop_baseline_params_default(&bp);
    fop_frac_config frac;
    random_frac_config(&frac);
    if (chance(0.7)) {
        frac.memory = chance(0.5) ? 0 : 2 + below(100);
        frac.horizon = 0.0;
        frac.tolerance = 0.0;
    }
    const double dts[] = {1e-3, 5e-4, 2e-3, 1e-4};
    const double dt = chance(0.5) ? dts[below(4)] : unif_in(1e-4, 2e-3);
    const fop_robot *robot = random_robot();
    fop_controller *c = NULL;
    fop_plant *p = NULL;
    int s = create_controller(kind, 1, robot, &fp, &bp, dt, chance(0.5) ? &frac : NULL, &c);
    if (s != FOP_OK) return;
    if (fop_plant_create_for(random_robot(), &p) != FOP_OK) {
        fop_controller_destroy(c);
        return;
    }
    if (chance(0.3)) fop_plant_set_disturbance_scale(p, chance(0.5) ? 0.0 : unif_in(0.0, 5.0));
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    int expect_bad = 0, bad_log = 0;
    if (chance(0.85)) cfg.t_final = chance(0.1) ? 0.0 : unif_in(0.0, 5e-3);
    else {
        const double tf[] = {-1.0, NAN, INFINITY, -INFINITY, 1e300, DBL_MAX, -1e-3};
        cfg.t_final = tf[below(7)];
        expect_bad = 1;
    }
    if (chance(0.9)) cfg.substeps = 1 + below(3);
    else {
        const int sp[] = {0, -1, INT_MIN, INT_MAX, FOP_MAX_SUBSTEPS + 1};
        cfg.substeps = sp[below(5)];
        expect_bad = 1;
    }
    const double p_bad = chance(0.2) ? 0.1 : 0.0;
    expect_bad |= fill(cfg.q0, 3, chance(0.1) ? 10.0 : 0.3, p_bad);
    expect_bad |= fill(cfg.qd0, 3, chance(0.1) ? 100.0 : 0.3, p_bad);
    for (int i = 3; i < FOP_MAX_JOINTS; ++i) cfg.q0[i] = chance(0.5) ? NAN : 0.0; /* unused */
    fop_trajectory *own = NULL;
    switch (below(6)) {
        case 0: cfg.trajectory = fop_trajectory_paper(); break;
        case 1: {
            const int nq = chance(0.7) ? 3 : 1 + below(5);
            own = random_sinusoid(nq, NULL);
            cfg.trajectory = own;
            if (own && nq != 3) expect_bad = 1;
            break;
        }
        case 2: {
            const int nq = chance(0.7) ? 3 : 1 + below(5);
            own = random_samples(nq, NULL, NULL, NULL);
            cfg.trajectory = own;
            if (own && nq != 3) expect_bad = 1;
            break;
        }
        default: cfg.trajectory = NULL; break;
    }
    /* Scenario options: decimation, torque limits, noise, quantisation. */
    if (chance(0.3)) {
        const long long every[] = {1, 2, 3, 7, 0, -1, LLONG_MIN};
        cfg.log_every = every[below(7)];
        if (cfg.log_every < 1) expect_bad = 1;
    }
    static double limit[FOP_MAX_JOINTS];
    if (chance(0.4)) {
        for (int i = 0; i < FOP_MAX_JOINTS; ++i) limit[i] = unif_in(1.0, 300.0);
        if (chance(0.2)) limit[below(3)] = HUGE_VAL;
        if (chance(0.15)) {
            const double bad[] = {0.0, -1.0, NAN, -INFINITY, -0.0};
            limit[below(3)] = bad[below(5)];
            expect_bad = 1;
        }
        cfg.io.torque_limit = limit;
    }
    if (chance(0.3)) {
        double *arrays[] = {cfg.io.noise_std_q, cfg.io.noise_std_qd, cfg.io.quantum_q};
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < 3; ++i) arrays[a][i] = chance(0.5) ? 0.0 : unif_in(0.0, 1e-2);
        if (chance(0.15)) {
            const double bad[] = {-1e-3, NAN, INFINITY, -INFINITY};
            arrays[below(3)][below(3)] = bad[below(4)];
            expect_bad = 1;
        }
        cfg.io.seed = next_u64();
    }
    const long long n = fop_loop_samples(&cfg, dt);
    ++calls[E_LOOP_SAMPLES];
    ++oks[E_LOOP_SAMPLES];
    if (n < -1 || n == 0) violation(&bad_status, "fop_loop_samples", "neither -1 nor >= 1");
    if (n > 100) violation(&bad_status, "fop_loop_samples", "unexpectedly many samples");
    fop_log log;
    memset(&log, 0, sizeof log);
    static double lt[128], lq[8][128 * FOP_MAX_JOINTS];
    int use_log = chance(0.8);
    if (use_log) {
        const long long nn = n > 0 ? n : 1;
        const long long caps[] = {nn, nn, nn + 3, nn - 1, 0, -1};
        log.capacity = caps[below(6)];
        double **ptrs[] = {&log.q, &log.qd, &log.q_des, &log.qd_des, &log.e, &log.tau, &log.sigma,
                           &log.tau_command};
        if (chance(0.7)) log.t = lt;
        int any = log.t != NULL;
        for (int j = 0; j < 8; ++j)
            if (chance(0.6)) {
                *ptrs[j] = lq[j];
                any = 1;
            }
        if (any && log.capacity < n) bad_log = 1;
    }
    if (chance(0.3)) {
        /* The chunked loop: the same configuration advanced in random chunks. */
        fop_loop *l = NULL;
        s = record(E_LOOP_RUN, fop_loop_create(c, p, &cfg, &l));
        if (expect_bad) expect_refused(E_LOOP_RUN, s, "invalid chunked loop configuration");
        if (s != FOP_OK && !fop_last_error()[0]) violation(&bad_status, "fop_loop_create", "no message");
        if (s == FOP_OK) {
            long long total = 0, logged = 0, done = 0, written = 0;
            do {
                const long long chunk = chance(0.1) ? -1 - below(3) : 1 + below(40);
                fop_log clog = log;
                clog.capacity = 128;
                s = fop_loop_advance(l, chunk, use_log ? &clog : NULL, &done, &written);
                ++calls[E_LOOP_RUN];
                if (chunk < 0 && s != FOP_ERR_CONFIG)
                    violation(&silent_acceptances, "fop_loop_advance", "negative chunk accepted");
                if (s == FOP_OK) {
                    total += done;
                    logged += written;
                    if (done > chunk) violation(&bad_status, "fop_loop_advance", "chunk overrun");
                    if (use_log && clog.tau && cfg.io.torque_limit)
                        for (long long k = 0; k < written * 3; ++k)
                            if (!(fabs(clog.tau[k]) <= limit[k % 3]))
                                violation(&bad_status, "fop_loop_advance", "torque beyond limit");
                } else if (chunk >= 0) {
                    if (!fop_loop_error(l)[0]) violation(&bad_status, "fop_loop_advance", "no message");
                    break;
                }
            } while (chunk_more(s, done));
            if (s == FOP_OK && (total != fop_loop_length(l) || logged != n))
                violation(&twin_mismatch, "fop_loop_advance", "chunks inconsistent with the run");
        }
        fop_loop_destroy(l);
    }
    const int null_which = below(40);
    long long n_written = -5;
    long long *pw = chance(0.9) ? &n_written : NULL;
    s = record(E_LOOP_RUN, fop_loop_run(null_which == 0 ? NULL : c, null_which == 1 ? NULL : p,
                                        null_which == 2 ? NULL : &cfg, use_log ? &log : NULL, pw));
    if (null_which <= 2 || expect_bad || bad_log)
        expect_refused(E_LOOP_RUN, s, "invalid loop arguments");
    if (s != FOP_OK && !fop_last_error()[0]) violation(&bad_status, "fop_loop_run", "no message");
    if (pw) {
        if (n_written < 0 || (n >= 0 && n_written > n) || (s == FOP_OK && n_written != n))
            violation(&twin_mismatch, "fop_loop_run", "n_written inconsistent");
        if (use_log && n_written > 0 && n_written <= 128) {
            const int nq = 3;
            if (log.t) expect_finite(E_LOOP_RUN, log.t, n_written, "logged t not finite");
            double *cols[] = {log.q, log.qd, log.q_des, log.qd_des, log.e, log.tau, log.sigma};
            for (int j = 0; j < 7; ++j)
                if (cols[j]) expect_finite(E_LOOP_RUN, cols[j], n_written * nq, "log not finite");
        }
    }
    fop_trajectory_destroy(own);
    fop_controller_destroy(c);
    fop_plant_destroy(p);
}

/* ------------------------------------------------------------------------- param cases */

/* Every built-in law of the PUMA 560: create with a random parameter vector, set_params and
 * set_applied_torque with random inputs, a step after each; and fop_law_check of a law
 * mutated to claim the applied-torque flag with a random state size (n_state < nq must be
 * refused: the loops write nq values there). */
static void case_law(void) {
    const int count = fop_law_builtin_count();
    const fop_law_desc *law = fop_law_builtin_at(below(count));
    const int nv = fop_law_n_values(law), nq = law->nq;
    double p[FOP_MAX_LAW_VALUES + 4];
    fop_law_defaults(law, p, FOP_MAX_LAW_VALUES);
    int bad = 0;
    for (int i = 0; i < nv; ++i)
        if (chance(0.1)) {
            p[i] = chance(0.5) ? any_double() : p[i] * unif_in(0.5, 1.5);
            bad |= is_bad(p[i]);
        }
    const int n_given = chance(0.9) ? nv : any_count(0, FOP_MAX_LAW_VALUES + 4);
    fop_controller *c = NULL;
    const int null_p = chance(0.1); /* NULL: the table's defaults */
    int s = record(E_LAW_CREATE, fop_controller_create(NULL, law, null_p ? NULL : p,
                                                       n_given, 1e-4, NULL, &c));
    if (!null_p && bad && n_given == nv)
        expect_refused(E_LAW_CREATE, s, "non-finite parameter");
    if (s != FOP_OK) {
        if (c) violation(&bad_status, "fop_controller_create", "*out set on failure");
        fop_controller_create(NULL, law, NULL, 0, 1e-4, NULL, &c);
    }
    if (!c) return;
    double q[3] = {-0.2, -0.2, -0.2}, qd[3] = {0}, qs[3], qds[3], qdds[3], tau[3], sigma[3];
    for (int k = 0; k < 4; ++k) {
        const int what = below(3);
        if (what == 0) {
            double v[FOP_MAX_LAW_VALUES + 4];
            fop_controller_get_params(c, v, FOP_MAX_LAW_VALUES + 4);
            int vbad = 0;
            for (int i = 0; i < nv; ++i)
                if (chance(0.2)) {
                    v[i] = chance(0.5) ? any_double() : v[i] * unif_in(0.5, 1.5);
                    vbad |= is_bad(v[i]);
                }
            const int n = chance(0.9) ? nv : any_count(0, FOP_MAX_LAW_VALUES + 4);
            double before[FOP_MAX_LAW_VALUES], after[FOP_MAX_LAW_VALUES];
            fop_controller_get_params(c, before, FOP_MAX_LAW_VALUES);
            s = record(E_LAW_SET_PARAMS, fop_controller_set_params(c, chance(0.02) ? NULL : v, n));
            if (n != nv || vbad) expect_refused(E_LAW_SET_PARAMS, s, "bad count or value");
            fop_controller_get_params(c, after, FOP_MAX_LAW_VALUES);
            if (s != FOP_OK && memcmp(before, after, sizeof(double) * (size_t)nv) != 0)
                violation(&state_changed, "fop_controller_set_params", "refused, changed");
        } else if (what == 1) {
            double t[3];
            const int tbad = fill(t, 3, 50.0, 0.1), null_t = chance(0.05);
            s = record(E_LAW_SET_APPLIED,
                       fop_controller_set_applied_torque(c, null_t ? NULL : t));
            if (null_t || tbad) expect_refused(E_LAW_SET_APPLIED, s, "NULL or non-finite tau");
        }
        fop_paper_trajectory(k * 1e-4, qs, qds, qdds);
        s = record(E_LAW_STEP, fop_controller_step(c, q, qd, qs, qds, qdds, tau, sigma));
        if (s == FOP_OK) expect_finite(E_LAW_STEP, tau, 3, "tau");
    }
    fop_controller_destroy(c);

    fop_law_desc d = *law;
    d.flags |= FOP_LAW_APPLIED_TORQUE;
    d.n_state = below(nq + 3);
    s = record(E_LAW_CHECK, fop_law_check(&d));
    if (d.n_state < nq) expect_refused(E_LAW_CHECK, s, "applied torque with n_state < nq");
}

static void case_params(void) {
    fop_foptsmc_params fp;
    fop_baseline_params bp;
    random_foptsmc_params(&fp);
    random_baseline_params(&bp);
    const int null_p = chance(0.05);
    int s = record(E_FOPTSMC_CHECK, fop_foptsmc_params_check(null_p ? NULL : &fp));
    int fbad = null_p;
    for (const double *f = &fp.a1; f <= &fp.e_min; ++f) fbad |= is_bad(*f);
    if (fbad) expect_refused(E_FOPTSMC_CHECK, s, "NULL or non-finite field");
    if (s != FOP_OK && !fop_last_error()[0]) violation(&bad_status, "params_check", "no message");
    const int fop_ok = s == FOP_OK;

    s = record(E_BASELINE_CHECK, fop_baseline_params_check(null_p ? NULL : &bp));
    int bbad = null_p;
    for (const double *f = &bp.k1; f <= &bp.alpha; ++f) bbad |= is_bad(*f);
    if (bbad) expect_refused(E_BASELINE_CHECK, s, "NULL or non-finite field");

    const int n = chance(0.8) ? 1 + below(8) : any_count(1, 32);
    double t1 = NAN, t2 = NAN;
    const int which = below(20);
    s = record(E_PT_BOUND, fop_foptsmc_predefined_time_bound(null_p ? NULL : &fp, n,
                                                            which == 0 ? NULL : &t1,
                                                            which == 1 ? NULL : &t2));
    if (null_p || which <= 1 || n < 1 || !fop_ok)
        expect_refused(E_PT_BOUND, s, "NULL, n < 1 or invalid parameters");
    if (s == FOP_OK) {
        if (!isfinite(t1) || !isfinite(t2) || !(t1 >= 0) || !(t2 >= 0)) {
            char buf[256];
            snprintf(buf, sizeof buf, "T1 = %g, T2 = %g on FOP_OK (n = %d, a1 %g a2 %g a3 %g b1 %g "
                     "b2 %g eta %g mu %g alpha %g)", t1, t2, n, fp.a1, fp.a2, fp.a3, fp.b1,
                     fp.b2, fp.eta, fp.mu, fp.alpha);
            violation(&nonfinite_ok, "fop_foptsmc_predefined_time_bound", buf);
        }
    }
    /* Total functions: never NULL. */
    const int code = (int)next_u64();
    if (!fop_status_string(code) || !fop_last_error())
        violation(&bad_status, "fop_status_string", "NULL");
    fop_loop_config cfg;
    fop_loop_config_default(&cfg);
    cfg.t_final = any_double();
    const long long ls = fop_loop_samples(chance(0.05) ? NULL : &cfg, any_double());
    ++calls[E_LOOP_SAMPLES];
    ++oks[E_LOOP_SAMPLES];
    if (ls < -1 || ls == 0) violation(&bad_status, "fop_loop_samples", "neither -1 nor >= 1");
}

/* --------------------------------------------------------------------------------- main */

int main(int argc, char **argv) {
    seed = argc > 1 ? strtoull(argv[1], NULL, 0) : 20240601ULL;
    const long long cases = argc > 2 ? strtoll(argv[2], NULL, 0) : 10000;
    rng_state = seed;
    puma_desc = fop_robot_desc_puma560();
    failing_foptsmc = *fop_law_builtin("foptsmc");
    failing_baseline = *fop_law_builtin("baseline");
    real_law_eval = failing_foptsmc.torque.eval; /* the half the step calls last */
    real_surface_eval = failing_foptsmc.surface.eval;
    real_plant_eval = puma_desc->plant.eval;
    real_switch_eval = failing_baseline.signal.eval;
    failing_foptsmc.torque.eval = failing_law;
    failing_foptsmc.surface.eval = failing_surface;
    failing_baseline.signal.eval = failing_switch;
    failing_desc = *puma_desc;
    failing_desc.name = "puma560_failing";
    failing_desc.plant.eval = failing_plant;
    if (fop_robot_create(&failing_desc, &failing_robot) != FOP_OK) {
        fprintf(stderr, "cannot create the failing robot: %s\n", fop_last_error());
        return 2;
    }
    static const char *const group_names[] = {"frac", "controller", "plant", "trajectory",
                                              "robot", "model", "loop", "params", "law"};
    static const int group_of[18] = {0, 0, 0, 1, 1, 1, 2, 2, 3, 3, 4, 4, 5, 6, 6, 7, 8, 8};
    long long group_cases[9] = {0};
    double group_seconds[9] = {0};
    for (case_index = 0; case_index < cases; ++case_index) {
        const int g = group_of[below(18)];
        const clock_t t0 = clock();
        switch (g) {
            case 0: case_frac(); break;
            case 1: case_controller(); break;
            case 2: case_plant(); break;
            case 3: case_trajectory(); break;
            case 4: case_robot(); break;
            case 5: case_model(); break;
            case 6: case_loop(); break;
            case 7: case_params(); break;
            default: case_law(); break;
        }
        ++group_cases[g];
        group_seconds[g] += (double)(clock() - t0) / CLOCKS_PER_SEC;
    }
    fop_robot_destroy(failing_robot);

    long long total = 0, total_ok = 0, by_code[N_CODES] = {0};
    printf("fuzz_c_api: seed %llu, %lld cases\n", (unsigned long long)seed, cases);
    printf("%-36s %9s %9s  errors by code (1..10)\n", "entry point", "calls", "ok");
    for (int e = 0; e < E_COUNT; ++e) {
        printf("%-36s %9lld %9lld ", entry_names[e], calls[e], oks[e]);
        for (int k = 1; k < N_CODES; ++k) {
            printf(" %lld", errs[e][k]);
            by_code[k] += errs[e][k];
        }
        printf("\n");
        total += calls[e];
        total_ok += oks[e];
    }
    printf("cases (CPU s):");
    for (int g = 0; g < 9; ++g) printf(" %s %lld (%.2f)", group_names[g], group_cases[g], group_seconds[g]);
    printf("\n");
    printf("total calls %lld, FOP_OK %lld, errors:", total, total_ok);
    for (int k = 1; k < N_CODES; ++k) printf(" %s=%lld", fop_status_string(k), by_code[k]);
    printf("\nviolations %lld (undocumented status %lld, non-finite output on FOP_OK %lld, "
           "silent acceptances %lld, state changed by a failed step %lld, twin/consistency "
           "%lld)\n", violations, bad_status, nonfinite_ok, silent_acceptances, state_changed,
           twin_mismatch);
    printf("fuzz_c_api: %s\n", violations ? "FAIL" : "ok");
    return violations ? 1 : 0;
}
