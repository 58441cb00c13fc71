// Plant of paper eq. (3)/(4): generated M(q) and force = tau + v_d + v_u - C qd - G, the
// 3x3 solve by Eigen's Cholesky (LLT), integrated by classical fixed-step RK4 (ZOH tau).
#include "plant.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdlib>
#include <new>

#include "status.hpp"

namespace {
const fop::GenFunction kPlant = FOP_GEN_FUNCTION(fopgen_plant);
}

namespace fop {

int plant_acceleration(fop_plant *p, const double *q, const double *qd, const double *tau,
                       double *qdd) {
    Eigen::Matrix3d m;  // column-major, as the generated code writes it
    Eigen::Vector3d force;
    if (p->ws.call(kPlant, {q, qd, tau}, {m.data(), force.data()}) != FOP_OK) {
        p->error = "plant: generated fopgen_plant failed";
        return FOP_ERR_GENERATED;
    }
    Eigen::LLT<Eigen::Matrix3d> llt(m);
    if (llt.info() != Eigen::Success) {
        p->error = "plant: the inertia matrix is not positive definite";
        return FOP_ERR_NUMERIC;
    }
    Eigen::Map<Eigen::Vector3d> out(qdd);
    out = llt.solve(force);
    return FOP_OK;
}

int plant_rk4(fop_plant *p, double *q, double *qd, const double *tau, double h) {
    double k1q[3], k1v[3], k2q[3], k2v[3], k3q[3], k3v[3], k4q[3], k4v[3], qs[3], vs[3];
    int s;
    for (int i = 0; i < 3; ++i) k1q[i] = qd[i];
    if ((s = plant_acceleration(p, q, qd, tau, k1v)) != FOP_OK) return s;
    for (int i = 0; i < 3; ++i) {
        qs[i] = q[i] + 0.5 * h * k1q[i];
        vs[i] = qd[i] + 0.5 * h * k1v[i];
        k2q[i] = vs[i];
    }
    if ((s = plant_acceleration(p, qs, vs, tau, k2v)) != FOP_OK) return s;
    for (int i = 0; i < 3; ++i) {
        qs[i] = q[i] + 0.5 * h * k2q[i];
        vs[i] = qd[i] + 0.5 * h * k2v[i];
        k3q[i] = vs[i];
    }
    if ((s = plant_acceleration(p, qs, vs, tau, k3v)) != FOP_OK) return s;
    for (int i = 0; i < 3; ++i) {
        qs[i] = q[i] + h * k3q[i];
        vs[i] = qd[i] + h * k3v[i];
        k4q[i] = vs[i];
    }
    if ((s = plant_acceleration(p, qs, vs, tau, k4v)) != FOP_OK) return s;
    double q_new[3], qd_new[3];
    for (int i = 0; i < 3; ++i) {
        q_new[i] = q[i] + h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
        qd_new[i] = qd[i] + h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
    if (!all_finite(q_new, 3) || !all_finite(qd_new, 3)) {
        p->error = "plant: the integrated state is not finite (state unchanged)";
        return FOP_ERR_NUMERIC;
    }
    for (int i = 0; i < 3; ++i) {
        q[i] = q_new[i];
        qd[i] = qd_new[i];
    }
    return FOP_OK;
}

}  // namespace fop

extern "C" {

int fop_plant_create(fop_plant **out) {
    fop::clear_last_error();
    if (!out) return fop::fail(FOP_ERR_NULL, "fop_plant_create: out is NULL");
    *out = nullptr;
    void *mem = std::calloc(1, sizeof(fop_plant));
    if (!mem) return fop::fail(FOP_ERR_NOMEM, "cannot allocate the plant");
    fop_plant *p = new (mem) fop_plant();
    int status = p->ws.init({kPlant});
    if (status != FOP_OK) {
        fop_plant_destroy(p);
        return status;
    }
    *out = p;
    return FOP_OK;
}

static int check_state(fop_plant *p, const double *q, const double *qd, const double *tau) {
    if (!q || !qd || !tau) {
        p->error = "plant: q, qd or tau is NULL";
        return FOP_ERR_NULL;
    }
    if (!fop::all_finite(q, 3) || !fop::all_finite(qd, 3) || !fop::all_finite(tau, 3)) {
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
    if (substeps < 1) {
        p->error = "plant: substeps must be >= 1";
        return FOP_ERR_CONFIG;
    }
    // Integrate a copy so that a failure leaves the caller's state untouched.
    double qs[3] = {q[0], q[1], q[2]}, vs[3] = {qd[0], qd[1], qd[2]};
    const double h = dt / substeps;
    for (int k = 0; k < substeps; ++k)
        if ((s = fop::plant_rk4(p, qs, vs, tau, h)) != FOP_OK) return s;
    for (int i = 0; i < 3; ++i) {
        q[i] = qs[i];
        qd[i] = vs[i];
    }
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
    return fop::plant_acceleration(p, q, qd, tau, qdd);
}

void fop_plant_destroy(fop_plant *p) {
    if (!p) return;
    p->~fop_plant();
    std::free(p);
}

const char *fop_plant_error(const fop_plant *p) { return p ? p->error : "NULL plant"; }

}  // extern "C"
