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
  ``payload``), so adam computes its dynamics exactly;
* ``armature``, ``damping``, ``friction`` -- the plant's joint terms (a number for every
  joint or one per joint; see :mod:`symbolic.robot`), replacing the model's own: a plant
  whose joints differ from what the controller assumes.  ``mass_scale`` scales the rigid
  bodies only (the links), not the joint terms (rotors and gearboxes).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable, Optional

import casadi as ca

from .robot import RobotModel, with_joint_terms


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
                  mass_scale: float = 1.0, source: str = "", armature=None, damping=None,
                  friction=None) -> RobotModel:
    """``model`` as a plant with a user disturbance, scaled inertial parameters and/or other
    joint terms (each None: the model's own)."""
    s = float(mass_scale)
    if not (math.isfinite(s) and s > 0):
        raise ValueError(f"mass_scale = {mass_scale!r} must be a positive number")
    if disturbance is not None:
        fn = check_disturbance(disturbance, model.n)  # normalised to an (n, 1) column
        disturbance = lambda t, q, qd: fn(t, q, qd)  # noqa: E731
    base = model.rigid if model.rigid is not None else model
    changes = {"name": name, "source": source or f"{model.source} (plant variant)"}
    if s != 1.0:
        rigid = base

        def forward_dynamics(q, qd, tau, armature=None):
            # (s M + diag(a)) qdd + s h = tau  <=>  (M + diag(a / s)) qdd + h = tau / s
            return rigid.forward_dynamics(
                q, qd, tau / s, armature=None if armature is None else
                tuple(a / s for a in armature))

        base = dataclasses.replace(
            rigid,
            mass=lambda q: s * rigid.mass(q),
            bias_terms=lambda q, qd: tuple(s * term for term in rigid.bias_terms(q, qd)),
            gravity=lambda q: s * rigid.gravity(q),
            coriolis=None if rigid.coriolis is None else (
                lambda q, qd: s * rigid.coriolis(q, qd)),
            recursive_inverse_dynamics=None if rigid.recursive_inverse_dynamics is None else (
                lambda q, qd, a: s * rigid.recursive_inverse_dynamics(q, qd, a)),
            forward_dynamics=None if rigid.forward_dynamics is None else forward_dynamics)
    terms = {"armature": armature, "damping": damping, "friction": friction}
    if s != 1.0 or any(v is not None for v in terms.values()):
        terms = {k: (getattr(model, k) if v is None else v) for k, v in terms.items()}
        model = with_joint_terms(base, **terms)
    if disturbance is not None:
        changes["disturbance"] = disturbance
    return dataclasses.replace(model, **changes)
