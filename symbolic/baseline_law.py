"""The comparison controller: a restatement of the paper's ref. 31.

Nojavanzadeh & Badamchizadeh (2016), "Adaptive fractional-order non-singular fast terminal
sliding mode control for robot manipulators", is what the paper compares against; its
equations are not available here, so this is the restatement defined in
``docs/background.md`` from that paper's three published ingredients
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

from .robot import RobotModel

#: Order of the runtime parameter vector of the generated baseline law.
#: (the rows of the law's table, symbolic/laws/baseline.py; ``alpha`` is the engine's order).
PARAM_NAMES = ("k1", "k2", "g1", "g2", "kappa0", "kappa1", "rho_a", "alpha")


def param_symbols() -> tuple[ca.SX, dict[str, ca.SX]]:
    p = ca.SX.sym("p", len(PARAM_NAMES))
    return p, {name: p[i] for i, name in enumerate(PARAM_NAMES)}


class _Powers:
    """The powers the law needs from one pow per base (elementwise):
    |e|^(g1-1) and |e|^g1 = |e| |e|^(g1-1); |edot|^(2-g2) and
    |edot|^g2 = |edot|^2 / |edot|^(2-g2) (0 at edot = 0).  Rounding-level differences only."""

    def __init__(self, e, edot, k):
        abs_e, abs_v = ca.fabs(e), ca.fabs(edot)
        self.e_g1m1 = abs_e ** (k["g1"] - 1)
        self.sig_e_g1 = abs_e * self.e_g1m1 * ca.sign(e)
        v_low = abs_v ** (2 - k["g2"])
        safe = ca.if_else(v_low > 0, v_low, 1)
        self.sig_v_2mg2 = v_low * ca.sign(edot)
        self.sig_v_g2 = ca.if_else(v_low > 0, abs_v * abs_v / safe, 0) * ca.sign(edot)


def sliding_variable(e, edot, k, powers: _Powers | None = None) -> ca.SX:
    """s = e + k1 sig(e)^g1 + k2 sig(edot)^g2 (nonsingular fast terminal manifold)."""
    pw = powers if powers is not None else _Powers(e, edot, k)
    return e + k["k1"] * pw.sig_e_g1 + k["k2"] * pw.sig_v_g2


def switching_signal(q, qd, q_des, qd_des, k) -> ca.SX:
    """sign(s): the signal whose fractional derivative the law needs."""
    return ca.sign(sliding_variable(q - q_des, qd - qd_des, k))


def control_law(robot: RobotModel, q, qd, q_des, qd_des, qdd_des, d_alpha_sign_s, khat, k):
    """(tau, s, khat_dot) of the restated comparison controller for ``robot``
    (h = C qd + G)."""
    e, edot = q - q_des, qd - qd_des
    pw = _Powers(e, edot, k)
    s = sliding_variable(e, edot, k, pw)
    bracket = (
        qdd_des
        - (1 / (k["k2"] * k["g2"])) * pw.sig_v_2mg2
        * (1 + k["k1"] * k["g1"] * pw.e_g1m1)
        - (khat + k["kappa0"]) * d_alpha_sign_s
        - k["kappa1"] * s
    )
    tau = robot.inverse_dynamics(q, qd, bracket)
    khat_dot = k["rho_a"] * ca.fabs(s)
    return tau, s, khat_dot
