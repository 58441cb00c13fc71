"""FoPtSMC, the paper's law: sliding surface (eq. 6), control law (eq. 10, corrected),
in its two generated halves (:func:`symbolic.foptsmc_law.surface_and_powers`, then
:func:`symbolic.foptsmc_law.torque`), which the C step calls; the engine differentiates
sign(e) (or sat(e / error_layer)).  Defaults: Table 1; the phi bound: README.
"""
import math

from .. import foptsmc_law as fl
from ..law import Law, Param

INF = math.inf

PARAMS = (
    Param("a1", 6.0, 0.0, INF, doc="surface gain of sig(e)^(1+eta/2) (eq. 6)"),
    Param("a2", 6.0, 0.0, INF, doc="surface gain of sig(e)^(1-eta/2) (eq. 6)"),
    Param("a3", 0.0002, 0.0, INF, doc="surface gain of D^alpha sign(e) (eq. 6)"),
    Param("b1", 30.0, 0.0, INF, doc="reaching gain of sig(sigma)^(1+mu/2) (eq. 10)"),
    Param("b2", 30.0, 0.0, INF, doc="reaching gain of sig(sigma)^(1-mu/2) (eq. 10)"),
    Param("eta", 0.3, 0.0, 1.0, doc="exponent of the surface (eq. 6)"),
    Param("mu", 0.1, 0.0, 1.0, doc="exponent of the reaching law (eq. 10)"),
    Param("alpha", 0.01, 0.0, 1.0, doc="fractional order of D^alpha (eq. 6, 10)"),
    Param("phi1", 3.7, 0.0, INF, lo_closed=True, unit="rad/s^2",
          doc="rho = phi1 + phi2 |x| + phi3 |xd|^2, constant part"),
    Param("phi2", 0.0, 0.0, INF, lo_closed=True, unit="1/s^2", doc="rho: gain of |x|"),
    Param("phi3", 0.61, 0.0, INF, lo_closed=True, unit="1/rad", doc="rho: gain of |xd|^2"),
    Param("e_min", 0.0, 0.0, INF, lo_closed=True, unit="rad",
          doc="floor on |e| in |e|^(-eta/2) (0: the paper's rule)"),
    Param("boundary_layer", 0.0, 0.0, INF, lo_closed=True,
          doc="phi > 0: sat(sigma / phi) for sign(sigma) in rho sign(sigma)"),
    Param("error_layer", 0.0, 0.0, INF, lo_closed=True, unit="rad",
          doc="eps > 0: sat(e / eps) for sign(e), the engine's input"),
)


def _signal(i):
    return fl.switching_signal(i.q, i.q_des, i.k)


def _surface(i):
    return fl.surface_and_powers(i.q, i.qd, i.q_des, i.qd_des, i.d_alpha, i.k)


def _torque(i, sigma, powers):
    tau = fl.torque(i.robot, i.q, i.qd, i.q_des, i.qd_des, i.qdd_des, i.d_1alpha, sigma,
                    powers, i.k)
    return tau, sigma, None


LAW = Law(name="foptsmc", title="predefined-time fractional-order terminal SMC (the paper)",
          params=PARAMS, order="alpha", signal=_signal, surface=_surface, torque=_torque,
          aux=len(fl.POWER_NAMES))
