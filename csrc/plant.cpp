// Plant of paper eq. (3)/(4) for any robot, integrated by classical fixed-step RK4 with tau
// held constant (zero-order hold).  The robot's generated plant function has one of two
// forms, told apart by its outputs (checked once by fop_robot_create):
//   (M, force)  M(q) and force = tau + s v - h (v: the robot's uncertainty terms); the
//               n x n solve here, by a square-root-free LDL^T (unrolled at compile time for
//               the common arm sizes n = 3, 6, 7, run-time n otherwise; the PUMA 560);
//   (qdd)       the forward dynamics qdd = M^-1 (tau + s v - h) generated whole (URDF
//               arms: the articulated-body algorithm of symbolic/aba.py), no solve here.
// No allocation either way.
#include "plant.hpp"

#include <cmath>
#include <cstdlib>
#include <new>

#include "status.hpp"

namespace {

// x = M^-1 b for a symmetric positive definite M (column-major, only its lower triangle is
// read; destroyed), by LDL^T without square roots: one factorisation per call and n
// divisions.  N > 0: n = N at compile time, the loops fully unrolled (n = 3 has its own
// closed form below); N = 0: n at run time.  M is positive definite exactly when every
// pivot d_j is > 0: 0 then, kNotPositive if a pivot is <= 0, kNotFinite if one is NaN or
// infinite (M or the factorisation not finite); x untouched on failure.  No allocation.
constexpr int kNotPositive = 1, kNotFinite = 2;

inline int pivot_status(double d) {
    return std::isfinite(d) ? kNotPositive : kNotFinite;
}

template <int N>
int spd_solve(int n_rt, double *__restrict m, const double *__restrict b, double *__restrict x) {
    const int n = N > 0 ? N : n_rt;
    double d_[N > 0 ? N : FOP_MAX_JOINTS], inv_d[N > 0 ? N : FOP_MAX_JOINTS];
    double v[N > 0 ? N : FOP_MAX_JOINTS];
    // m(i, j) for i > j becomes L(i, j); d_j is kept as its inverse.
    for (int j = 0; j < n; ++j) {
        double d = m[j + j * n];
        for (int k = 0; k < j; ++k) {
            v[k] = m[j + k * n] * d_[k];  // L(j, k) d_k
            d -= m[j + k * n] * v[k];
        }
        if (!(d > 0.0 && d < HUGE_VAL)) return pivot_status(d);
        d_[j] = d;
        inv_d[j] = 1.0 / d;
        for (int i = j + 1; i < n; ++i) {
            double a = m[i + j * n];
            for (int k = 0; k < j; ++k) a -= m[i + k * n] * v[k];
            m[i + j * n] = a * inv_d[j];
        }
    }
    double y[N > 0 ? N : FOP_MAX_JOINTS];
    for (int i = 0; i < n; ++i) {  // L y = b
        double a = b[i];
        for (int k = 0; k < i; ++k) a -= m[i + k * n] * y[k];
        y[i] = a;
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T x = D^-1 y
        double a = y[i] * inv_d[i];
        for (int k = i + 1; k < n; ++k) a -= m[k + i * n] * y[k];
        y[i] = a;
    }
    for (int i = 0; i < n; ++i) x[i] = y[i];
    return 0;
}

// n = 3 in closed form: positive definite by Sylvester's criterion (m00, the leading 2 x 2
// minor and det M all > 0, exact for a symmetric matrix), then x = adj(M) b / det M: one
// division, no dependent chain of pivots.  Only the lower triangle is read.
template <>
int spd_solve<3>(int, double *__restrict m, const double *__restrict b, double *__restrict x) {
    const double a = m[0], p = m[1], c = m[2], d = m[4], e = m[5], f = m[8];
    const double A00 = d * f - e * e, A01 = c * e - p * f, A02 = p * e - c * d;
    const double A11 = a * f - c * c, A12 = p * c - a * e, A22 = a * d - p * p;
    const double det = a * A00 + p * A01 + c * A02;
    if (!(a > 0.0 && A22 > 0.0 && det > 0.0 && det < HUGE_VAL))
        return std::isfinite(a) && std::isfinite(A22) && std::isfinite(det) ? kNotPositive
                                                                            : kNotFinite;
    const double inv = 1.0 / det;
    const double x0 = (A00 * b[0] + A01 * b[1] + A02 * b[2]) * inv;
    const double x1 = (A01 * b[0] + A11 * b[1] + A12 * b[2]) * inv;
    const double x2 = (A02 * b[0] + A12 * b[1] + A22 * b[2]) * inv;
    x[0] = x0;
    x[1] = x1;
    x[2] = x2;
    return 0;
}

constexpr const char *kNotFiniteMessage =
    "plant: M(q), the force or the acceleration is not finite (the state, the torque or the "
    "disturbance diverged)";

// qdd: the generated forward dynamics, or M^-1 force.  N > 0: n = N at compile time, M and
// force on the stack; N = 0: the plant's buffers.  Same arithmetic either way.
template <int N>
int acceleration(fop_plant *p, double t, const double *q, const double *qd, const double *tau,
                 double *qdd) {
    if (p->forward) {  // qdd generated whole: nothing to solve
        if (p->ws.in(&t, q, qd, tau, p->pp).out(qdd).eval(p->robot->desc->plant) != FOP_OK) {
            p->error = "plant: generated plant function failed";
            return FOP_ERR_GENERATED;
        }
        if (!fop::all_finite(qdd, N > 0 ? N : p->nq)) {
            p->error = kNotFiniteMessage;
            return FOP_ERR_NUMERIC;
        }
        return FOP_OK;
    }
    double m_stack[N > 0 ? N * N : 1], f_stack[N > 0 ? N : 1];
    double *m = N > 0 ? m_stack : p->m, *force = N > 0 ? f_stack : p->force;
    if (p->ws.in(&t, q, qd, tau, p->pp).out(m, force).eval(p->robot->desc->plant) != FOP_OK) {
        p->error = "plant: generated plant function failed";
        return FOP_ERR_GENERATED;
    }
    if (const int s = spd_solve<N>(p->nq, m, force, qdd)) {
        p->error = s == kNotFinite ? kNotFiniteMessage
                                   : "plant: the inertia matrix is not positive definite";
        return FOP_ERR_NUMERIC;
    }
    return FOP_OK;
}

}  // namespace

namespace fop {

namespace {

// One RK4 step.  N > 0: n = N known at compile time and the stages on the stack (the
// compiler unrolls and keeps them in registers); N = 0: n = p->nq, stages in the plant's
// buffers.  Same arithmetic either way.
template <int N>
int rk4(fop_plant *p, double t, double *q, double *qd, const double *tau, double h) {
    const int n = N > 0 ? N : p->nq;
    double stack[N > 0 ? 12 * N : 1];
    double *base = N > 0 ? stack : p->stages;
    double *k1q = base, *k1v = base + n, *k2q = base + 2 * n, *k2v = base + 3 * n,
           *k3q = base + 4 * n, *k3v = base + 5 * n, *k4q = base + 6 * n, *k4v = base + 7 * n,
           *qs = base + 8 * n, *vs = base + 9 * n, *q_new = base + 10 * n,
           *qd_new = base + 11 * n;
    int s;
    for (int i = 0; i < n; ++i) k1q[i] = qd[i];
    if ((s = acceleration<N>(p, t, q, qd, tau, k1v)) != FOP_OK) return s;
    for (int i = 0; i < n; ++i) {
        qs[i] = q[i] + 0.5 * h * k1q[i];
        vs[i] = qd[i] + 0.5 * h * k1v[i];
        k2q[i] = vs[i];
    }
    if ((s = acceleration<N>(p, t + 0.5 * h, qs, vs, tau, k2v)) != FOP_OK) return s;
    for (int i = 0; i < n; ++i) {
        qs[i] = q[i] + 0.5 * h * k2q[i];
        vs[i] = qd[i] + 0.5 * h * k2v[i];
        k3q[i] = vs[i];
    }
    if ((s = acceleration<N>(p, t + 0.5 * h, qs, vs, tau, k3v)) != FOP_OK) return s;
    for (int i = 0; i < n; ++i) {
        qs[i] = q[i] + h * k3q[i];
        vs[i] = qd[i] + h * k3v[i];
        k4q[i] = vs[i];
    }
    if ((s = acceleration<N>(p, t + h, qs, vs, tau, k4v)) != FOP_OK) return s;
    for (int i = 0; i < n; ++i) {
        q_new[i] = q[i] + h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd_new[i] = qd[i] + h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
    if (!all_finite(q_new, n) || !all_finite(qd_new, n)) {
        p->error = "plant: the integrated state is not finite (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    for (int i = 0; i < n; ++i) {
        q[i] = q_new[i];
        qd[i] = qd_new[i];
    }
    return FOP_OK;
}

}  // namespace

int plant_rk4(fop_plant *p, double t, double *q, double *qd, const double *tau, double h) {
    switch (p->nq) {
        case 3: return rk4<3>(p, t, q, qd, tau, h);
        case 6: return rk4<6>(p, t, q, qd, tau, h);
        case 7: return rk4<7>(p, t, q, qd, tau, h);
        default: return rk4<0>(p, t, q, qd, tau, h);
    }
}

int plant_terms(fop_plant *p, double t, const double *q, const double *qd, const double *tau,
                double *m, double *force) {
    if (p->forward)  // the generated forward dynamics: force receives qdd, m is untouched
        return p->ws.in(&t, q, qd, tau, p->pp).out(force).eval(p->robot->desc->plant);
    return p->ws.in(&t, q, qd, tau, p->pp).out(m, force).eval(p->robot->desc->plant);
}

bool plant_solve(fop_plant *p, const double *m, const double *force, double *qdd,
                 double *work) {
    if (p->forward) {  // force already is qdd (plant_terms): nothing is solved
        for (int i = 0; i < p->nq; ++i) qdd[i] = force[i];
        return all_finite(qdd, p->nq);
    }
    // n = 3 reads M only; the LDL^T sizes factorise a copy in work (n^2 doubles).
    if (p->nq == 3) return spd_solve<3>(3, const_cast<double *>(m), force, qdd) == 0;
    for (int i = 0; i < p->nq * p->nq; ++i) work[i] = m[i];
    switch (p->nq) {
        case 6: return spd_solve<6>(6, work, force, qdd) == 0;
        case 7: return spd_solve<7>(7, work, force, qdd) == 0;
        default: return spd_solve<0>(p->nq, work, force, qdd) == 0;
    }
}

int plant_acceleration(fop_plant *p, double t, const double *q, const double *qd,
                       const double *tau, double *qdd) {
    switch (p->nq) {
        case 3: return acceleration<3>(p, t, q, qd, tau, qdd);
        case 6: return acceleration<6>(p, t, q, qd, tau, qdd);
        case 7: return acceleration<7>(p, t, q, qd, tau, qdd);
        default: return acceleration<0>(p, t, q, qd, tau, qdd);
    }
}

}  // namespace fop

extern "C" {

int fop_plant_create_for(const fop_robot *robot, fop_plant **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_plant_create: out is NULL");
    *out = nullptr;
    robot = fop::robot_or_default(robot);
    void *mem = std::calloc(1, sizeof(fop_plant));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the plant");
    fop_plant *p = new (mem) fop_plant();
    p->robot = robot;
    p->nq = robot->nq;
    p->forward = robot->desc->plant.n_out() == 1;  // (qdd) rather than (M, force)
    p->pp[FOPGEN_PLANT_P_DISTURBANCE_SCALE] = 1.0;
    const size_t n = static_cast<size_t>(p->nq);
    // M, force, 8 RK4 stages, 2 stage states, 2 new states.
    p->block = static_cast<double *>(std::calloc(n * n + 13 * n, sizeof(double)));
    int status = p->block ? p->ws.init(robot->sizes)
                          : fop::fail(FOP_ERR_NOMEM, "cannot allocate the plant's buffers");
    if (status != FOP_OK) {
        fop_plant_destroy(p);
        return status;
    }
    p->m = p->block;
    p->force = p->m + n * n;
    p->stages = p->force + n;
    *out = p;
    return FOP_OK;
}

int fop_plant_create(fop_plant **out) { return fop_plant_create_for(nullptr, out); }

static int check_state(fop_plant *p, const double *q, const double *qd, const double *tau) {
    if (!q || !qd || !tau) {
        p->error = "plant: q, qd or tau is NULL";
        return FOP_ERR_NULL;
    }
    if (!fop::all_finite(q, p->nq) || !fop::all_finite(qd, p->nq) ||
        !fop::all_finite(tau, p->nq)) {
        p->error = "plant: q, qd or tau contains NaN or Inf";
        return FOP_ERR_NONFINITE;
    }
    return FOP_OK;
}

int fop_plant_step(fop_plant *p, double *q, double *qd, const double *tau, double dt,
                   int substeps) {
    if (!p) return FOP_ERR_NULL;
    int s = check_state(p, q, qd, tau);
    if (s != FOP_OK) return s;
    if (!std::isfinite(dt) || !(dt > 0.0)) {
        p->error = "plant: dt must be positive and finite";
        return FOP_ERR_DT;
    }
    if (substeps < 1 || substeps > FOP_MAX_SUBSTEPS) {
        p->error = "plant: substeps must lie in [1, FOP_MAX_SUBSTEPS]";
        return FOP_ERR_CONFIG;
    }
    // Integrate a copy so that a failure leaves the caller's state untouched.
    double qs[FOP_MAX_JOINTS], vs[FOP_MAX_JOINTS];
    for (int i = 0; i < p->nq; ++i) {
        qs[i] = q[i];
        vs[i] = qd[i];
    }
    const double h = dt / substeps;
    for (int k = 0; k < substeps; ++k)
        if ((s = fop::plant_rk4(p, p->t + k * h, qs, vs, tau, h)) != FOP_OK) return s;
    for (int i = 0; i < p->nq; ++i) {
        q[i] = qs[i];
        qd[i] = vs[i];
    }
    p->t += dt;
    p->error = "";
    return FOP_OK;
}

int fop_plant_acceleration(fop_plant *p, const double *q, const double *qd, const double *tau,
                           double *qdd) {
    if (!p) return FOP_ERR_NULL;
    int s = check_state(p, q, qd, tau);
    if (s != FOP_OK) return s;
    if (!qdd) {
        p->error = "plant: qdd is NULL";
        return FOP_ERR_NULL;
    }
    s = fop::plant_acceleration(p, p->t, q, qd, tau, qdd);
    if (s == FOP_OK && !fop::all_finite(qdd, p->nq)) {
        p->error = "plant: the acceleration is not finite (inputs too large?)";
        return FOP_ERR_NUMERIC;
    }
    if (s == FOP_OK) p->error = "";
    return s;
}

void fop_plant_set_time(fop_plant *p, double t) {
    if (p && std::isfinite(t)) p->t = t;
}

double fop_plant_time(const fop_plant *p) { return p ? p->t : 0.0; }

int fop_plant_set_disturbance_scale(fop_plant *p, double scale) {
    if (!p) return FOP_ERR_NULL;
    if (!std::isfinite(scale)) {
        p->error = "plant: the disturbance scale must be finite";
        return FOP_ERR_NONFINITE;
    }
    p->pp[FOPGEN_PLANT_P_DISTURBANCE_SCALE] = scale;
    return FOP_OK;
}

const fop_robot *fop_plant_robot(const fop_plant *p) { return p ? p->robot : nullptr; }

void fop_plant_destroy(fop_plant *p) {
    if (!p) return;
    std::free(p->block);
    p->~fop_plant();
    std::free(p);
}

const char *fop_plant_error(const fop_plant *p) { return p ? p->error : "NULL plant"; }

}  // extern "C"
