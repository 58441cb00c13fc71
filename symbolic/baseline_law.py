"""The comparison controller: a restatement of the paper's ref. 31.

Nojavanzadeh & Badamchizadeh (2016), "Adaptive fractional-order non-singular fast terminal
sliding mode control for robot manipulators", is what the paper compares against; its
equations are not available here, so this is the restatement defined in
``shared/reference/baseline-controller.md`` from that paper's three published ingredients
-- a nonsingular fast terminal manifold, a fractional-order switching element and an
adaptive gain.  It is **not** the original.

Per joint (elementwise; e = x - x_d, edot = xd - xd_d, sig(z)^p = |z|^p sign(z))::

    s   = e + k1 sig(e)^g1 + k2 sig(edot)^g2,          1 < g2 < 2, g1 > g2, k1, k2 > 0
    tau = h + M ( xdd_d - (1/(k2 g2)) sig(edot)^(2-g2) (1 + k1 g1 |e|^(g1-1))
                         - (khat + kappa0) D^alpha sign(s) - kappa1 s )
    d khat / dt = rho_a |s|,   khat(0) = 0

D^alpha sign(s) is an input (the same fractional engine as FoPtSMC); khat is controller
state, integrated by the caller (forward Euler at the controller rate).
"""
from __future__ import annotations

import casadi as ca

from .foptsmc_law import sig
from .robot import RobotModel

#: Order of the runtime parameter vector of the generated baseline law.
PARAM_NAMES = ("k1", "k2", "g1", "g2", "kappa0", "kappa1", "rho_a")


def param_symbols() -> tuple[ca.SX, dict[str, ca.SX]]:
    p = ca.SX.sym("p", len(PARAM_NAMES))
    return p, {name: p[i] for i, name in enumerate(PARAM_NAMES)}


def sliding_variable(e, edot, k) -> ca.SX:
    """s = e + k1 sig(e)^g1 + k2 sig(edot)^g2 (nonsingular fast terminal manifold)."""
    return e + k["k1"] * sig(e, k["g1"]) + k["k2"] * sig(edot, k["g2"])


def switching_signal(q, qd, q_des, qd_des, k) -> ca.SX:
    """sign(s): the signal whose fractional derivative the law needs."""
    return ca.sign(sliding_variable(q - q_des, qd - qd_des, k))


def control_law(robot: RobotModel, q, qd, q_des, qd_des, qdd_des, d_alpha_sign_s, khat, k):
    """(tau, s, khat_dot) of the restated comparison controller for ``robot``
    (h = C qd + G)."""
    e, edot = q - q_des, qd - qd_des
    s = sliding_variable(e, edot, k)
    bracket = (
        qdd_des
        - (1 / (k["k2"] * k["g2"])) * sig(edot, 2 - k["g2"])
        * (1 + k["k1"] * k["g1"] * ca.fabs(e) ** (k["g1"] - 1))
        - (khat + k["kappa0"]) * d_alpha_sign_s
        - k["kappa1"] * s
    )
    m = robot.mass(q)
    tau = robot.bias(q, qd) + ca.mtimes(m, bracket)
    khat_dot = k["rho_a"] * ca.fabs(s)
    return tau, s, khat_dot
