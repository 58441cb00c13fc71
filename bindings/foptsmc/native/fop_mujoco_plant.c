/* MuJoCo as the plant of foptsmc's closed loops (libfoptsmc_mujoco).
 *
 * A fop_plant_ops (foptsmc.h) over an mjModel/mjData: each controller sample applies the
 * torque -- through the joint's motor actuator where it has one (ctrl = tau x
 * ctrl_per_torque, so MuJoCo's force and control ranges clamp it as the drive would), else
 * as qfrc_applied -- and runs mj_step `steps` times (dt / the file's timestep, with the
 * file's integrator), so the loop of libfoptsmc -- torque limits, noise, quantisation,
 * decimated logs, chunks -- runs against MuJoCo with no Python per step.  The plant's
 * joints must be the controller's, in its order (checked at create).  The Python side
 * (foptsmc.mujoco_plant) prepares the model from the file as downloaded (servos off,
 * fingers welded) and passes it to fop_mujoco_plant_create_model.
 * Built by the Python package on first use (foptsmc.mujoco_plant), linked against the
 * libmujoco of the `mujoco` wheel; it needs only foptsmc.h of libfoptsmc (no symbol).
 * create allocates (mj_loadXML, mj_makeData); reset and advance do not.
 */
#define _POSIX_C_SOURCE 200809L  /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "foptsmc.h"

typedef struct fop_mujoco_plant {
    mjModel *m;
    mjData *d;
    int nq;
    int qadr[FOP_MAX_JOINTS];
    int vadr[FOP_MAX_JOINTS];
    int actuator[FOP_MAX_JOINTS];        /* the joint's motor actuator, or -1: qfrc_applied */
    double ctrl_per_torque[FOP_MAX_JOINTS];
    int steps;          /* mj_step calls per controller period */
    int bad_warnings;   /* count of MuJoCo's instability warnings at reset */
    char error[512];
    fop_plant_ops ops;
} fop_mujoco_plant;

static int warnings(const mjData *d) {
    return d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQVEL].number +
           d->warning[mjWARN_BADQPOS].number;
}

static int plant_reset(void *ctx, const double *q0, const double *qd0) {
    fop_mujoco_plant *p = (fop_mujoco_plant *)ctx;
    mj_resetData(p->m, p->d);
    for (int i = 0; i < p->nq; ++i) {
        p->d->qpos[p->qadr[i]] = q0[i];
        p->d->qvel[p->vadr[i]] = qd0[i];
    }
    mj_forward(p->m, p->d);
    p->bad_warnings = warnings(p->d);
    p->error[0] = '\0';
    return FOP_OK;
}

static int plant_advance(void *ctx, double t, double dt, const double *tau, double *q,
                         double *qd) {
    fop_mujoco_plant *p = (fop_mujoco_plant *)ctx;
    (void)dt;
    for (int i = 0; i < p->nq; ++i) {
        if (p->actuator[i] >= 0)
            p->d->ctrl[p->actuator[i]] = tau[i] * p->ctrl_per_torque[i];
        else
            p->d->qfrc_applied[p->vadr[i]] = tau[i];
    }
    for (int s = 0; s < p->steps; ++s) mj_step(p->m, p->d);
    if (warnings(p->d) != p->bad_warnings) {
        /* MuJoCo resets the state after a bad acceleration: the run has diverged. */
        snprintf(p->error, sizeof p->error, "MuJoCo: the state diverged in [%g, %g) s "
                 "(bad qacc/qvel/qpos warning; MuJoCo reset its state)", t, t + dt);
        return FOP_ERR_NUMERIC;
    }
    for (int i = 0; i < p->nq; ++i) {
        q[i] = p->d->qpos[p->qadr[i]];
        qd[i] = p->d->qvel[p->vadr[i]];
        if (!isfinite(q[i]) || !isfinite(qd[i])) {
            snprintf(p->error, sizeof p->error, "MuJoCo: joint %d's state is not finite at "
                     "t = %g s", i, t + dt);
            return FOP_ERR_NONFINITE;
        }
    }
    return FOP_OK;
}

static const char *plant_error(void *ctx) { return ((fop_mujoco_plant *)ctx)->error; }

static const char *joint_name(const mjModel *m, int j) {
    const char *name = mj_id2name(m, mjOBJ_JOINT, j);
    return name ? name : "(unnamed)";
}

/* Takes ownership of m (deleted on failure).  actuator/ctrl_per_torque: per controller
 * joint, its motor actuator and ctrl per N m, or NULL: every torque as qfrc_applied. */
static int create_owned(mjModel *m, int nq, const char *const *joint_names,
                        const int *actuator, const double *ctrl_per_torque, double dt,
                        double timestep, fop_mujoco_plant **out, char *err, int err_len) {
    int status = FOP_ERR_ROBOT;
    if (timestep > 0.0) m->opt.timestep = timestep;
    if (!(m->opt.timestep > 0.0) || !isfinite(m->opt.timestep)) {
        snprintf(err, err_len, "the MuJoCo model's timestep %g s must be positive and finite",
                 m->opt.timestep);
        status = FOP_ERR_CONFIG;
        goto fail;
    }
    if (m->njnt != nq || m->nv != nq) {
        int at = 0;
        at += snprintf(err + at, err_len - at, "the MuJoCo model has %d joints (%d degrees of "
                       "freedom):", (int)m->njnt, (int)m->nv);
        for (int j = 0; j < m->njnt && at < err_len; ++j)
            at += snprintf(err + at, err_len - at, " %s", joint_name(m, j));
        if (at < err_len)
            snprintf(err + at, err_len - at, "; the controller's robot has %d", nq);
        goto fail;
    }
    for (int i = 0; i < nq; ++i) {
        if (strcmp(joint_name(m, i), joint_names[i]) != 0) {
            int j = mj_name2id(m, mjOBJ_JOINT, joint_names[i]);
            if (j < 0)
                snprintf(err, err_len, "the controller's joint %d '%s' is not in the MuJoCo "
                         "model (its joint %d is '%s')", i, joint_names[i], i,
                         joint_name(m, i));
            else
                snprintf(err, err_len, "joint order differs: the controller's joint %d is "
                         "'%s', the MuJoCo model's is '%s' ('%s' is its joint %d)", i,
                         joint_names[i], joint_name(m, i), joint_names[i], j);
            goto fail;
        }
        if (m->jnt_type[i] != mjJNT_HINGE) {
            snprintf(err, err_len, "MuJoCo joint '%s' is not a hinge", joint_names[i]);
            goto fail;
        }
        if (actuator && actuator[i] >= 0) {
            const int a = actuator[i];
            if (a >= m->nu || m->actuator_trntype[a] != mjTRN_JOINT ||
                m->actuator_trnid[2 * a] != i || !isfinite(ctrl_per_torque[i]) ||
                ctrl_per_torque[i] == 0.0) {
                snprintf(err, err_len, "actuator %d is not a motor on joint '%s' with a "
                         "finite, nonzero ctrl per torque", a, joint_names[i]);
                status = FOP_ERR_CONFIG;
                goto fail;
            }
        }
    }
    const double ratio = dt / m->opt.timestep;
    const long steps = lround(ratio);
    if (!(steps >= 1) || fabs(ratio - (double)steps) > 1e-9 * ratio || steps > 1000000) {
        snprintf(err, err_len, "dt = %g s is not a whole number of the MuJoCo model's "
                 "timestep %g s (set <option timestep=...> in the file)", dt,
                 m->opt.timestep);
        status = FOP_ERR_CONFIG;
        goto fail;
    }
    fop_mujoco_plant *p = (fop_mujoco_plant *)calloc(1, sizeof *p);
    mjData *d = mj_makeData(m);
    if (!p || !d) {
        free(p);
        if (d) mj_deleteData(d);
        snprintf(err, err_len, "cannot allocate the MuJoCo data");
        status = FOP_ERR_NOMEM;
        goto fail;
    }
    p->m = m;
    p->d = d;
    p->nq = nq;
    p->steps = (int)steps;
    for (int i = 0; i < nq; ++i) {
        p->qadr[i] = m->jnt_qposadr[i];
        p->vadr[i] = m->jnt_dofadr[i];
        p->actuator[i] = actuator ? actuator[i] : -1;
        p->ctrl_per_torque[i] = actuator && actuator[i] >= 0 ? ctrl_per_torque[i] : 0.0;
    }
    p->ops.ctx = p;
    p->ops.nq = nq;
    p->ops.reset = plant_reset;
    p->ops.advance = plant_advance;
    p->ops.error = plant_error;
    *out = p;
    return FOP_OK;
fail:
    mj_deleteModel(m);
    return status;
}

static int check_args(int nq, fop_mujoco_plant **out, char *err, int err_len) {
    *out = NULL;
    if (err_len > 0) err[0] = '\0';
    if (nq < 1 || nq > FOP_MAX_JOINTS) {
        snprintf(err, err_len, "nq = %d must lie in [1, %d]", nq, FOP_MAX_JOINTS);
        return FOP_ERR_CONFIG;
    }
    return FOP_OK;
}

/* The plant of the MJCF (or URDF) file `path` as it is, every torque as qfrc_applied, for
 * a controller of nq joints named joint_names (in q's order) at period dt.  Refuses, with
 * the reason in err: a file MuJoCo cannot load, degrees of freedom other than those
 * joints, another order, a joint that is not a hinge, dt that is not a whole number of the
 * timestep (`timestep` > 0: replaces the file's; 0: the file's). */
int fop_mujoco_plant_create(const char *path, int nq, const char *const *joint_names,
                            double dt, double timestep, fop_mujoco_plant **out, char *err,
                            int err_len) {
    int status = check_args(nq, out, err, err_len);
    if (status != FOP_OK) return status;
    char load_error[1000] = "";
    mjModel *m = mj_loadXML(path, NULL, load_error, sizeof load_error);
    if (!m) {
        snprintf(err, err_len, "MuJoCo cannot load %s: %s", path, load_error);
        return FOP_ERR_CONFIG;
    }
    return create_owned(m, nq, joint_names, NULL, NULL, dt, timestep, out, err, err_len);
}

/* The same from a compiled model (a copy is taken; `model` is an mjModel*), with per
 * joint its motor actuator (-1: none, the torque goes to qfrc_applied) and ctrl per N m. */
int fop_mujoco_plant_create_model(const void *model, int nq, const char *const *joint_names,
                                  const int *actuator, const double *ctrl_per_torque,
                                  double dt, double timestep, fop_mujoco_plant **out,
                                  char *err, int err_len) {
    int status = check_args(nq, out, err, err_len);
    if (status != FOP_OK) return status;
    if (!model || !actuator || !ctrl_per_torque) {
        snprintf(err, err_len, "model, actuator and ctrl_per_torque must not be NULL");
        return FOP_ERR_CONFIG;
    }
    mjModel *m = mj_copyModel(NULL, (const mjModel *)model);
    if (!m) {
        snprintf(err, err_len, "cannot copy the MuJoCo model");
        return FOP_ERR_NOMEM;
    }
    return create_owned(m, nq, joint_names, actuator, ctrl_per_torque, dt, timestep, out,
                        err, err_len);
}

const fop_plant_ops *fop_mujoco_plant_ops(const fop_mujoco_plant *p) { return &p->ops; }
double fop_mujoco_plant_timestep(const fop_mujoco_plant *p) { return p->m->opt.timestep; }
int fop_mujoco_plant_integrator(const fop_mujoco_plant *p) { return p->m->opt.integrator; }
int fop_mujoco_plant_steps(const fop_mujoco_plant *p) { return p->steps; }
const char *fop_mujoco_version(void) { return mj_versionString(); }

/* Mean cost (ns) of one controller period of MuJoCo alone: `steps` mj_step calls with a
 * constant applied torque, from the state (q0, qd0), over n periods (for foptsmc bench). */
double fop_mujoco_plant_bench(fop_mujoco_plant *p, const double *q0, const double *qd0,
                              const double *tau, long long n) {
    plant_reset(p, q0, qd0);
    for (int i = 0; i < p->nq; ++i) p->d->qfrc_applied[p->vadr[i]] = tau[i];
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long long k = 0; k < n; ++k)
        for (int s = 0; s < p->steps; ++s) mj_step(p->m, p->d);
    clock_gettime(CLOCK_MONOTONIC, &b);
    return ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / (double)(n > 0 ? n : 1);
}

void fop_mujoco_plant_destroy(fop_mujoco_plant *p) {
    if (!p) return;
    mj_deleteData(p->d);
    mj_deleteModel(p->m);
    free(p);
}
