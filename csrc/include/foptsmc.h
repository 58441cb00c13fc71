/*
 * foptsmc.h -- public C API of the foptsmc library.
 *
 * Predefined-time fractional-order terminal sliding mode control (FoPtSMC) of the PUMA 560
 * three-joint arm, after Ahmed et al., "Predefined-time fractional-order terminal SMC for
 * robot dynamics".  The model and the law are generated from symbolic/ (CasADi) into
 * generated/; this library wraps them with the fractional-derivative engine, controller
 * state, plant integration and a fixed-rate closed loop.
 *
 * Real-time contract: every *_create function allocates all the memory the object will
 * ever use; *_step, *_reset and fop_loop_run never allocate, lock, print or do I/O.
 * Errors come back as fop_status codes; a readable message is available from
 * fop_last_error() (creation and validation, per thread) or from the object's *_error()
 * function (steps).  A failed step leaves the object's state exactly as it was.
 *
 * Arrays: vectors are double[3] (joints 1..3); 3x3 matrices are double[9], column-major.
 *
 * The block between the "cffi" markers is plain C that Python's cffi parses directly:
 * no preprocessor directives inside it.
 */
#ifndef FOPTSMC_H
#define FOPTSMC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* --- cffi-begin --- */

/* Status codes returned by every fallible call. */
typedef enum fop_status {
    FOP_OK = 0,
    FOP_ERR_NULL = 1,        /* a required pointer argument is NULL */
    FOP_ERR_NONFINITE = 2,   /* an input contains NaN or Inf */
    FOP_ERR_PARAM = 3,       /* a parameter is outside its valid range */
    FOP_ERR_DT = 4,          /* time step not positive and finite, or inconsistent */
    FOP_ERR_NOMEM = 5,       /* allocation failed (only at create) */
    FOP_ERR_SIZE = 6,        /* a caller-provided buffer is too small */
    FOP_ERR_NUMERIC = 7,     /* a computed value is not finite, or M is not positive definite */
    FOP_ERR_GENERATED = 8,   /* the generated code returned an error */
    FOP_ERR_CONFIG = 9       /* an invalid configuration (method, memory, channels, ...) */
} fop_status;

/* Library version, e.g. "0.1.0". */
const char *fop_version(void);
/* CasADi version that produced the generated code, e.g. "3.8.2". */
const char *fop_generated_casadi_version(void);
/* Short fixed description of a status code. */
const char *fop_status_string(int status);
/* Detailed message of the last failed create/validate call in this thread ("" if none). */
const char *fop_last_error(void);

/* ---------------------------------------------------------------------------------------
 * Fractional-derivative engine: D^alpha and D^(1+alpha) of a multichannel sampled signal,
 * Riemann-Liouville with lower terminal 0 (zero history before the first sample), both
 * orders from one history: D^(1+alpha) x_n = (y_n - y_(n-1)) / dt with y = D^alpha x.
 */
typedef enum fop_frac_method {
    FOP_FRAC_SOE = 0,  /* full memory: exact window + sum of exponentials (default) */
    FOP_FRAC_GL = 1    /* Gruenwald-Letnikov truncated to a ring buffer of `memory` taps */
} fop_frac_method;

typedef struct fop_frac_config {
    int method;        /* fop_frac_method */
    int memory;        /* GL: taps L (>= 1). SOE: exact window M0 (>= 2). 0: default */
    double horizon;    /* SOE: longest run (s) the nodes are designed for. 0: default */
    double tolerance;  /* SOE: target relative accuracy of the kernel. 0: default */
} fop_frac_config;

/* Defaults: SOE, M0 = 64, horizon 3600 s, tolerance 1e-10 (see docs in fractional.hpp). */
void fop_frac_config_default(fop_frac_config *cfg);

typedef struct fop_frac fop_frac;

/* alpha in (0, 1), dt > 0, 1 <= channels <= 64.  cfg may be NULL (defaults). */
int fop_frac_create(double alpha, double dt, int channels, const fop_frac_config *cfg,
                    fop_frac **out);
/* Feed one sample x[channels]; write D^alpha and/or D^(1+alpha) at it (either may be NULL). */
int fop_frac_step(fop_frac *f, const double *x, double *d_alpha, double *d_1alpha);
/* Feed n samples x[n][channels] (row-major) in one call; outputs [n][channels] (either may
 * be NULL).  Stops at the first invalid sample and returns its status (the samples before
 * it are consumed; *n_done, if given, receives how many). */
int fop_frac_run(fop_frac *f, const double *x, long long n, double *d_alpha, double *d_1alpha,
                 long long *n_done);
void fop_frac_reset(fop_frac *f);
void fop_frac_destroy(fop_frac *f);
/* Samples consumed since create/reset. */
long long fop_frac_samples(const fop_frac *f);
/* Number of exponential terms K (0 for GL) and of exact-window taps. */
int fop_frac_terms(const fop_frac *f);
int fop_frac_window(const fop_frac *f);
const char *fop_frac_error(const fop_frac *f);

/* ---------------------------------------------------------------------------------------
 * FoPtSMC parameters (paper Table 1 and the bound rho = phi1 + phi2 |x| + phi3 |xd|^2).
 * Valid ranges (paper, Section 5): a1, a2, a3, b1, b2 > 0; 0 < eta, mu, alpha < 1;
 * phi1, phi2, phi3 >= 0; e_min >= 0 (0: the paper's rule |e|^(-eta/2) = 0 at e = 0).
 */
typedef struct fop_foptsmc_params {
    double a1, a2, a3, b1, b2;
    double eta, mu, alpha;
    double phi1, phi2, phi3;
    double e_min;
} fop_foptsmc_params;

void fop_foptsmc_params_default(fop_foptsmc_params *p);
/* Predefined-time bounds of eq. (20) (T1, sliding phase) and (28) (T2, reaching phase) for
 * n joints (generated from symbolic/foptsmc_law.py). */
int fop_foptsmc_predefined_time_bound(const fop_foptsmc_params *p, int n, double *t1,
                                      double *t2);
/* FOP_OK, or FOP_ERR_PARAM / FOP_ERR_NONFINITE with fop_last_error() naming the field. */
int fop_foptsmc_params_check(const fop_foptsmc_params *p);

/* ---------------------------------------------------------------------------------------
 * Comparison controller: a restatement of the paper's ref. 31 (adaptive fractional-order
 * nonsingular fast terminal SMC, shared/reference/baseline-controller.md), not the original.
 * Valid ranges: k1, k2, kappa1 > 0; 1 < g2 < 2; g1 > g2; kappa0, rho_a >= 0; 0 < alpha < 1.
 */
typedef struct fop_baseline_params {
    double k1, k2, g1, g2;
    double kappa0, kappa1, rho_a;
    double alpha;
} fop_baseline_params;

void fop_baseline_params_default(fop_baseline_params *p);
int fop_baseline_params_check(const fop_baseline_params *p);

/* ---------------------------------------------------------------------------------------
 * Controller: call step once per sample period dt (the fractional memory assumes it).
 */
typedef struct fop_controller fop_controller;

typedef enum fop_controller_kind { FOP_CONTROLLER_FOPTSMC = 0, FOP_CONTROLLER_BASELINE = 1 }
    fop_controller_kind;

/* frac may be NULL (default engine). */
int fop_controller_create_foptsmc(const fop_foptsmc_params *p, double dt,
                                  const fop_frac_config *frac, fop_controller **out);
int fop_controller_create_baseline(const fop_baseline_params *p, double dt,
                                   const fop_frac_config *frac, fop_controller **out);
int fop_controller_kind_of(const fop_controller *c);
/* tau[3] is required; sigma[3] may be NULL.  sigma receives the controller's sliding
 * variable: sigma of eq. (6) for FoPtSMC, s for the baseline. */
int fop_controller_step(fop_controller *c, const double *q, const double *qd,
                        const double *q_des, const double *qd_des, const double *qdd_des,
                        double *tau, double *sigma);
void fop_controller_reset(fop_controller *c);
void fop_controller_destroy(fop_controller *c);
double fop_controller_dt(const fop_controller *c);
const char *fop_controller_error(const fop_controller *c);

/* The paper's desired trajectory (Section 4) and its derivatives at time t. */
int fop_paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des);

/* ---------------------------------------------------------------------------------------
 * Plant: M qdd + C qd + G = tau + v_d + v_u (paper eq. 3, Section 4 uncertainty), integrated
 * with fixed-step RK4, tau held constant over the step (zero-order hold).
 */
typedef struct fop_plant fop_plant;

int fop_plant_create(fop_plant **out);
/* Advance (q, qd) in place by dt, in `substeps` RK4 steps of dt/substeps. */
int fop_plant_step(fop_plant *p, double *q, double *qd, const double *tau, double dt,
                   int substeps);
/* qdd = M^-1 (tau + v_d + v_u - C qd - G) at one state. */
int fop_plant_acceleration(fop_plant *p, const double *q, const double *qd,
                           const double *tau, double *qdd);
void fop_plant_destroy(fop_plant *p);
const char *fop_plant_error(const fop_plant *p);

/* ---------------------------------------------------------------------------------------
 * Closed loop: controller at 1/dt with zero-order hold on the paper's trajectory, plant by
 * RK4.  Sample k (t_k = k dt, k = 0..n_steps) logs the state, the desired values, the error
 * and the torque applied over [t_k, t_k + dt).  n_steps = round(t_final / dt).
 * Every log pointer is optional (NULL: not logged); each non-NULL one must hold
 * `capacity` samples (t: capacity doubles; the others: 3 * capacity, row-major).
 */
typedef struct fop_loop_config {
    double t_final;
    int substeps;      /* RK4 substeps per controller period (>= 1) */
    double q0[3];
    double qd0[3];
} fop_loop_config;

typedef struct fop_log {
    long long capacity;
    double *t, *q, *qd, *q_des, *qd_des, *e, *tau, *sigma;
} fop_log;

void fop_loop_config_default(fop_loop_config *cfg);
/* Number of samples a run of cfg at controller period dt produces (n_steps + 1), or -1. */
long long fop_loop_samples(const fop_loop_config *cfg, double dt);
/* Resets the controller (a fresh run from t = 0 with zero fractional history), then runs;
 * *n_written receives the number of samples logged (also on error: the log is valid up to
 * there).  On error the message is in fop_last_error(). */
int fop_loop_run(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, fop_log *log,
                 long long *n_written);

/* ---------------------------------------------------------------------------------------
 * Model (generated code): PUMA 560 M(q), C(q, qd), G(q).
 */
int fop_model_mass(const double *q, double *m);
int fop_model_coriolis(const double *q, const double *qd, double *c);
int fop_model_gravity(const double *q, double *g);

/* ---------------------------------------------------------------------------------------
 * Timing (benchmarks; not for use inside a control loop).
 */

/* Compiler, flags, Eigen version and build type this library was built with. */
const char *fop_build_info(void);
/* Median cost (ns) of one clock_gettime(CLOCK_MONOTONIC) pair, over n calls. */
double fop_bench_timer_overhead(long long n);
/* Closed loop on the paper's trajectory for n cycles from cfg's initial state, timing every
 * controller step and every plant step (RK4, cfg->substeps) separately with
 * CLOCK_MONOTONIC; ctl_ns and plant_ns receive n values each (either may be NULL). */
int fop_bench_loop(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, long long n,
                   long long *ctl_ns, long long *plant_ns);

/* ---------------------------------------------------------------------------------------
 * Wall-clock real-time loop: the controller against the simulated plant at a fixed period,
 * woken by clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) on absolute deadlines.
 */
typedef struct fop_rt_config {
    double period;        /* s, e.g. 1e-4 for 10 kHz */
    long long cycles;     /* number of periods to run */
    int use_fifo;         /* try SCHED_FIFO (priority fifo_priority) */
    int fifo_priority;    /* 1..99 */
    int use_mlockall;     /* try mlockall(MCL_CURRENT | MCL_FUTURE) */
    int substeps;         /* plant RK4 substeps per period */
} fop_rt_config;

typedef struct fop_rt_result {
    long long cycles_run;
    long long missed_deadlines;  /* cycles whose work ended after the next deadline */
    int fifo_active;             /* SCHED_FIFO was granted */
    int mlock_active;            /* mlockall succeeded */
    char note[256];              /* what was requested and what the system granted */
} fop_rt_result;

void fop_rt_config_default(fop_rt_config *cfg);
/* wake_ns[k]: wake-up latency of cycle k (actual wake-up minus its deadline);
 * compute_ns[k]: controller + plant time of cycle k.  Both hold cfg->cycles values and may
 * be NULL.  The controller is reset first; the plant starts at the paper's x(0). */
int fop_rt_run(fop_controller *c, fop_plant *p, const fop_rt_config *cfg, fop_rt_result *out,
               long long *wake_ns, long long *compute_ns);

/* --- cffi-end --- */

#ifdef __cplusplus
}
#endif

#endif /* FOPTSMC_H */
