"""The comparison controller, a restatement of the paper's ref. 31
(:mod:`symbolic.baseline_law`, not the original): the engine differentiates sign(s); the
adaptive gain khat is the law state, khat_next = khat + dt khat_dot (forward Euler at the
controller rate), khat(0) = 0.
"""
import math

from .. import baseline_law as bl
from ..law import Law, Param

INF = math.inf

PARAMS = (
    Param("k1", 1.0, 0.0, INF, doc="manifold gain of sig(e)^g1"),
    Param("k2", 0.2, 0.0, INF, doc="manifold gain of sig(edot)^g2"),
    Param("g1", 1.8, 1.0, INF, greater_than="g2", doc="manifold exponent of e (g1 > g2)"),
    Param("g2", 1.5, 1.0, 2.0, doc="manifold exponent of edot (1 < g2 < 2)"),
    Param("kappa0", 0.5, 0.0, INF, lo_closed=True, doc="fixed switching gain"),
    Param("kappa1", 5.0, 0.0, INF, unit="1/s^2", doc="linear reaching gain of s"),
    Param("rho_a", 5.0, 0.0, INF, lo_closed=True, doc="adaptation rate of khat"),
    Param("alpha", 0.01, 0.0, 1.0, doc="fractional order of D^alpha sign(s)"),
)


def _signal(i):
    return bl.switching_signal(i.q, i.qd, i.q_des, i.qd_des, i.k)


def _torque(i, _sigma, _aux):
    tau, s, khat_dot = bl.control_law(i.robot, i.q, i.qd, i.q_des, i.qd_des, i.qdd_des,
                                      i.d_alpha, i.x, i.k)
    return tau, s, i.x + i.dt * khat_dot


LAW = Law(name="baseline", title="adaptive fractional-order NFTSMC (restated ref. 31)",
          params=PARAMS, order="alpha", signal=_signal, torque=_torque, state=1,
          state_init=0.0, state_doc="the adaptive gain")
