"""FoPtSMC with time-delay estimation (TDE), for arms whose dynamics are not known: the
paper's sliding surface (eq. 6) and bracket u of eq. (10), with the model M(q) u + h(q, qd)
replaced by

    tau(k) = M_bar u(k) + H_hat(k),   H_hat(k) = tau(k-1) - M_bar qdd_hat(k-1),
    qdd_hat(k-1) = (qd(k) - qd(k-1)) / dt          (optionally low-passed)

(time-delay control: Youcef-Toumi & Ito 1990, Hsia & Gao 1990; with sliding modes: Jin,
Lee, Chang & Choi, IEEE TIE 55(1) 2008; Baek, Jin & Han, IEEE TIE 63(6) 2016).  M_bar is a
constant diagonal, chosen from a nominal model (the controller's) before the run; the law
evaluates no M(q) and no h(q, qd) at run time.  Which M_bar:

* ``m_bar`` > 0 (one per joint): that one;
* else ``m_bar_scale`` = K > 0: K diag(M(q_home)) of the controller's model;
* else (both 0, the defaults): in Python, the per-joint M_bar = diag(k_i d_i) of
  :func:`foptsmc.mbar.default_mbar` -- the diagonal with the best worst-case contraction
  of the TDE condition 0 < M_bar < 2 M(q) over the model's position limits (eq. W of
  :mod:`foptsmc.mbar`) -- computed at create and passed as ``m_bar``; a C program that
  passes both 0 gets FALLBACK_SCALE diag(M(q_home)) (0.25, the first default: not admissible
  on every arm; print the per-joint one with ``foptsmc mbar``).

qdd_hat(k-1) is the mean acceleration over the last period, the one tau(k-1) produced under
the zero-order hold, so H_hat(k) is H over the last period; tau(k-1) is the torque the
actuators applied (the loop reports it after its torque limits: a clipped command would
otherwise be taken as applied, and H_hat would wind up by the clipped part each sample).
The first sample has no history: H_hat(0) = 0.

``accel_filter`` = T_f > 0 low-passes qdd_hat (first order, y += dt / (T_f + dt) (x - y)):
it divides high-frequency measurement noise by about 1 + 2 pi f T_f at frequency f and
delays the estimate by about T_f, which the TDE error bound pays for as a larger effective
delay (Jin et al. 2008, sec. III).  Limits: ``tau_max``/``v_max`` of
:mod:`symbolic.actuator_limits` (off by default).

State per joint: tau(k-1), qd(k-1), the filtered qdd_hat, and a started flag.
"""
import math

import casadi as ca

from .. import actuator_limits as al
from .. import foptsmc_law as fl
from ..law import Law, Param
from . import foptsmc as paper

INF = math.inf

TDE_PARAMS = (
    Param("m_bar", 0.0, 0.0, INF, lo_closed=True, per_joint=True, unit="kg m^2",
          doc="TDE inertia M_bar (diagonal); 0: m_bar_scale diag(M(q_home))"),
    Param("m_bar_scale", 0.0, 0.0, INF, lo_closed=True,
          doc="M_bar = m_bar_scale diag(M(q_home)) where m_bar = 0; 0: Python passes "
              "foptsmc.mbar.default_mbar, C takes 0.25"),
    Param("accel_filter", 0.0, 0.0, INF, lo_closed=True, unit="s",
          doc="time constant of the low-pass on qdd_hat (0: none)"),
)
LIMIT_PARAMS = (
    Param("tau_max", 0.0, 0.0, INF, lo_closed=True, per_joint=True, unit="N m",
          doc="bounded reaching: |tau| <= tau_max by scaling the reaching terms (0: off)"),
    Param("v_max", 0.0, 0.0, INF, lo_closed=True, per_joint=True, unit="rad/s",
          doc="speed protection: acceleration clamped to keep |qd| <= v_max (0: off)"),
    Param("v_horizon", 0.05, 0.0, INF, unit="s", doc="speed protection's horizon"),
)
PARAMS = paper.PARAMS + TDE_PARAMS + LIMIT_PARAMS
STATE = 4


def home_inertia(robot) -> ca.DM:
    """diag(M(q_home)) of the controller's model, a constant of the generated code."""
    q = ca.SX.sym("q", robot.n)
    mass = ca.Function("mass", [q], [ca.densify(robot.mass(q))])
    return ca.diag(mass(ca.DM(list(robot.home_pose()))))


#: M_bar = FALLBACK_SCALE diag(M(q_home)) where m_bar = 0 and m_bar_scale = 0 (a C caller's
#: defaults; Python callers get foptsmc.mbar.default_mbar instead).
FALLBACK_SCALE = 0.25


def m_bar(i):
    """The M_bar diagonal: m_bar where given (> 0), else m_bar_scale diag(M(q_home)), else
    FALLBACK_SCALE diag(M(q_home))."""
    scale = ca.if_else(i.k["m_bar_scale"] > 0, i.k["m_bar_scale"], FALLBACK_SCALE)
    return ca.if_else(i.k["m_bar"] > 0, i.k["m_bar"], scale * home_inertia(i.robot))


def history(i):
    """(tau_prev, qd_prev, qdd_filtered_prev, started) from the state x."""
    n = i.n
    return tuple(i.x[j * n:(j + 1) * n] for j in range(STATE))


def acceleration_estimate(i, qd_prev, filt_prev):
    """qdd_hat over the last period, low-passed when accel_filter > 0."""
    raw = (i.qd - qd_prev) / i.dt
    tf = i.k["accel_filter"]
    gain = i.dt / (tf + i.dt)
    return ca.if_else(tf > 0, filt_prev + gain * (raw - filt_prev), raw)


def bracket(i, sigma, powers):
    """(u_nom, u_full) of eq. (10) (:func:`symbolic.foptsmc_law.bracket`)."""
    return fl.bracket(i.n, i.q, i.qd, i.q_des, i.qd_des, i.qdd_des, i.d_1alpha, sigma, powers,
                      i.k)


def protect(i, u):
    """Speed protection of the commanded acceleration (off with v_max = 0)."""
    return al.velocity_barrier(u, i.qd, i.k["v_max"], i.k["v_horizon"])


def _torque(i, sigma, powers, limits=True):
    tau_prev, qd_prev, filt_prev, started = history(i)
    mb = m_bar(i)
    qdd_hat = acceleration_estimate(i, qd_prev, filt_prev)
    h_hat = ca.if_else(started > 0, tau_prev - mb * qdd_hat, 0)
    u_nom, u_full = bracket(i, sigma, powers)
    if limits:
        # The torque is affine in u with a diagonal M_bar: lambda from the torques, applied
        # to u.
        lam = al.reaching_scale(mb * u_nom + h_hat, mb * u_full + h_hat, i.k["tau_max"])
        u = protect(i, al.blend(u_nom, u_full, lam))
    else:
        u = u_full  # what blend (lambda = 1) and protect (v_max = 0) return with both off
    tau = mb * u + h_hat
    x_next = ca.vertcat(tau, i.qd, ca.if_else(started > 0, qdd_hat, 0), ca.DM.ones(i.n))
    return tau, sigma, x_next


def _torque_plain(i, sigma, powers):
    """The torque with the limit options off (tau_max = v_max = 0): the controller's stage
    while they are, bit for bit the full one's result there."""
    return _torque(i, sigma, powers, limits=False)


LAW = Law(name="foptsmc_tde", title="FoPtSMC with time-delay estimation (no model at run time)",
          params=PARAMS, order="alpha", signal=paper._signal, surface=paper._surface,
          torque=_torque, aux=len(fl.POWER_NAMES), state=STATE, state_init=0.0,
          state_doc="tau(k-1), qd(k-1), filtered qdd_hat, started", applied_torque=True,
          plain_torque=_torque_plain, plain_when_zero=al.ROWS)
