"""PUMA 560, first three joints: the explicit model of Armstrong, Khatib & Burdick (1986).

This is the manipulator of the paper's eq. (3), ``M(x) xdd + C(x, xd) xd + G(x) = v``,
with the wrist locked (links 4-6 lumped into the constants).  Constants and formulas follow
that paper (``docs/background.md``), with one correction: ``M22`` contains ``I12 c3``
(every public restatement writes ``I12 c2``, which breaks the skew-symmetry of Mdot - 2C).

C(q, qd) is derived from M(q) by Christoffel symbols, so that ``Mdot - 2C`` is
skew-symmetric by construction; the tests check ``C qd`` against AKB's explicit velocity
terms (b112, b113, ...).  G(q) is AKB's gravity vector.
"""
from __future__ import annotations

import casadi as ca

from . import scenario
from .robot import RobotModel

N_JOINTS = 3
JOINT_NAMES = ("joint1", "joint2", "joint3")
#: Maximum joint torques (N m), AKB Table 7, joints 1-3 (docs/background.md).
TORQUE_LIMIT = (97.6, 186.4, 89.4)

# Inertial constants (kg m^2), AKB Table.
I = {
    1: 1.43, 2: 1.75, 3: 1.38, 4: 0.69, 5: 0.372, 6: 0.333, 7: 0.298, 8: -0.134,
    9: 0.0238, 10: -0.0213, 11: -0.0142, 12: -0.011, 13: -0.00379, 14: 0.00164,
    15: 0.00125, 16: 0.00124, 17: 0.000642, 18: 0.000431, 19: 0.0003, 20: -0.000202,
    21: -0.0001, 22: -0.000058, 23: 0.00004,
}
# Motor inertias reflected to the joints (kg m^2).
IM = (1.14, 4.71, 0.827)
# Gravitational constants (N m).
GC = {1: -37.2, 2: -8.44, 3: 1.02, 4: 0.249, 5: -0.0282}


def trig(q: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX, ca.SX, ca.SX]:
    """(s2, c2, s3, c3, s23, c23): sin and cos of q2, q3 and q2 + q3, the last two by the
    angle-sum identities, so that the model costs two sin/cos pairs (one sincos each in the
    generated C), not three."""
    s2, c2 = ca.sin(q[1]), ca.cos(q[1])
    s3, c3 = ca.sin(q[2]), ca.cos(q[2])
    return s2, c2, s3, c3, s2 * c3 + c2 * s3, c2 * c3 - s2 * s3


def mass_matrix(q: ca.SX) -> ca.SX:
    """Inertia matrix M(q) (3x3, symmetric positive definite), AKB with the M22 erratum fixed."""
    s2, c2, s3, c3, s23, c23 = trig(q)

    m11 = (IM[0] + I[1] + I[3] * c2**2 + I[7] * s23**2 + I[10] * s23 * c23
           + I[11] * s2 * c2 + I[21] * s23**2
           + 2 * (I[5] * c2 * s23 + I[12] * c2 * c23 + I[15] * s23**2
                  + I[16] * c2 * s23 + I[22] * s23 * c23))
    m12 = I[4] * s2 + I[8] * c23 + I[9] * c2 + I[13] * s23 - I[18] * c23
    m13 = I[8] * c23 + I[13] * s23 - I[18] * c23
    m22 = IM[1] + I[2] + I[6] + 2 * (I[5] * s3 + I[12] * c3 + I[15] + I[16] * s3)
    m23 = I[5] * s3 + I[6] + I[12] * c3 + I[16] * s3 + 2 * I[15]
    m33 = IM[2] + I[6] + 2 * I[15]

    return ca.vertcat(
        ca.horzcat(m11, m12, m13),
        ca.horzcat(m12, m22, m23),
        ca.horzcat(m13, m23, m33),
    )


def coriolis_matrix(q: ca.SX, qd: ca.SX) -> ca.SX:
    """Coriolis/centripetal matrix C(q, qd) from the Christoffel symbols of M.

    C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k.
    """
    m = mass_matrix(q)
    n = N_JOINTS
    dm = [ca.jacobian(m[:, j], q) for j in range(n)]  # dm[j][i, k] = dM_ij/dq_k
    rows = []
    for i in range(n):
        row = []
        for j in range(n):
            cij = 0
            for k in range(n):
                cij += 0.5 * (dm[j][i, k] + dm[k][i, j] - dm[k][j, i]) * qd[k]
            row.append(cij)
        rows.append(ca.horzcat(*row))
    return ca.vertcat(*rows)


def gravity(q: ca.SX) -> ca.SX:
    """Gravity torque G(q), the torque that holds the arm still (AKB)."""
    s2, c2, _, _, s23, c23 = trig(q)
    g3 = GC[2] * s23 + GC[4] * c23 + GC[5] * s23
    g2 = GC[1] * c2 + GC[3] * s2 + g3
    return ca.vertcat(0, g2, g3)


def model() -> RobotModel:
    """The paper's arm as a :class:`~symbolic.robot.RobotModel`.

    h = C qd + G is kept as the two terms (C(q, qd) qd, G(q)) and the plant's uncertainty
    as (v_d, v_u) of Section 4, so the generated law and plant are the same arithmetic as
    the expressions written out for this arm alone.
    """
    return RobotModel(
        name="puma560", n=N_JOINTS, joint_names=JOINT_NAMES,
        mass=mass_matrix,
        bias_terms=lambda q, qd: (ca.mtimes(coriolis_matrix(q, qd), qd), gravity(q)),
        gravity=gravity,
        uncertainty_terms=lambda q, qd: (scenario.disturbance(qd),
                                         scenario.uncertainty(q, qd)),
        coriolis=coriolis_matrix,
        torque_limit=TORQUE_LIMIT,
        home=(0.0, 0.0, 0.0),
        source="Armstrong, Khatib & Burdick (1986), M22 erratum fixed",
    )
