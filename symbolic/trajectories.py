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
