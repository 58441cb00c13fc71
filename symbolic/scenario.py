"""The paper's simulation scenario (Section 4).

* desired trajectory x_d(t) and its first two time derivatives (obtained by symbolic
  differentiation, so they cannot disagree with x_d);
* uncertain dynamics v_u(x, xd) and bounded external disturbance v_d(xd), which enter the
  plant of eq. (3) as ``M xdd + C xd + G = v + v_d + v_u``.
"""
from __future__ import annotations

import casadi as ca

PI = ca.pi

#: Initial position of Table 1 (rad); the initial velocity is not given and is taken as zero.
Q0 = (-0.2, -0.2, -0.2)
QD0 = (0.0, 0.0, 0.0)


def desired_position(t: ca.SX) -> ca.SX:
    """x_d(t) of Section 4:

        (sin(pi t/3) - 1 + cos(pi t/5),  cos(pi t/5 + pi/2) + sin(pi t/3),  sin(pi t/5 + pi/2) - 1)

    written with cos(x + pi/2) = -sin(x) and sin(x + pi/2) = cos(x), so that it and its
    derivatives need the sin and cos of two angles only (two sincos in the generated C)."""
    w3, w5 = t * PI / 3, t * PI / 5
    s3, s5, c5 = ca.sin(w3), ca.sin(w5), ca.cos(w5)
    return ca.vertcat(
        s3 - 1 + c5,
        s3 - s5,
        c5 - 1,
    )


def desired_trajectory(t: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(x_d, xdot_d, xddot_d) at time t."""
    xd = desired_position(t)
    xd_dot = ca.jacobian(xd, t)
    xd_ddot = ca.jacobian(xd_dot, t)
    # Common subexpressions merged: the derivatives' sin/cos of the same two angles become
    # the same nodes as the position's (each angle's sin and cos evaluated once per call).
    xd, xd_dot, xd_ddot = ca.cse([xd, xd_dot, xd_ddot])
    return xd, xd_dot, xd_ddot


def uncertainty(q: ca.SX, qd: ca.SX) -> ca.SX:
    """Uncertain dynamics v_u(x, xd) of Section 4 (N m)."""
    return ca.vertcat(
        0.5 * qd[0] + ca.sin(3 * q[0]),
        1.3 * qd[1] - 1.8 * (2 * ca.sin(q[1]) * ca.cos(q[1])),  # sin(2 q2), shared with M
        -0.1 * qd[2] - 0.5 * ca.sin(q[2]),
    )


def disturbance(qd: ca.SX) -> ca.SX:
    """Bounded external disturbance v_d(xd) of Section 4 (N m)."""
    return ca.vertcat(
        0.5 * ca.sin(qd[0]),
        1.1 * ca.sin(qd[1]),
        0.15 * ca.sin(qd[2]),
    )
