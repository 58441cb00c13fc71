"""Computed torque (inverse-dynamics PD), the industrial baseline of a comparison table:

    tau = M(q) (qdd_d - kd edot - kp e) + h(q, qd),   e = q - q_d, edot = qd - qd_d

(``robot.inverse_dynamics``: one Newton-Euler pass for URDF arms).  With the exact model
the error obeys edot' + kd edot + kp e = 0 per joint: kd = 2 sqrt(kp) is critically damped
(the defaults kp = 400 1/s^2, kd = 40 1/s: time constant 1/20 s).  No fractional channels,
no state.  sigma reports s = edot + (kp / kd) e (the PD's sliding-like combination).
"""
import math

from ..law import Law, Param

PARAMS = (
    Param("kp", 400.0, 0.0, math.inf, unit="1/s^2", per_joint=True,
          doc="position gain (one per joint, or one for all)"),
    Param("kd", 40.0, 0.0, math.inf, unit="1/s", per_joint=True,
          doc="velocity gain (kd = 2 sqrt(kp): critically damped)"),
)


def _torque(i, _sigma, _aux):
    kp, kd = i.k["kp"], i.k["kd"]
    bracket = i.qdd_des - kd * i.edot - kp * i.e
    return i.robot.inverse_dynamics(i.q, i.qd, bracket), i.edot + (kp / kd) * i.e, None


LAW = Law(name="computed_torque", title="computed torque (inverse-dynamics PD)",
          params=PARAMS, torque=_torque)
