"""Desired trajectories other than the paper's (which is in :mod:`.scenario`).

Written per joint, as functions of time with runtime parameters, so one generated function
serves any number of joints (the C runtime calls it once per joint).  Derivatives are
obtained by symbolic differentiation, so they cannot disagree with the position.
"""
from __future__ import annotations

import casadi as ca


def sinusoid(t, center, amplitude, omega, phase) -> tuple[ca.SX, ca.SX, ca.SX]:
    """q_d(t) = center + amplitude sin(omega t + phase) and its first two derivatives."""
    q = center + amplitude * ca.sin(omega * t + phase)
    qd = ca.jacobian(q, t)
    qdd = ca.jacobian(qd, t)
    return q, qd, qdd


def quintic_blend(t, duration) -> ca.SX:
    """Blend weight s(t) = 10 x^3 - 15 x^4 + 6 x^5, x = t / duration clipped to [0, 1].

    s rises from 0 to 1 over [0, duration] with s' = s'' = 0 at both ends, so a reference
    that blends with it is continuous to the acceleration; before 0 it is 0, after
    ``duration`` exactly 1."""
    x = ca.fmin(ca.fmax(t / duration, 0), 1)
    return x * x * x * (10 + x * (-15 + 6 * x))


def smooth_start(t, duration, q0, qd0, task_q, task_qd, task_qdd) -> tuple[ca.SX, ca.SX, ca.SX]:
    """A start that does not slam (one joint): the reference leaves the arm's own state and
    blends into the task trajectory over ``duration`` seconds,

        q_ref(t) = (1 - s(t)) (q0 + qd0 t) + s(t) q_task(t),   s = :func:`quintic_blend`,

    so q_ref(0) = q0 and qd_ref(0) = qd0: the error and its derivative start at zero, so the
    paper's sliding variable sigma (eq. 6) does too, and from ``duration`` on the reference
    is the task trajectory exactly (s = 1, s' = s'' = 0).

    ``task_q, task_qd, task_qdd`` are the task trajectory's values at ``t``; the reference's
    derivatives are obtained by differentiation, with the task written as its second-order
    Taylor expansion about ``t`` (exact for the first two derivatives at ``t``)."""
    tau = ca.SX.sym("tau")
    task = task_q + task_qd * (tau - t) + 0.5 * task_qdd * (tau - t) ** 2
    s = quintic_blend(tau, duration)
    q = (1 - s) * (q0 + qd0 * tau) + s * task
    qd = ca.jacobian(q, tau)
    qdd = ca.jacobian(qd, tau)
    return tuple(ca.substitute(v, tau, t) for v in (q, qd, qdd))
