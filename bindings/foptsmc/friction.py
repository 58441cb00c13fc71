"""The friction term's stability at a controller period: checked when a controller is made.

The model's Coulomb friction f tanh(qd / v_s) is, near rest, a damper of slope f / v_s that
the laws feed back on the measured velocity; sampled at dt it is stable only while
r_i = dt f_i / (m_i v_s,i) stays small (``symbolic.robot``, "Stability of the friction
term": m_i a lower bound of M_ii(q)).  Robots built from URDF and MJCF files choose v_s per
joint so that every dt <= 1 ms gives r_i <= 1 (``friction_velocity="auto"``, the default);
:func:`check` refuses a controller whose dt, or whose robot's own ``friction_velocity``,
gives r_i >= ``FRICTION_RATIO_MAX`` (2), naming the joint and the v_s that would do.
"""
from __future__ import annotations

from .errors import InvalidInputError


def ratios(robot, dt: float):
    """Per joint r_i = dt f_i / (m_i v_s,i) of ``robot``'s model at period ``dt``, or None
    when it has no friction (or no model: the built-in PUMA 560 has none)."""
    # the model the robot was built from in this process (a URDF or MJCF robot); the
    # built-in arms are not loaded for this: none of them has friction
    model = getattr(robot, "_model", None)
    if model is None or not model.friction or not any(f > 0 for f in model.friction):
        return None
    return _symbolic().friction_ratio(model, dt)


def _symbolic():
    from . import _extras
    return _extras.symbolic("robot", "the friction check")


def check(robot, dt: float) -> None:
    """InvalidInputError when the friction term of ``robot`` is unstable at ``dt``."""
    r = ratios(robot, dt)
    if r is None:
        return
    sym = _symbolic()
    limit = sym.FRICTION_RATIO_MAX
    bad = [i for i, v in enumerate(r) if not v < limit]
    if not bad:
        return
    i = bad[0]
    v_s = sym.friction_velocities(robot.model.friction_velocity, robot.n)
    need = v_s[i] * r[i] / sym.FRICTION_RATIO
    raise InvalidInputError(
        f"the friction term of joint {robot.joint_names[i]!r} is unstable at dt = {dt:g} s: "
        f"dt f / (m v_s) = {r[i]:.3g} (f = {robot.model.friction[i]:g} N m, v_s = "
        f"{v_s[i]:g} rad/s), it must stay below {limit:g}; build the robot with "
        f"friction_velocity >= {need:.3g} rad/s for that joint (or 'auto' for dt <= 1 ms), "
        "or a shorter dt")


__all__ = ["check", "ratios"]
