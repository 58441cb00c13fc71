"""Plant variants: the same arm with a different plant, for model error and disturbances.

A controller uses its robot's model (M, h of eq. 10); the loop's plant may be another
robot of the same size (``simulate(robot=..., plant=...)``).  :func:`plant_variant` makes
that plant from a model, written once here and generated like any robot:

* ``disturbance(t, q, qd)`` -- a CasADi expression (n-vector) added to the plant's torque
  in place of the model's own uncertainty terms (the PUMA's v_u + v_d of Section 4), still
  scaled at run time by the disturbance scale;
* ``mass_scale = s`` -- every link's mass and inertia scaled by s: the dynamics are linear
  in the inertial parameters, so M, C qd + G and G become s M, s (C qd + G), s G exactly;
* a payload on a URDF arm is added to the URDF itself (:func:`symbolic.urdf.load`'s
  ``payload``), so adam computes its dynamics exactly.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, Optional

import casadi as ca

from .robot import RobotModel


def check_disturbance(disturbance: Callable, n: int) -> ca.Function:
    """The disturbance as a function of (t, q, qd); ValueError unless it gives an n-vector
    of those symbols only."""
    t, q, qd = ca.SX.sym("t"), ca.SX.sym("q", n), ca.SX.sym("qd", n)
    try:
        value = disturbance(t, q, qd)
        if isinstance(value, (list, tuple)):
            value = ca.vertcat(*value)
        expr = ca.SX(value)
    except Exception as exc:
        text = str(exc).strip().splitlines()
        brief = text[0][:200] if text else ""
        raise ValueError(f"disturbance(t, q, qd) must build a CasADi expression of its "
                         f"arguments (n = {n} values), but it failed: "
                         f"{type(exc).__name__}: {brief}") from None
    if expr.shape == (1, n) and n > 1:
        expr = expr.T
    if expr.shape != (n, 1):
        raise ValueError(f"disturbance(t, q, qd) must return {n} values, got shape "
                         f"{expr.shape}")
    allowed = {s.name() for s in (t, *ca.vertsplit(q), *ca.vertsplit(qd))}
    extra = [s.name() for s in ca.symvar(expr) if s.name() not in allowed]
    if extra:
        raise ValueError(f"disturbance(t, q, qd) depends on other symbols: {extra}")
    return ca.Function("disturbance", [t, q, qd], [expr])


def disturbance_text(disturbance: Callable, n: int) -> str:
    """A deterministic text of the disturbance's expression (for cache keys)."""
    return check_disturbance(disturbance, n).serialize()


def plant_variant(model: RobotModel, name: str, disturbance: Optional[Callable] = None,
                  mass_scale: float = 1.0, source: str = "") -> RobotModel:
    """``model`` as a plant with a user disturbance and/or scaled inertial parameters."""
    s = float(mass_scale)
    if not (math.isfinite(s) and s > 0):
        raise ValueError(f"mass_scale = {mass_scale!r} must be a positive number")
    if disturbance is not None:
        fn = check_disturbance(disturbance, model.n)  # normalised to an (n, 1) column
        disturbance = lambda t, q, qd: fn(t, q, qd)  # noqa: E731
    base = model
    changes = {"name": name, "source": source or f"{model.source} (plant variant)"}
    if s != 1.0:
        changes.update(
            mass=lambda q: s * base.mass(q),
            bias_terms=lambda q, qd: tuple(s * term for term in base.bias_terms(q, qd)),
            gravity=lambda q: s * base.gravity(q),
            coriolis=None if base.coriolis is None else (lambda q, qd: s * base.coriolis(q, qd)),
            recursive_inverse_dynamics=None if base.recursive_inverse_dynamics is None else (
                lambda q, qd, a: s * base.recursive_inverse_dynamics(q, qd, a)),
            # s M qdd + s h = tau  <=>  M qdd + h = tau / s
            forward_dynamics=None if base.forward_dynamics is None else (
                lambda q, qd, tau: base.forward_dynamics(q, qd, tau / s)))
    if disturbance is not None:
        changes["disturbance"] = disturbance
    return dataclasses.replace(model, **changes)
