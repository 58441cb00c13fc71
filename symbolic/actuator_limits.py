"""Law options that respect the actuators: a reaching phase whose torque stays inside the
limits, and speed protection (issue "Unknown dynamics and real actuators", item 3).

Under saturation the paper's law (eq. 10) has no defence: the loop clips each joint's
command on its own, which changes the direction of the commanded acceleration, and the
reaching terms b1 sig(sigma)^(1+mu/2) + rho sign(sigma) keep asking for more while the
error grows.  Both options below are off by default (0), which is the paper's law bit for
bit: their branches add nothing then.

**Bounded reaching** (``tau_max`` per joint, N m; 0: unbounded).  With the bracket of
eq. (10) split as u = u_nom + u_r (:func:`symbolic.foptsmc_law.bracket`: u_nom keeps the
sliding phase, u_r is the reaching and robust part) and the law's torque affine in u,
tau(lambda) = tau_nom + lambda (tau_full - tau_nom), the law applies the largest
lambda in [0, 1] with |tau_i(lambda)| <= tau_max_i on every bounded joint
(:func:`scale_reaching`).  One scalar lambda for all joints keeps the direction of the
reaching action in joint space (clipping joint by joint does not).  Where the nominal
torque alone exceeds a bound, lambda = 0 and that joint's command is left for the loop's
limit to clip.  What it costs in theory: while lambda < 1 the reaching law of eq. (21)-(28)
does not hold as written -- sigma still decreases when lambda rho dominates the lumped
uncertainty, but the predefined-time bound T2 is stretched by about 1 / lambda (and lost
if lambda rho does not dominate); the sliding phase (T1) is untouched once sigma = 0,
because u_nom is never scaled.

**Speed protection** (``v_max`` per joint, rad/s; 0: off; ``v_horizon`` in s).  The
commanded acceleration is clamped so that a joint does not leave its velocity band within
``v_horizon`` (:func:`velocity_barrier`): u_i <= (v_max_i - qd_i) / v_horizon and
u_i >= (-v_max_i - qd_i) / v_horizon.  Below the limit and with a reference inside it
nothing changes; at the limit the joint is held there instead of following the sliding
mode, so tracking (and the T1 + T2 argument) is suspended for as long as the barrier acts;
the monitor's peak-speed field shows whether it did.
"""
from __future__ import annotations

import casadi as ca


#: The rows of the two options; while all their values are 0 a law may run its plain
#: torque stage instead (``Law.plain_when_zero``): both options' results are then the
#: unlimited ones exactly, and their arithmetic is skipped.
ROWS = ("tau_max", "v_max")


def _bounded(limit) -> ca.SX:
    return limit > 0


def reaching_scale(tau_nom: ca.SX, tau_full: ca.SX, tau_max: ca.SX) -> ca.SX:
    """The largest lambda in [0, 1] with |tau_nom_i + lambda (tau_full_i - tau_nom_i)| <=
    tau_max_i on every joint with tau_max_i > 0 (1 when none is bounded or binding)."""
    d = tau_full - tau_nom
    lam = ca.SX(1)
    n = tau_nom.shape[0]
    for i in range(n):
        lim, t0, di = tau_max[i], tau_nom[i], d[i]
        room = ca.if_else(di > 0, lim - t0, ca.if_else(di < 0, -lim - t0, 1))
        safe = ca.if_else(di == 0, 1, di)
        li = ca.if_else(di == 0, 1, room / safe)
        li = ca.if_else(li < 0, 0, ca.if_else(li > 1, 1, li))
        lam = ca.if_else(ca.logic_and(_bounded(lim), li < lam), li, lam)
    return lam


def blend(nominal: ca.SX, full: ca.SX, lam) -> ca.SX:
    """nominal + lam (full - nominal); lam = 1 gives ``full`` itself (not a re-sum, so the
    law with its bounds off is bit for bit the law without them)."""
    return ca.if_else(lam < 1, nominal + lam * (full - nominal), full)


def scale_reaching(tau_nom: ca.SX, tau_full: ca.SX, tau_max: ca.SX) -> ca.SX:
    """tau_nom + lambda (tau_full - tau_nom) with lambda of :func:`reaching_scale`:
    |tau_i| <= tau_max_i on every joint with tau_max_i > 0 (tau_max = 0 everywhere:
    tau_full exactly).  Elementwise bounds, one lambda (see the module docstring)."""
    return blend(tau_nom, tau_full, reaching_scale(tau_nom, tau_full, tau_max))


def velocity_barrier(u: ca.SX, qd: ca.SX, v_max: ca.SX, horizon) -> ca.SX:
    """u clamped to [(-v_max - qd) / horizon, (v_max - qd) / horizon] where v_max > 0,
    elementwise (v_max = 0: u unchanged)."""
    safe_h = ca.if_else(horizon > 0, horizon, 1)
    hi = (v_max - qd) / safe_h
    lo = (-v_max - qd) / safe_h
    clamped = ca.if_else(u > hi, hi, ca.if_else(u < lo, lo, u))
    return ca.if_else(_bounded(v_max), clamped, u)
