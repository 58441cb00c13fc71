"""A user's own control law, outside the package: PD with gravity compensation,

    tau = G(q) - kp e - kd edot,    e = q - q_d, edot = qd - qd_d

written against the law interface of foptsmc (symbolic/law.py; docs/contributing-laws.md).
Run it on any robot, in C, through the same generation and cache as URDF robots:

    import foptsmc
    law = foptsmc.Law.from_file("examples/pd_gravity_law.py")
    res = foptsmc.simulate(controller=law, robot="ur5", params={"kp": 200.0, "kd": 30.0})

or from the command line: ``foptsmc run --law examples/pd_gravity_law.py --param kp=200``.
"""
import math

from foptsmc.symbolic.law import Law, Param

PARAMS = (
    Param("kp", 100.0, 0.0, math.inf, unit="N m/rad", per_joint=True, doc="position gain"),
    Param("kd", 20.0, 0.0, math.inf, unit="N m s/rad", per_joint=True, doc="velocity gain"),
)


def torque(i, _sigma, _aux):
    """tau, the reported sliding variable (here e), and no state."""
    tau = i.robot.gravity(i.q) - i.k["kp"] * i.e - i.k["kd"] * i.edot
    return tau, i.e, None


LAW = Law(name="pd_gravity", title="PD with gravity compensation (user example)",
          params=PARAMS, torque=torque)
