#include "trajectory.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include "fopgen.h"
#include "status.hpp"

namespace fop {

namespace {

int paper(double t, double *q, double *qd, double *qdd) {
    // Sized at compile time from the generated work sizes: no allocation.
    const casadi_real *arg[fopgen_paper_trajectory_SZ_ARG + 1] = {&t};
    casadi_real *res[fopgen_paper_trajectory_SZ_RES + 1] = {q, qd, qdd};
    casadi_int iw[fopgen_paper_trajectory_SZ_IW + 1];
    casadi_real w[fopgen_paper_trajectory_SZ_W + 1];
    return fopgen_paper_trajectory(arg, res, iw, w, 0) == 0 ? FOP_OK : FOP_ERR_GENERATED;
}

int sinusoid(const fop_trajectory *tr, double t, double *q, double *qd, double *qdd) {
    const int n = tr->nq;
    const double *c = tr->data, *a = c + n, *om = a + n, *ph = om + n;
    casadi_int iw[fopgen_sinusoid_SZ_IW + 1];
    casadi_real w[fopgen_sinusoid_SZ_W + 1];
    for (int i = 0; i < n; ++i) {
        const casadi_real *arg[fopgen_sinusoid_SZ_ARG + 1] = {&t, c + i, a + i, om + i, ph + i};
        casadi_real *res[fopgen_sinusoid_SZ_RES + 1] = {q + i, qd + i, qdd + i};
        if (fopgen_sinusoid(arg, res, iw, w, 0) != 0) return FOP_ERR_GENERATED;
    }
    return FOP_OK;
}

// Cubic Hermite on [0, 1]: p(s) from values y0, y1 and slopes m0, m1 (already times h).
inline double hermite(double s, double y0, double m0, double y1, double m1) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * y1 +
           (s3 - s2) * m1;
}

int samples(const fop_trajectory *tr, double t, double *q, double *qd, double *qdd) {
    const int n = tr->nq;
    const double *Q = tr->data, *QD = Q + tr->n * n, *QDD = QD + tr->n * n;
    const double x = (t - tr->t0) / tr->h;
    long long k;
    double s;
    if (x < -1e-9 || x > static_cast<double>(tr->n - 1) + 1e-9) {
        // Outside the samples: the nearest end pose held, at rest (consistent derivatives).
        const long long end = x < 0 ? 0 : (tr->n - 1) * n;
        for (int i = 0; i < n; ++i) {
            q[i] = Q[end + i];
            qd[i] = 0.0;
            qdd[i] = 0.0;
        }
        return FOP_OK;
    }
    if (!(x > 0)) {
        k = 0;
        s = 0;
    } else if (x >= static_cast<double>(tr->n - 1)) {
        k = tr->n - 2;
        s = 1;
    } else {
        // Within 1e-9 periods of a grid point is that grid point: k dt / h need not be an
        // exact integer in floating point, and the loop's samples must get the table's.
        const double nearest = std::nearbyint(x);
        if (std::fabs(x - nearest) < 1e-9) {
            k = static_cast<long long>(nearest);
            s = 0;
        } else {
            k = static_cast<long long>(std::floor(x));
            s = x - static_cast<double>(k);
        }
        if (k > tr->n - 2) {
            k = tr->n - 2;
            s = 1;
        }
    }
    const long long a = k * n, b = (k + 1) * n;
    const double h = tr->h;
    for (int i = 0; i < n; ++i) {
        if (s == 0) {  // on a grid point: the sample itself
            q[i] = Q[a + i];
            qd[i] = QD[a + i];
            qdd[i] = QDD[a + i];
        } else if (s == 1) {
            q[i] = Q[b + i];
            qd[i] = QD[b + i];
            qdd[i] = QDD[b + i];
        } else {
            q[i] = hermite(s, Q[a + i], h * QD[a + i], Q[b + i], h * QD[b + i]);
            qd[i] = hermite(s, QD[a + i], h * QDD[a + i], QD[b + i], h * QDD[b + i]);
            qdd[i] = (1 - s) * QDD[a + i] + s * QDD[b + i];
        }
    }
    return FOP_OK;
}

// The task trajectory, then the generated blend from the arm's start (q0, qd0) into it.
int smooth_start(const fop_trajectory *tr, double t, double *q, double *qd, double *qdd) {
    const int n = tr->nq;
    int s = trajectory_eval(tr->task, t, q, qd, qdd);
    if (s != FOP_OK) return s;
    const double *q0 = tr->data, *qd0 = q0 + n;
    const double duration = tr->h;
    casadi_int iw[fopgen_smooth_start_SZ_IW + 1];
    casadi_real w[fopgen_smooth_start_SZ_W + 1];
    for (int i = 0; i < n; ++i) {
        const double task[3] = {q[i], qd[i], qdd[i]};  // the outputs overwrite the inputs
        const casadi_real *arg[fopgen_smooth_start_SZ_ARG + 1] = {
            &t, &duration, q0 + i, qd0 + i, task, task + 1, task + 2};
        casadi_real *res[fopgen_smooth_start_SZ_RES + 1] = {q + i, qd + i, qdd + i};
        if (fopgen_smooth_start(arg, res, iw, w, 0) != 0) return FOP_ERR_GENERATED;
    }
    return FOP_OK;
}

}  // namespace

int trajectory_eval(const fop_trajectory *tr, double t, double *q, double *qd, double *qdd) {
    switch (tr->kind) {
        case fop_trajectory::kPaper: return paper(t, q, qd, qdd);
        case fop_trajectory::kSinusoid: return sinusoid(tr, t, q, qd, qdd);
        case fop_trajectory::kSamples: return samples(tr, t, q, qd, qdd);
        case fop_trajectory::kSmoothStart: return smooth_start(tr, t, q, qd, qdd);
    }
    return FOP_ERR_CONFIG;
}

}  // namespace fop

namespace {

int create(fop_trajectory::Kind kind, int nq, long long n_data, fop_trajectory **out) {
    void *mem = std::calloc(1, sizeof(fop_trajectory));
    double *data = static_cast<double *>(std::calloc(static_cast<size_t>(n_data), sizeof(double)));
    if (!mem || !data) {
        std::free(mem);
        std::free(data);
        return fop::fail(FOP_ERR_NOMEM, "cannot allocate the trajectory");
    }
    fop_trajectory *tr = new (mem) fop_trajectory();
    tr->kind = kind;
    tr->nq = nq;
    tr->owned = true;
    tr->data = data;
    *out = tr;
    return FOP_OK;
}

int check_nq(const char *fn, int nq) {
    if (nq < 1 || nq > FOP_MAX_JOINTS)
        return fop::fail(FOP_ERR_CONFIG, "%s: nq = %d must lie in [1, %d]", fn, nq,
                         FOP_MAX_JOINTS);
    return FOP_OK;
}

}  // namespace

extern "C" {

const fop_trajectory *fop_trajectory_paper(void) {
    static const fop_trajectory paper = [] {
        fop_trajectory tr;
        tr.kind = fop_trajectory::kPaper;
        tr.nq = 3;
        return tr;
    }();
    return &paper;
}

int fop_trajectory_create_sinusoid(int nq, const double *center, const double *amplitude,
                                   const double *omega, const double *phase,
                                   fop_trajectory **out) {
    fop::clear_last_error();
    const char *fn = "fop_trajectory_create_sinusoid";
    if (!out) return fop::fail(FOP_ERR_NULL, "%s: out is NULL", fn);
    *out = nullptr;
    int s = check_nq(fn, nq);
    if (s != FOP_OK) return s;
    if (!center || !amplitude || !omega)
        return fop::fail(FOP_ERR_NULL, "%s: center, amplitude or omega is NULL", fn);
    const double *in[] = {center, amplitude, omega, phase};
    const char *names[] = {"center", "amplitude", "omega", "phase"};
    for (int j = 0; j < 4; ++j)
        if (in[j] && !fop::all_finite(in[j], nq))
            return fop::fail(FOP_ERR_NONFINITE, "%s: %s contains NaN or Inf", fn, names[j]);
    s = create(fop_trajectory::kSinusoid, nq, 4LL * nq, out);
    if (s != FOP_OK) return s;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < nq; ++i) (*out)->data[j * nq + i] = in[j] ? in[j][i] : 0.0;
    return FOP_OK;
}

int fop_trajectory_create_samples(int nq, long long n, double t0, double h, const double *q,
                                  const double *qd, const double *qdd, fop_trajectory **out) {
    fop::clear_last_error();
    const char *fn = "fop_trajectory_create_samples";
    if (!out) return fop::fail(FOP_ERR_NULL, "%s: out is NULL", fn);
    *out = nullptr;
    int s = check_nq(fn, nq);
    if (s != FOP_OK) return s;
    if (!q || !qd || !qdd) return fop::fail(FOP_ERR_NULL, "%s: q, qd or qdd is NULL", fn);
    if (n < 2 || n > (1LL << 40) / nq)
        return fop::fail(FOP_ERR_CONFIG, "%s: n = %lld samples must lie in [2, 2^40 / nq]", fn, n);
    if (!std::isfinite(t0)) return fop::fail(FOP_ERR_NONFINITE, "%s: t0 is not finite", fn);
    if (!std::isfinite(h) || !(h > 0))
        return fop::fail(FOP_ERR_DT, "%s: h = %g must be positive and finite", fn, h);
    const long long m = n * nq;
    for (long long k = 0; k < m; ++k)
        if (!std::isfinite(q[k]) || !std::isfinite(qd[k]) || !std::isfinite(qdd[k]))
            return fop::fail(FOP_ERR_NONFINITE, "%s: sample %lld contains NaN or Inf", fn, k / nq);
    s = create(fop_trajectory::kSamples, nq, 3 * m, out);
    if (s != FOP_OK) return s;
    fop_trajectory *tr = *out;
    std::memcpy(tr->data, q, sizeof(double) * m);
    std::memcpy(tr->data + m, qd, sizeof(double) * m);
    std::memcpy(tr->data + 2 * m, qdd, sizeof(double) * m);
    tr->n = n;
    tr->t0 = t0;
    tr->h = h;
    return FOP_OK;
}

int fop_trajectory_create_smooth_start(const fop_trajectory *task, const double *q0,
                                       const double *qd0, double duration,
                                       fop_trajectory **out) {
    fop::clear_last_error();
    const char *fn = "fop_trajectory_create_smooth_start";
    if (!out) return fop::fail(FOP_ERR_NULL, "%s: out is NULL", fn);
    *out = nullptr;
    if (!task || !q0) return fop::fail(FOP_ERR_NULL, "%s: task or q0 is NULL", fn);
    const int nq = task->nq;
    int s = check_nq(fn, nq);
    if (s != FOP_OK) return s;
    if (task->depth + 1 >= FOP_TRAJECTORY_MAX_DEPTH)
        return fop::fail(FOP_ERR_CONFIG,
                         "%s: the task is already %d smooth starts deep; at most %d trajectories "
                         "may be nested (FOP_TRAJECTORY_MAX_DEPTH), so that an evaluation's stack "
                         "is bounded", fn, task->depth, FOP_TRAJECTORY_MAX_DEPTH);
    if (!std::isfinite(duration) || !(duration > 0))
        return fop::fail(FOP_ERR_PARAM, "%s: duration = %g s must be positive and finite", fn,
                         duration);
    if (!fop::all_finite(q0, nq))
        return fop::fail(FOP_ERR_NONFINITE, "%s: q0 contains NaN or Inf", fn);
    if (qd0 && !fop::all_finite(qd0, nq))
        return fop::fail(FOP_ERR_NONFINITE, "%s: qd0 contains NaN or Inf", fn);
    s = create(fop_trajectory::kSmoothStart, nq, 2LL * nq, out);
    if (s != FOP_OK) return s;
    fop_trajectory *tr = *out;
    for (int i = 0; i < nq; ++i) {
        tr->data[i] = q0[i];
        tr->data[nq + i] = qd0 ? qd0[i] : 0.0;
    }
    tr->h = duration;
    tr->task = task;
    tr->depth = task->depth + 1;
    return FOP_OK;
}

void fop_trajectory_destroy(fop_trajectory *tr) {
    if (!tr || !tr->owned) return;
    std::free(tr->data);
    tr->~fop_trajectory();
    std::free(tr);
}

int fop_paper_trajectory(double t, double *q_des, double *qd_des, double *qdd_des) {
    if (!std::isfinite(t)) return fop::fail(FOP_ERR_NONFINITE, "t = %g is not finite", t);
    if (!q_des || !qd_des || !qdd_des)
        return fop::fail(FOP_ERR_NULL, "fop_paper_trajectory: an output pointer is NULL");
    if (fop::trajectory_eval(fop_trajectory_paper(), t, q_des, qd_des, qdd_des) != FOP_OK)
        return fop::fail(FOP_ERR_GENERATED, "generated fopgen_paper_trajectory failed");
    if (!fop::all_finite(q_des, 3) || !fop::all_finite(qd_des, 3) || !fop::all_finite(qdd_des, 3))
        return fop::fail(FOP_ERR_NUMERIC, "fop_paper_trajectory: not finite at t = %g", t);
    return FOP_OK;
}

int fop_trajectory_nq(const fop_trajectory *tr) { return tr ? tr->nq : 0; }

int fop_trajectory_eval(const fop_trajectory *tr, double t, double *q_des, double *qd_des,
                        double *qdd_des) {
    if (!tr || !q_des || !qd_des || !qdd_des) return FOP_ERR_NULL;
    if (!std::isfinite(t)) return FOP_ERR_NONFINITE;
    int s = fop::trajectory_eval(tr, t, q_des, qd_des, qdd_des);
    if (s != FOP_OK) return s;
    if (!fop::all_finite(q_des, tr->nq) || !fop::all_finite(qd_des, tr->nq) ||
        !fop::all_finite(qdd_des, tr->nq))
        return FOP_ERR_NONFINITE;
    return FOP_OK;
}

}  // extern "C"
