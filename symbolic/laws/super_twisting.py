"""Super-twisting (second-order sliding mode) on the paper's fractional surface.

Surface: sigma of eq. (6), sigma = a1 sig(e)^(1+eta/2) + a2 sig(e)^(1-eta/2) + a3 D^alpha
sign(e) + edot (the engine differentiates sign(e)).  The law cancels the known part of
sigma' (the terms of eq. 10's bracket without FoPtSMC's reaching law) and adds the
super-twisting algorithm (Levant 1993) in place of rho sign(sigma) + b1 sig^(1+mu/2) +
b2 sig^(1-mu/2):

    tau = h + M ( qdd_d - a1 (1+eta/2) |e|^(eta/2) edot - a2 (1-eta/2) |e|^(-eta/2) edot
                  - a3 D^(1+alpha) sign(e) - k1 |sigma|^(1/2) sign(sigma) + v )
    v' = -k2 sign(sigma)     (law state v, v_next = v - dt k2 sign(sigma), v(0) = 0)

The super-twisting part is continuous (the discontinuity is integrated in v); the
fractional term a3 D^(1+alpha) sign(e) of sigma' (as in FoPtSMC) still gives an impulse
whenever sign(e) flips, which ``error_layer`` (sat(e / eps) as the engine's input, as
FoPtSMC's option) smooths.  With the exact model the
closed loop is sigma' = -k1 |sigma|^(1/2) sign(sigma) + v + d(t), d = M^-1 (v_u + v_d) the
plant's uncertainty as an acceleration.  If |d'(t)| <= L, sigma = sigma' = 0 is reached in
finite time when (Moreno & Osorio 2012, a strict Lyapunov function for the algorithm):

    k2 > L,    k1^2 >= 4 L (k2 + L) / (k2 - L)

(the classical sufficient condition of Levant's 1993 paper has the same form).  On the
paper's scenario L was measured along the FoPtSMC closed loop (finite differences of d every
1 ms, docs/contributing-laws.md): |d'| <= 2.1 rad/s^3 after the first 0.5 s (up to 66
during FoPtSMC's initial transient, driven by its own accelerations).  With L = 2.5 the
defaults k2 = 6 > L and k1 = 10 (k1^2 = 100 >= 4 L (k2 + L) / (k2 - L) = 24.3) satisfy the
condition with margin.
"""
import math

from .. import foptsmc_law as fl
from ..law import Law, Param

INF = math.inf

PARAMS = (
    Param("a1", 6.0, 0.0, INF, doc="surface gain of sig(e)^(1+eta/2) (eq. 6)"),
    Param("a2", 6.0, 0.0, INF, doc="surface gain of sig(e)^(1-eta/2) (eq. 6)"),
    Param("a3", 0.0002, 0.0, INF, doc="surface gain of D^alpha sign(e) (eq. 6)"),
    Param("eta", 0.3, 0.0, 1.0, doc="exponent of the surface (eq. 6)"),
    Param("alpha", 0.01, 0.0, 1.0, doc="fractional order of D^alpha (eq. 6)"),
    Param("e_min", 0.0, 0.0, INF, lo_closed=True, unit="rad",
          doc="floor on |e| in |e|^(-eta/2) (0: the paper's rule)"),
    Param("k1", 10.0, 0.0, INF, unit="rad^0.5/s^1.5",
          doc="super-twisting gain of |sigma|^(1/2) sign(sigma)"),
    Param("k2", 6.0, 0.0, INF, unit="rad/s^3",
          doc="super-twisting integral gain (v' = -k2 sign(sigma))"),
    Param("error_layer", 0.0, 0.0, INF, lo_closed=True, unit="rad",
          doc="eps > 0: sat(e / eps) for sign(e), the engine's input"),
)


def _signal(i):
    return fl.switching_signal(i.q, i.q_des, i.k)


def _torque(i, _sigma, _aux):
    k = i.k
    e, edot = i.e, i.edot
    eta = k["eta"]
    pe = fl.Powers(e, eta / 2)
    sigma = fl.sliding_surface(e, edot, i.d_alpha, k, pe)
    sign_sigma = fl.ca.sign(sigma)
    root = fl.power(fl.ca.fabs(sigma), 0.5)
    bracket = (i.qdd_des
               - k["a1"] * (1 + eta / 2) * pe.p * edot
               - k["a2"] * (1 - eta / 2) * fl.singular_factor(pe, eta, k["e_min"]) * edot
               - k["a3"] * i.d_1alpha
               - k["k1"] * root * sign_sigma + i.x)
    tau = i.robot.inverse_dynamics(i.q, i.qd, bracket)
    return tau, sigma, i.x - i.dt * (k["k2"] * sign_sigma)


LAW = Law(name="super_twisting", title="super-twisting on the fractional surface (eq. 6)",
          params=PARAMS, order="alpha", signal=_signal, torque=_torque, state=1,
          state_doc="the super-twisting integral v")
