/*
 * foptsmc.h -- public C API of the foptsmc library.
 *
 * Predefined-time fractional-order terminal sliding mode control (FoPtSMC) of an n-joint
 * serial arm, after Ahmed et al., "Predefined-time fractional-order terminal SMC for robot
 * dynamics".  The model and the law are generated from symbolic/ (CasADi); this library
 * wraps them with the fractional-derivative engine, controller state, plant integration
 * and a fixed-rate closed loop.
 *
 * Robots: a robot is a value, a descriptor of its generated functions (fop_robot_desc),
 * checked once by fop_robot_create into an immutable fop_robot that any number of
 * controllers and plants share read-only.  The PUMA 560 of the paper (AKB 1986, first three
 * joints) is built in (fop_robot_puma560()) and is the robot of every function that does
 * not take one; the shipped UR5 and Panda are built in too (fop_robot_ur5(),
 * fop_robot_panda(), with every built-in law: fop_law_builtin_for); other arms come from
 * `foptsmc codegen --urdf` (a generated C file with a fop_robot_desc_<name>() function).
 *
 * Real-time contract: every *_create function allocates all the memory the object will
 * ever use; *_step, *_reset and fop_loop_run never allocate, lock, print or do I/O.
 * Errors come back as fop_status codes; a readable message is available from
 * fop_last_error() (creation and validation, per thread) or from the object's *_error()
 * function (steps).  A failed step leaves the object's state exactly as it was.
 *
 * Arrays: vectors are double[nq]; nq x nq matrices are double[nq * nq], column-major;
 * logs are row-major [samples][nq].  nq = fop_robot_nq(robot), 1 <= nq <= FOP_MAX_JOINTS.
 *
 * The block between the "cffi" markers is plain C that Python's cffi parses directly:
 * no preprocessor directives inside it.
 */
#ifndef FOPTSMC_H
#define FOPTSMC_H

#include <stddef.h>

/* Version of this header, the same as the library's fop_version() and the Python package's
 * (pyproject.toml is the one source: CMake reads it there and refuses to configure when
 * these lines disagree).  ABI policy (docs/packaging.md): while the major version is 0 a
 * minor release may change the ABI, and the shared library's SONAME is
 * libfoptsmc.so.0.<minor>; patch releases keep it. */
#define FOPTSMC_VERSION_MAJOR 0
#define FOPTSMC_VERSION_MINOR 1
#define FOPTSMC_VERSION_PATCH 0
#define FOPTSMC_VERSION_STRING "0.1.0"
/* One integer for #if comparisons: FOPTSMC_VERSION_NUMBER >= FOPTSMC_VERSION_AT(0, 2, 0). */
#define FOPTSMC_VERSION_AT(major, minor, patch) ((major) * 10000 + (minor) * 100 + (patch))
#define FOPTSMC_VERSION_NUMBER \
    FOPTSMC_VERSION_AT(FOPTSMC_VERSION_MAJOR, FOPTSMC_VERSION_MINOR, FOPTSMC_VERSION_PATCH)

/* FOP_API marks the public C API: the library is compiled with hidden visibility, so that
 * only these fop_* functions leave libfoptsmc.so or any shared object that embeds
 * libfoptsmc.a (generated fopgen_*, C++ internals and Eigen stay inside).  A program that
 * uses the library needs nothing: FOP_API is empty or the default visibility there. */
#if defined(_WIN32) && defined(FOPTSMC_SHARED_BUILD)
#define FOP_API __declspec(dllexport)
#elif defined(_WIN32) && defined(FOPTSMC_SHARED)
#define FOP_API __declspec(dllimport)
#elif defined(__GNUC__) || defined(__clang__)
#define FOP_API __attribute__((visibility("default")))
#else
#define FOP_API
#endif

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
    FOP_ERR_CONFIG = 9,      /* an invalid configuration (method, memory, channels, ...) */
    FOP_ERR_ROBOT = 10       /* a robot descriptor is invalid, or objects of different robots */
} fop_status;

/* Largest number of joints. */
enum { FOP_MAX_JOINTS = 32 };
/* Largest number of RK4 substeps per controller period (plant, loops). */
enum { FOP_MAX_SUBSTEPS = 10000 };
/* Deepest nesting of trajectories (fop_trajectory_create_smooth_start), the innermost
 * task included. */
enum { FOP_TRAJECTORY_MAX_DEPTH = 16 };
/* Versions of the fop_robot_desc and fop_law_desc layouts; a generated descriptor records
 * the one it was made for, and fop_robot_create / fop_controller_create refuse any other.
 * (The numbers are symbolic/descriptor.py's and symbolic/law_descriptor.py's; the library
 * checks at compile time that they match the generated code's fopgen_abi.h.) */
enum { FOP_ROBOT_ABI_VERSION = 4, FOP_LAW_ABI_VERSION = 2 };
/* Largest parameter vector of a law (values, per-joint rows counting nq each). */
enum { FOP_MAX_LAW_VALUES = 512 };

/* Library version, e.g. "0.1.0". */
FOP_API const char *fop_version(void);
/* CasADi version that produced the generated code, e.g. "3.8.2". */
FOP_API const char *fop_generated_casadi_version(void);
/* Short fixed description of a status code. */
FOP_API const char *fop_status_string(int status);
/* Detailed message of the last failed create/validate call in this thread ("" if none). */
FOP_API const char *fop_last_error(void);

/* ---------------------------------------------------------------------------------------
 * Robots.  A generated CasADi function, as the code generator emits it (casadi_real =
 * double, casadi_int = long long); FOP_FUNCTION(fn) below fills one from its symbols.
 */
typedef struct fop_function {
    const char *name;
    int (*eval)(const double **arg, double **res, long long *iw, double *w, int mem);
    int (*work)(long long *sz_arg, long long *sz_res, long long *sz_iw, long long *sz_w);
    long long (*n_in)(void);
    long long (*n_out)(void);
    const long long *(*sparsity_in)(long long i);
    const long long *(*sparsity_out)(long long i);
} fop_function;

/* Everything the runtime needs of one arm (nothing of any control law: laws have their own
 * descriptors, fop_law_desc): generated by symbolic/codegen.py, immutable.
 * Functions (n = nq; inputs -> outputs, all dense):
 *   mass            q -> M (n x n)               bias     q, qd -> h = C qd + G
 *   gravity         q -> G                       coriolis q, qd -> C (n x n), eval may be NULL
 *   plant           t, q, qd, tau, p[plant_np] -> M, force  (M qdd = force, eq. 3),
 *                   or -> qdd  (the forward dynamics generated whole; told by n_out)
 *   inverse_dynamics q, qd, a -> M(q) a + h(q, qd)  (URDF: one Newton-Euler pass)
 * Limits and home may be NULL (not given by the source). */
typedef struct fop_robot_desc {
    int abi_version;                 /* FOP_ROBOT_ABI_VERSION */
    int nq;
    const char *name;
    const char *const *joint_names;  /* nq names */
    const double *torque_limit;      /* nq values (N m), or NULL */
    const double *position_lower;    /* nq values (rad), or NULL */
    const double *position_upper;
    const double *velocity_limit;    /* nq values (rad/s), or NULL */
    const double *home;              /* nq values: a pose inside the limits, or NULL */
    const char *content_hash;        /* hash of everything that determined the code */
    const char *casadi_version;      /* CasADi that generated it */
    fop_function mass, bias, gravity, coriolis, plant, inverse_dynamics;
} fop_robot_desc;

/* ---------------------------------------------------------------------------------------
 * Control laws.  A law (symbolic/laws/<name>.py, or a user's file: docs/contributing-laws.md)
 * is generated for one robot into a descriptor: its parameter table, fractional channels,
 * state and functions.  Its parameter vector holds the table's rows in order, a row taking
 * `size` values (1, or nq for a per-joint row) from `offset`.
 *
 * Row flags: the range (lower, upper) is open at both ends unless FOP_PARAM_LO_CLOSED /
 * FOP_PARAM_HI_CLOSED; +-HUGE_VAL: no bound.  FOP_PARAM_ORDER: the row is the order alpha
 * of the law's fractional-derivative engine (fixed at create).  greater_than >= 0: each
 * value must exceed that row's (elementwise; a scalar row broadcast).  FOP_PARAM_PLAIN_ZERO:
 * while every value of every such row is 0 the controller runs the law's torque_plain
 * stage instead of torque (the same result without those options' arithmetic; chosen at
 * create and at each accepted parameter change).
 */
enum { FOP_PARAM_LO_CLOSED = 1, FOP_PARAM_HI_CLOSED = 2, FOP_PARAM_PER_JOINT = 4,
       FOP_PARAM_ORDER = 8, FOP_PARAM_PLAIN_ZERO = 16 };
/* Law flags: the law reads D^(1+alpha) (else the engine does not compute it). */
enum { FOP_LAW_USES_D1ALPHA = 1 };
/* Law flags: the first nq state values are the law's previous torque; the loops overwrite
 * them with the torque actually applied (after their limits), see
 * fop_controller_set_applied_torque. */
enum { FOP_LAW_APPLIED_TORQUE = 2 };

typedef struct fop_law_param {
    const char *name;
    int size;              /* 1, or nq (FOP_PARAM_PER_JOINT) */
    int offset;            /* index of its first value in the parameter vector */
    double default_value;  /* of every value of the row */
    double lower, upper;
    int flags;             /* FOP_PARAM_* */
    int greater_than;      /* row index, or -1 */
    const char *unit;      /* "" if none */
    const char *doc;       /* one line */
} fop_law_param;

/* Functions (n = nq; all dense; the inputs are the same for every law):
 *   signal   q, qd, q_des, qd_des, qdd_des, x, p -> u (channels)       (NULL: no channels)
 *   surface  q, qd, q_des, qd_des, qdd_des, D^a u, D^(1+a) u, x, p, dt -> sigma, aux
 *            (optional first stage; NULL: none)
 *   torque   q, qd, q_des, qd_des, qdd_des, D^a u, D^(1+a) u, x, p, dt, sigma, aux
 *            -> tau, sigma, x_next
 * x: the law state (n_state values); with a surface stage, the torque gets its sigma and aux
 * (and its sigma output is not used); without, it gets zeros. */
typedef struct fop_law_desc {
    int abi_version;           /* FOP_LAW_ABI_VERSION */
    int nq;
    const char *name;
    const char *title;
    const char *robot_hash;    /* content_hash of the robot it was generated for */
    const char *content_hash;
    const char *casadi_version;
    int n_rows;
    const fop_law_param *rows;
    int n_values;              /* length of the parameter vector */
    int channels;              /* fractional channels (0: none) */
    int order_row;             /* row of the engine's order alpha, -1 without channels */
    int flags;                 /* FOP_LAW_* */
    int n_state;               /* state values */
    double state_init;         /* initial value of each */
    const char *state_doc;     /* what the state is, for messages */
    int n_aux;                 /* values passed from surface to torque */
    fop_function signal, surface, torque;
    fop_function torque_plain; /* optional (FOP_FUNCTION_NONE): see FOP_PARAM_PLAIN_ZERO */
} fop_law_desc;

/* The built-in laws of the PUMA 560 ("foptsmc", "baseline", ...), NULL for another name. */
FOP_API const fop_law_desc *fop_law_builtin(const char *name);
/* Number of built-in laws, and the i-th (NULL out of range). */
FOP_API int fop_law_builtin_count(void);
FOP_API const fop_law_desc *fop_law_builtin_at(int i);
/* Check a law descriptor on its own (ABI, sizes, table, functions); FOP_OK or FOP_ERR_ROBOT
 * with fop_last_error() naming the problem.  Controllers check it at create. */
FOP_API int fop_law_check(const fop_law_desc *law);
/* Introspection (NULL law or row out of range: 0 / NULL / NaN). */
FOP_API const char *fop_law_name(const fop_law_desc *law);
FOP_API int fop_law_n_params(const fop_law_desc *law);
FOP_API int fop_law_n_values(const fop_law_desc *law);
FOP_API int fop_law_param_index(const fop_law_desc *law, const char *name);  /* -1 if none */
FOP_API const char *fop_law_param_name(const fop_law_desc *law, int row);
FOP_API int fop_law_param_size(const fop_law_desc *law, int row);
FOP_API double fop_law_param_default(const fop_law_desc *law, int row);
FOP_API int fop_law_param_bounds(const fop_law_desc *law, int row, double *lower, double *upper,
                         int *flags);
FOP_API const char *fop_law_param_unit(const fop_law_desc *law, int row);
FOP_API const char *fop_law_param_doc(const fop_law_desc *law, int row);
/* The defaults as a vector (out: n_values doubles). */
FOP_API int fop_law_defaults(const fop_law_desc *law, double *out, int n_out);
/* Validate a parameter vector against the table: FOP_OK, or FOP_ERR_SIZE (n != n_values),
 * FOP_ERR_NONFINITE / FOP_ERR_PARAM with fop_last_error() naming the row (and joint). */
FOP_API int fop_law_params_check(const fop_law_desc *law, const double *p, int n);

typedef struct fop_robot fop_robot;

/* Check a descriptor (ABI version, nq, every function's inputs and outputs: counts, sizes,
 * dense) and create the immutable robot that controllers and plants share; it keeps `desc`
 * (which must outlive it).  FOP_ERR_ROBOT with fop_last_error() naming the problem. */
FOP_API int fop_robot_create(const fop_robot_desc *desc, fop_robot **out);
FOP_API void fop_robot_destroy(fop_robot *r);
/* The built-in PUMA 560 (paper, AKB), valid for the life of the program; never NULL. */
FOP_API const fop_robot *fop_robot_puma560(void);
/* The descriptor of the built-in PUMA 560 (for fop_robot_create or inspection). */
FOP_API const fop_robot_desc *fop_robot_desc_puma560(void);
/* The built-in Universal Robots UR5 (6 joints) and Franka Emika Panda (7 joints, no
 * fingers): generated from the URDFs the Python package ships (foptsmc/robots/), compiled
 * into the library with every built-in law, valid for the life of the program.  NULL only
 * from a library configured with -DFOPTSMC_BUILTIN_ARMS=OFF (fop_last_error() says so). */
FOP_API const fop_robot *fop_robot_ur5(void);
FOP_API const fop_robot *fop_robot_panda(void);
/* Their descriptors (NULL as above). */
FOP_API const fop_robot_desc *fop_robot_desc_ur5(void);
FOP_API const fop_robot_desc *fop_robot_desc_panda(void);
/* A built-in robot by name: "puma560", "ur5", "panda"; NULL (fop_last_error() naming the
 * built-in ones) for another name, NULL, or an arm left out of the build. */
FOP_API const fop_robot *fop_robot_builtin(const char *name);
/* The built-in law `name` generated for `robot`: for the PUMA 560 fop_law_builtin(name); for
 * the built-in UR5 and Panda (fop_robot_ur5(), fop_robot_panda(), or a robot created from
 * their descriptors) their own.  NULL for another robot (a URDF arm of your own: generate
 * the law with it), an unknown name or a NULL argument. */
FOP_API const fop_law_desc *fop_law_builtin_for(const fop_robot *robot, const char *name);
FOP_API int fop_robot_nq(const fop_robot *r);
FOP_API const char *fop_robot_name(const fop_robot *r);
FOP_API const fop_robot_desc *fop_robot_desc_of(const fop_robot *r);
/* Model terms through the generated code (for analysis: these allocate scratch memory;
 * controller and plant steps do not).  m: nq * nq column-major; h, g: nq. */
FOP_API int fop_robot_mass(const fop_robot *r, const double *q, double *m);
FOP_API int fop_robot_bias(const fop_robot *r, const double *q, const double *qd, double *h);
FOP_API int fop_robot_gravity(const fop_robot *r, const double *q, double *g);
/* FOP_ERR_CONFIG if the robot has no generated C(q, qd) (URDF robots provide h only). */
FOP_API int fop_robot_coriolis(const fop_robot *r, const double *q, const double *qd, double *c);

/* ---------------------------------------------------------------------------------------
 * Desired trajectories: q_d(t), qd_d(t), qdd_d(t) for nq joints.
 */
typedef struct fop_trajectory fop_trajectory;

/* The paper's x_d(t) (Section 4), 3 joints, built in; never NULL. */
FOP_API const fop_trajectory *fop_trajectory_paper(void);
/* q_d,i(t) = center_i + amplitude_i sin(omega_i t + phase_i) (generated; exact derivatives).
 * Arrays of nq; phase may be NULL (zeros).  omega in rad/s. */
FOP_API int fop_trajectory_create_sinusoid(int nq, const double *center,
                                           const double *amplitude,
                                           const double *omega, const double *phase,
                                           fop_trajectory **out);
/* Samples on a uniform grid t_k = t0 + k h, k = 0..n-1 (n >= 2), row-major [n][nq]; all
 * three arrays are required (foptsmc.Trajectory.from_samples computes missing derivatives)
 * and copied.  A time within 1e-9 h of a grid point gets that sample; between samples:
 * cubic Hermite of q (from q, qd) and of qd (from qd, qdd),
 * linear qdd; more than 1e-9 h before t0 / after the last sample: the first / last pose
 * held at rest (qd = qdd = 0). */
FOP_API int fop_trajectory_create_samples(int nq, long long n, double t0, double h,
                                          const double *q, const double *qd, const double *qdd,
                                          fop_trajectory **out);
/* A start that does not slam: the reference leaves the arm's state (q0, qd0; qd0 NULL: at
 * rest) and blends into `task` over `duration` s (> 0):
 *   q_ref(t) = (1 - s) (q0 + qd0 t) + s q_task(t),  s = 10 x^3 - 15 x^4 + 6 x^5,
 *   x = t / duration clipped to [0, 1]  (generated: symbolic/trajectories.py),
 * continuous to the acceleration, so e(0) = 0 and edot(0) = 0 for a loop that starts at
 * (q0, qd0); from `duration` on it is `task` exactly.  Copies q0, qd0; keeps `task`, which
 * must outlive it.  nq is task's.  Smooth starts nest (a smooth start into a smooth start)
 * at most FOP_TRAJECTORY_MAX_DEPTH trajectories deep, counting the innermost task: a deeper
 * one is refused here with FOP_ERR_CONFIG, so the evaluation's recursion (one level per
 * smooth start) and its stack are bounded (docs/embedding.md, "Stack"). */
FOP_API int fop_trajectory_create_smooth_start(const fop_trajectory *task, const double *q0,
                                               const double *qd0, double duration,
                                               fop_trajectory **out);
FOP_API void fop_trajectory_destroy(fop_trajectory *tr);
FOP_API int fop_trajectory_nq(const fop_trajectory *tr);
/* Never allocates; FOP_ERR_NONFINITE for a non-finite t or result. */
FOP_API int fop_trajectory_eval(const fop_trajectory *tr, double t, double *q_des, double *qd_des,
                                double *qdd_des);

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

/* Defaults: SOE, M0 = 8 (kFracDefaultWindow), horizon 3600 s, tolerance 1e-10 (see
 * fractional.hpp). */
FOP_API void fop_frac_config_default(fop_frac_config *cfg);

typedef struct fop_frac fop_frac;

/* alpha in (0, 1), dt > 0, 1 <= channels <= 64.  cfg may be NULL (defaults). */
FOP_API int fop_frac_create(double alpha, double dt, int channels, const fop_frac_config *cfg,
                            fop_frac **out);
/* Feed one sample x[channels]; write D^alpha and/or D^(1+alpha) at it (either may be NULL). */
FOP_API int fop_frac_step(fop_frac *f, const double *x, double *d_alpha, double *d_1alpha);
/* Feed n samples x[n][channels] (row-major) in one call; outputs [n][channels] (either may
 * be NULL).  Stops at the first invalid sample and returns its status (the samples before
 * it are consumed; *n_done, if given, receives how many). */
FOP_API int fop_frac_run(fop_frac *f, const double *x, long long n, double *d_alpha, double *d_1alpha,
                         long long *n_done);
FOP_API void fop_frac_reset(fop_frac *f);
FOP_API void fop_frac_destroy(fop_frac *f);
/* Samples consumed since create/reset. */
FOP_API long long fop_frac_samples(const fop_frac *f);
/* Number of exponential terms K (0 for GL) and of exact-window taps. */
FOP_API int fop_frac_terms(const fop_frac *f);
FOP_API int fop_frac_window(const fop_frac *f);
/* 1 once samples x dt exceeds the SOE design horizon (cfg horizon, default 3600 s): the
 * tail nodes were designed for runs up to the horizon, so past it the accuracy is no longer
 * the designed tolerance (the engine keeps running; call fop_frac_reset to start over).
 * 0 before that, always 0 for GL (no horizon), and 0 for NULL. */
FOP_API int fop_frac_past_horizon(const fop_frac *f);
FOP_API const char *fop_frac_error(const fop_frac *f);

/* ---------------------------------------------------------------------------------------
 * FoPtSMC parameters (paper Table 1 and the bound rho = phi1 + phi2 |x| + phi3 |xd|^2).
 * Valid ranges (paper, Section 5): a1, a2, a3, b1, b2 > 0; 0 < eta, mu, alpha < 1;
 * phi1, phi2, phi3 >= 0; e_min >= 0 (0: the paper's rule |e|^(-eta/2) = 0 at e = 0).
 * Boundary layers (beyond the paper; 0, the default, is the paper's law bit for bit):
 * boundary_layer = phi > 0 replaces sign(sigma) in rho sign(sigma) by sat(sigma / phi);
 * error_layer = eps > 0 replaces sign(e), the input of the fractional terms, by sat(e / eps).
 * Inside a layer the error converges to a band of the layer's order, not to 0 (the
 * predefined-time argument needs sign()); see symbolic/foptsmc_law.py.
 */
typedef struct fop_foptsmc_params {
    double a1, a2, a3, b1, b2;
    double eta, mu, alpha;
    double phi1, phi2, phi3;
    double e_min;
    double boundary_layer, error_layer;
} fop_foptsmc_params;

FOP_API void fop_foptsmc_params_default(fop_foptsmc_params *p);
/* Predefined-time bounds of eq. (20) (T1, sliding phase) and (28) (T2, reaching phase) for
 * n joints (generated from symbolic/foptsmc_law.py). */
FOP_API int fop_foptsmc_predefined_time_bound(const fop_foptsmc_params *p, int n, double *t1,
                                              double *t2);
/* FOP_OK, or FOP_ERR_PARAM / FOP_ERR_NONFINITE with fop_last_error() naming the field. */
FOP_API int fop_foptsmc_params_check(const fop_foptsmc_params *p);

/* ---------------------------------------------------------------------------------------
 * Comparison controller: a restatement of the paper's ref. 31 (adaptive fractional-order
 * nonsingular fast terminal SMC, docs/background.md), not the original.
 * Valid ranges: k1, k2, kappa1 > 0; 1 < g2 < 2; g1 > g2; kappa0, rho_a >= 0; 0 < alpha < 1.
 */
typedef struct fop_baseline_params {
    double k1, k2, g1, g2;
    double kappa0, kappa1, rho_a;
    double alpha;
} fop_baseline_params;

FOP_API void fop_baseline_params_default(fop_baseline_params *p);
FOP_API int fop_baseline_params_check(const fop_baseline_params *p);

/* ---------------------------------------------------------------------------------------
 * Controller: call step once per sample period dt (the fractional memory assumes it).
 * A controller uses its robot read-only; the robot must outlive it.
 */
typedef struct fop_controller fop_controller;

typedef enum fop_controller_kind { FOP_CONTROLLER_FOPTSMC = 0, FOP_CONTROLLER_BASELINE = 1,
                                   FOP_CONTROLLER_OTHER = 2 } fop_controller_kind;

/* The generic controller: `law` generated for `robot` (NULL robot: the PUMA 560; the law's
 * robot_hash must be the robot's content_hash, else FOP_ERR_ROBOT naming both), parameter
 * vector p of n_params values (NULL: the table's defaults; checked against the table), dt
 * and the fractional configuration (NULL: defaults; unused by a law without channels).
 * Allocates everything the controller will use; the law descriptor must outlive it. */
FOP_API int fop_controller_create(const fop_robot *robot, const fop_law_desc *law, const double *p,
                          int n_params, double dt, const fop_frac_config *frac,
                          fop_controller **out);
/* Replace the whole parameter vector between steps: checked against the table first; a
 * refused call changes nothing.  Never allocates.  The fractional memory and the law state
 * (e.g. the baseline's adaptive gain) are kept: the next step continues the run with the new
 * gains.  The engine's order (the FOP_PARAM_ORDER row) cannot change (the engine's design
 * depends on it): a different value is refused with FOP_ERR_PARAM (create a new controller). */
FOP_API int fop_controller_set_params(fop_controller *c, const double *p, int n_params);
/* One row by name: count = 1 (broadcast to a per-joint row) or the row's size; the same
 * checks and guarantees as fop_controller_set_params (cross-row constraints included). */
FOP_API int fop_controller_set_param(fop_controller *c, const char *name, const double *values,
                             int count);
/* Copy the parameter vector out (n >= fop_law_n_values, else FOP_ERR_SIZE). */
FOP_API int fop_controller_get_params(const fop_controller *c, double *p, int n);
FOP_API const fop_law_desc *fop_controller_law(const fop_controller *c);
/* The law state (n values, n >= the law's n_state; FOP_ERR_SIZE otherwise). */
FOP_API int fop_controller_state(const fop_controller *c, double *x, int n);
/* Tell the controller the torque the actuators applied for its last step (nq values, e.g.
 * its command after torque limits).  For a law with FOP_LAW_APPLIED_TORQUE (time-delay
 * estimation) this replaces the previous torque in its state; for other laws it does
 * nothing.  Never allocates; FOP_ERR_NULL / FOP_ERR_NONFINITE change nothing.  The closed
 * loops call it at every sample whose command was clipped. */
FOP_API int fop_controller_set_applied_torque(fop_controller *c, const double *tau);

/* The compatible API: the typed structs of the two original laws (the same rows as their
 * tables, in order).  For the built-in PUMA 560.  p and frac may be NULL (defaults). */
FOP_API int fop_controller_create_foptsmc(const fop_foptsmc_params *p, double dt,
                                  const fop_frac_config *frac, fop_controller **out);
FOP_API int fop_controller_create_baseline(const fop_baseline_params *p, double dt,
                                   const fop_frac_config *frac, fop_controller **out);
/* For a robot with a built-in law of that name (the PUMA 560, UR5, Panda; NULL: the PUMA 560); for
 * another robot FOP_ERR_ROBOT: use fop_controller_create with the law generated for it. */
FOP_API int fop_controller_create_foptsmc_for(const fop_robot *robot, const fop_foptsmc_params *p,
                                      double dt, const fop_frac_config *frac,
                                      fop_controller **out);
FOP_API int fop_controller_create_baseline_for(const fop_robot *robot, const fop_baseline_params *p,
                                       double dt, const fop_frac_config *frac,
                                       fop_controller **out);
/* FOP_CONTROLLER_FOPTSMC / _BASELINE for the laws of those names, _OTHER for any other. */
FOP_API int fop_controller_kind_of(const fop_controller *c);
FOP_API const fop_robot *fop_controller_robot(const fop_controller *c);
/* All arrays hold nq values; tau is required, sigma may be NULL and must not overlap tau
 * (FOP_ERR_CONFIG).  sigma receives the controller's sliding variable: sigma of eq. (6) for
 * FoPtSMC, s for the baseline. */
FOP_API int fop_controller_step(fop_controller *c, const double *q, const double *qd,
                                const double *q_des, const double *qd_des, const double *qdd_des,
                                double *tau, double *sigma);
/* fop_controller_step with q_des, qd_des, qdd_des = traj at time t (fop_trajectory_eval),
 * evaluated inside the call: one C call per sample for a controller following its own
 * trajectory.  FOP_ERR_ROBOT if traj's joint count is not the controller's; trajectory
 * errors leave the controller's state unchanged, like every failed step. */
FOP_API int fop_controller_step_traj(fop_controller *c, const fop_trajectory *traj, double t,
                                     const double *q, const double *qd, double *tau,
                                     double *sigma);
FOP_API void fop_controller_reset(fop_controller *c);
FOP_API void fop_controller_destroy(fop_controller *c);
FOP_API double fop_controller_dt(const fop_controller *c);
FOP_API const char *fop_controller_error(const fop_controller *c);

/* The paper's desired trajectory (Section 4) and its derivatives at time t (3 joints). */
FOP_API int fop_paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des);

/* ---------------------------------------------------------------------------------------
 * Plant: M qdd + h = tau + s v (paper eq. 3; v: the robot's generated uncertainty, for the
 * PUMA 560 Section 4's v_d + v_u; s: the disturbance scale, 1 by default), integrated with
 * fixed-step RK4, tau held constant over the step (zero-order hold).  The plant keeps a
 * clock t (0 at create) that each step advances by dt, for time-varying terms.
 */
typedef struct fop_plant fop_plant;

/* For the built-in PUMA 560. */
FOP_API int fop_plant_create(fop_plant **out);
/* For any robot (NULL: the PUMA 560). */
FOP_API int fop_plant_create_for(const fop_robot *robot, fop_plant **out);
/* Advance (q, qd) in place by dt, in `substeps` RK4 steps of dt/substeps. */
FOP_API int fop_plant_step(fop_plant *p, double *q, double *qd, const double *tau, double dt,
                           int substeps);
/* qdd = M^-1 (tau + s v - h) at one state, at the plant's clock. */
FOP_API int fop_plant_acceleration(fop_plant *p, const double *q, const double *qd,
                                   const double *tau, double *qdd);
FOP_API void fop_plant_set_time(fop_plant *p, double t);
FOP_API double fop_plant_time(const fop_plant *p);
/* Scale of the robot's uncertainty terms (finite; 0 switches them off). */
FOP_API int fop_plant_set_disturbance_scale(fop_plant *p, double scale);
FOP_API const fop_robot *fop_plant_robot(const fop_plant *p);
FOP_API void fop_plant_destroy(fop_plant *p);
FOP_API const char *fop_plant_error(const fop_plant *p);

/* ---------------------------------------------------------------------------------------
 * How the controller meets the arm in the closed loops (fop_loop_*, fop_rt_run): limits on
 * the torque it commands and noise on what it measures.  All zero (fop_loop_config_default,
 * fop_rt_config_default): the paper's loop, exact measurements and unlimited torque.
 *
 * Torque limits: the plant receives clip(tau_i, -L_i, L_i) (HUGE_VAL: joint i unlimited);
 * joint i counts as saturated at a sample when |tau_i| > L_i.
 * Measurements: the controller sees q_i + s_q,i z and qd_i + s_qd,i z' (z, z' standard
 * normal), then q rounded to the encoder resolution Q_i (Q_i floor(q_i / Q_i + 1/2)); the
 * plant's state stays exact.  Noise: while any s is nonzero, every sample draws 2 nq normals
 * in the order z_1..z_nq (for q), z'_1..z'_nq (for qd), each by Box-Muller from two
 * uniforms u = ((x >> 11) + 1) 2^-53 of splitmix64 seeded with `seed`
 * (z = sqrt(-2 ln u1) cos(2 pi u2)): bit-reproducible, and restated by the Python reference.
 */
typedef struct fop_loop_io {
    const double *torque_limit;          /* nq limits L_i > 0 (N m), or NULL: unlimited */
    double noise_std_q[FOP_MAX_JOINTS];  /* s_q,i >= 0 (rad) */
    double noise_std_qd[FOP_MAX_JOINTS]; /* s_qd,i >= 0 (rad/s) */
    double quantum_q[FOP_MAX_JOINTS];    /* Q_i = 0 (no quantisation) or >= 1e-12 rad */
    unsigned long long seed;
} fop_loop_io;

/* ---------------------------------------------------------------------------------------
 * Closed loop: controller at 1/dt with zero-order hold on a desired trajectory, plant by
 * RK4.  Sample k (t_k = k dt, k = 0..n_steps) logs the state, the desired values, the error
 * and the torque applied over [t_k, t_k + dt).  n_steps = round(t_final / dt); every
 * log_every-th sample is logged (k = 0, log_every, 2 log_every, ...).
 * Every log pointer is optional (NULL: not logged); each non-NULL one must hold
 * `capacity` samples (t: capacity doubles; the others: nq * capacity, row-major).
 */
typedef struct fop_loop_config {
    double t_final;
    int substeps;                       /* RK4 substeps per controller period (>= 1) */
    double q0[FOP_MAX_JOINTS];          /* first nq entries used */
    double qd0[FOP_MAX_JOINTS];
    const fop_trajectory *trajectory;   /* NULL: the paper's (3-joint robots only) */
    long long log_every;                /* >= 1 (default 1: every sample) */
    fop_loop_io io;                     /* default: all off */
} fop_loop_config;

/* The guarantee monitor (optional, fop_log.monitor): per joint, over every processed
 * sample (logged or not), what the predefined-time argument needs and what a real arm must
 * respect.  Initialise with fop_monitor_init; the loop only accumulates into it (a run
 * advanced in chunks keeps accumulating when the same monitor is passed each time).
 * "Held" (decided by the caller): every joint's sigma reached its layer by t_sigma and its
 * error stayed inside band for t >= t_band.  Costs a few comparisons per joint and sample. */
typedef struct fop_monitor {
    double t_band;       /* in: the band is checked for t >= t_band (T1 + T2), s */
    double t_sigma;      /* in: sigma should reach its layer by this time, s */
    double sigma_layer;  /* in: |sigma_i| <= sigma_layer counts as reached */
    double band;         /* in: |e_i| < band required for t >= t_band, rad */
    long long samples;   /* out: samples seen */
    double sigma_reached_at[FOP_MAX_JOINTS]; /* first t with |sigma_i| <= layer; -1: never */
    double max_abs_e_after[FOP_MAX_JOINTS];  /* max |e_i| over t >= t_band; -1: none seen */
    double max_abs_e[FOP_MAX_JOINTS];        /* max |e_i| over the run */
    double abs_e0[FOP_MAX_JOINTS];           /* |e_i| at the first sample */
    double peak_speed[FOP_MAX_JOINTS];       /* max |qd_i| */
    double q_min[FOP_MAX_JOINTS], q_max[FOP_MAX_JOINTS];
    int reached;         /* out: joints whose sigma has reached its layer */
} fop_monitor;
FOP_API void fop_monitor_init(fop_monitor *m, double t_band, double t_sigma, double sigma_layer,
                      double band);

typedef struct fop_log {
    long long capacity;
    double *t, *q, *qd, *q_des, *qd_des, *e, *tau, *sigma;
    double *tau_command;  /* the controller's command (tau is what the plant received) */
    /* Out: for each joint, the samples (all processed ones, logged or not) at which its
     * command exceeded its torque limit. */
    long long saturated[FOP_MAX_JOINTS];
    /* Optional (NULL: none): the guarantee monitor, updated at every processed sample. */
    fop_monitor *monitor;
} fop_log;

/* The paper's: 10 s, 1 substep, x(0) = (-0.2, -0.2, -0.2) rad, xd(0) = 0, its trajectory,
 * every sample logged, no torque limit, exact measurements. */
FOP_API void fop_loop_config_default(fop_loop_config *cfg);
/* Number of samples a run of cfg at controller period dt logs (all n_steps + 1 of them for
 * log_every = 1), or -1 if t_final, dt or log_every is invalid. */
FOP_API long long fop_loop_samples(const fop_loop_config *cfg, double dt);
/* Number of samples the run has (n_steps + 1, whatever log_every), or -1. */
FOP_API long long fop_loop_steps(const fop_loop_config *cfg, double dt);
/* Resets the controller (a fresh run from t = 0 with zero fractional history) and the
 * plant's clock, then runs; controller, plant and trajectory must have the same nq (they
 * may be different robots of that size: a plant that differs from the controller's model
 * is how model error is studied).
 * *n_written receives the number of samples logged (also on error: the log is valid up to
 * there).  On error the message is in fop_last_error(). */
FOP_API int fop_loop_run(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, fop_log *log,
                         long long *n_written);

/* The same run advanced in chunks, for long runs in bounded memory: create resets the
 * controller and the plant's clock and sets the state to cfg's q0, qd0 (it copies cfg and
 * the torque limits; c, p and the trajectory must outlive the loop); each advance processes
 * the next samples of the run, logs those due (k % log_every == 0) from log index 0 and
 * adds to nothing else; a run advanced in chunks gives the same samples, bit for bit, as
 * fop_loop_run.  Only create allocates.  Do not step c or p yourself between advances. */
typedef struct fop_loop fop_loop;
FOP_API int fop_loop_create(fop_controller *c, fop_plant *p, const fop_loop_config *cfg,
                            fop_loop **out);
/* Process up to max_samples samples (fewer at the end of the run; 0 once it is done).
 * log may be NULL; its capacity must hold the samples due in the chunk (at most
 * ceil(max_samples / log_every)).  *n_done (optional): samples processed; *n_written:
 * samples due for logging (counted also when log is NULL); log->saturated: counts over the
 * processed samples.  A refused call (max_samples < 0: FOP_ERR_CONFIG; a log too small for
 * the chunk: FOP_ERR_SIZE) processes nothing and leaves the loop usable; a failure inside
 * the run (a non-finite state or torque) stops the loop for good (every later call returns
 * FOP_ERR_CONFIG).  Message in fop_loop_error(). */
FOP_API int fop_loop_advance(fop_loop *l, long long max_samples, fop_log *log, long long *n_done,
                             long long *n_written);
/* Samples processed so far, and samples the run has in all. */
FOP_API long long fop_loop_position(const fop_loop *l);
FOP_API long long fop_loop_length(const fop_loop *l);
/* State at the next sample to process (t = position x dt), or at the last sample once the
 * run is done; q and qd hold nq values (either may be NULL). */
FOP_API int fop_loop_state(const fop_loop *l, double *t, double *q, double *qd);
/* 1 once a failure inside the run has stopped the loop (0 otherwise, and for NULL). */
FOP_API int fop_loop_failed(const fop_loop *l);
FOP_API void fop_loop_destroy(fop_loop *l);
FOP_API const char *fop_loop_error(const fop_loop *l);

/* ---------------------------------------------------------------------------------------
 * External plants: the same loops (fop_loop_run, fop_loop_create/advance: torque limits,
 * noise, quantisation, decimated logs, chunks) against a plant this library did not write,
 * e.g. MuJoCo (libfoptsmc_mujoco, which the Python package builds on first use).  The loop
 * calls reset(ctx, q0, qd0) once at the start of a run, then, for each sample k but the
 * last, advance(ctx, t_k, dt, tau, q, qd): tau (nq values) applied over [t_k, t_k + dt),
 * q and qd (nq values each) receive the state at t_k + dt.  A nonzero status stops the run
 * with error(ctx) as the message.  advance runs inside the loop: it must not allocate,
 * lock, print or do I/O.  cfg->substeps must be 1 (the plant has its own stepping).
 * The struct is copied; ctx must outlive the run or loop.
 */
typedef struct fop_plant_ops {
    void *ctx;
    int nq;
    int (*reset)(void *ctx, const double *q0, const double *qd0);
    int (*advance)(void *ctx, double t, double dt, const double *tau, double *q, double *qd);
    const char *(*error)(void *ctx);
} fop_plant_ops;
FOP_API int fop_loop_run_ops(fop_controller *c, const fop_plant_ops *plant, const fop_loop_config *cfg,
                     fop_log *log, long long *n_written);
FOP_API int fop_loop_create_ops(fop_controller *c, const fop_plant_ops *plant,
                        const fop_loop_config *cfg, fop_loop **out);

/* ---------------------------------------------------------------------------------------
 * Model (generated code) of the built-in PUMA 560: M(q), C(q, qd), G(q) (3 joints).
 */
FOP_API int fop_model_mass(const double *q, double *m);
FOP_API int fop_model_coriolis(const double *q, const double *qd, double *c);
FOP_API int fop_model_gravity(const double *q, double *g);

/* ---------------------------------------------------------------------------------------
 * Timing (benchmarks; not for use inside a control loop).
 */

/* Compiler, flags, Eigen version and build type this library was built with. */
FOP_API const char *fop_build_info(void);
/* Median cost (ns) of one clock_gettime(CLOCK_MONOTONIC) pair, over n calls (capped at 10^7;
 * -1 if the buffer cannot be allocated). */
FOP_API double fop_bench_timer_overhead(long long n);
/* Closed loop on cfg's trajectory for n cycles from cfg's initial state, through the loop
 * core of fop_loop_run (cfg->io: torque limits, noise, quantisation), timing every
 * controller step and every plant step (RK4, cfg->substeps) separately with
 * CLOCK_MONOTONIC; ctl_ns and plant_ns receive n values each (either may be NULL). */
FOP_API int fop_bench_loop(fop_controller *c, fop_plant *p, const fop_loop_config *cfg, long long n,
                           long long *ctl_ns, long long *plant_ns);
/* Where a step's time goes: the closed loop of fop_bench_loop is run for n cycles and
 * recorded (allocates), then each part is replayed alone, `passes` times, over blocks of
 * 1024 recorded cycles (10 times each), timed in groups of 16 cycles; out[FOP_BENCH_PARTS]
 * receives each part's median over all groups of the group's time / 16 (ns per cycle):
 *   switch      the law's generated signal (sign(e) for FoPtSMC, sign(s) for the baseline;
 *               0 for a law without fractional channels)
 *   engine      the fractional engine, evaluate + commit (the law's channels; 0 without)
 *   law         the law's generated surface and torque stages
 *   controller  the whole fop_controller_step (checks, copies included)
 *   plant_terms the generated plant function (M, force), 4 evaluations (one RK4 step)
 *   plant_solve the n x n solve M qdd = force, 4 solves (one RK4 step; for n other than
 *               3 the copy of M that the in-place LDL^T factorises is included)
 *   plant_step  one whole plant step (RK4, 4 evaluations and 4 solves)
 * n in [16, 10^7], passes in [1, 1000], cfg->substeps must be 1. */
enum {
    FOP_BENCH_SWITCH = 0, FOP_BENCH_ENGINE = 1, FOP_BENCH_LAW = 2, FOP_BENCH_CONTROLLER = 3,
    FOP_BENCH_PLANT_TERMS = 4, FOP_BENCH_PLANT_SOLVE = 5, FOP_BENCH_PLANT_STEP = 6,
    FOP_BENCH_PARTS = 7
};
FOP_API int fop_bench_breakdown(fop_controller *c, fop_plant *p, const fop_loop_config *cfg,
                                long long n, int passes, double *out);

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
    double q0[FOP_MAX_JOINTS];          /* initial state, first nq entries used */
    double qd0[FOP_MAX_JOINTS];
    const fop_trajectory *trajectory;   /* NULL: the paper's (3-joint robots only) */
    fop_loop_io io;                     /* torque limits, measurement noise; default off */
} fop_rt_config;

typedef struct fop_rt_result {
    long long cycles_run;
    long long missed_deadlines;  /* cycles whose work ended after the next deadline */
    int fifo_active;             /* SCHED_FIFO was granted */
    int mlock_active;            /* mlockall succeeded */
    char note[256];              /* what was requested and what the system granted */
    long long saturated[FOP_MAX_JOINTS];  /* cycles at which joint i's command was clipped */
} fop_rt_result;

/* 10 kHz, 1e5 cycles, SCHED_FIFO 80 and mlockall requested, the paper's x(0) and x_d. */
FOP_API void fop_rt_config_default(fop_rt_config *cfg);
/* wake_ns[k]: wake-up latency of cycle k (actual wake-up minus its deadline);
 * compute_ns[k]: controller + plant time of cycle k.  Both hold cfg->cycles values and may
 * be NULL.  The controller is reset first; the plant starts at cfg's q0, qd0. */
FOP_API int fop_rt_run(fop_controller *c, fop_plant *p, const fop_rt_config *cfg, fop_rt_result *out,
                       long long *wake_ns, long long *compute_ns);

/* --- cffi-end --- */

/* Fill a fop_function from the symbols CasADi generates for function `fn`. */
#define FOP_FUNCTION(fn) \
    { #fn, fn, fn##_work, fn##_n_in, fn##_n_out, fn##_sparsity_in, fn##_sparsity_out }
/* An absent optional function (e.g. coriolis of a URDF robot). */
#define FOP_FUNCTION_NONE { 0, 0, 0, 0, 0, 0, 0 }

#ifdef __cplusplus
}
#endif

#endif /* FOPTSMC_H */
