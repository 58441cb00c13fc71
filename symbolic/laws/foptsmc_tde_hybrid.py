"""FoPtSMC with the model and a time-delay estimate of what the model misses: the paper's
law (eq. 10) plus the residual of the last period,

    tau(k) = M(q) u(k) + h(q, qd) + H_res(k),
    H_res(k) = tau(k-1) - [M(q(k-1)) qdd_hat(k-1) + h(q(k-1), qd(k-1))],
    qdd_hat(k-1) = (qd(k) - qd(k-1)) / dt          (optionally low-passed),

so H_res(k) is the torque the model did not explain over the last period: unmodelled
friction, a payload, armature or damping the model lacks (the hybrid of time-delay control
with a nominal model; see the notes of :mod:`symbolic.laws.foptsmc_tde`).  It needs no
M_bar: the estimate's error contracts with I - M(q)^-1 M_model(q), which is small when the
model is close.  tau(k-1) is the applied torque (after the loop's limits), as in
``foptsmc_tde``; H_res(0) = 0.  Limits: ``tau_max``/``v_max`` of
:mod:`symbolic.actuator_limits` (off by default).

State per joint: tau(k-1), q(k-1), qd(k-1), the filtered qdd_hat, and a started flag.
"""
import casadi as ca

from .. import actuator_limits as al
from .. import foptsmc_law as fl
from ..law import Law
from . import foptsmc as paper
from . import foptsmc_tde as tde

PARAMS = paper.PARAMS + tuple(p for p in tde.TDE_PARAMS if p.name == "accel_filter") \
    + tde.LIMIT_PARAMS
STATE = 5


def _torque(i, sigma, powers, limits=True):
    n = i.n
    tau_prev, q_prev, qd_prev, filt_prev, started = (i.x[j * n:(j + 1) * n]
                                                      for j in range(STATE))
    qdd_hat = tde.acceleration_estimate(i, qd_prev, filt_prev)
    explained = i.robot.inverse_dynamics(q_prev, qd_prev, qdd_hat)
    h_res = ca.if_else(started > 0, tau_prev - explained, 0)
    if limits:
        u_nom, u_full = (tde.protect(i, u) for u in tde.bracket(i, sigma, powers))
        # M is not diagonal: the torques of both brackets; with the bound off (lambda = 1)
        # the torque is the full one itself.
        tau = al.scale_reaching(i.robot.inverse_dynamics(i.q, i.qd, u_nom) + h_res,
                                i.robot.inverse_dynamics(i.q, i.qd, u_full) + h_res,
                                i.k["tau_max"])
    else:  # both off: protect returns u, scale_reaching the full torque
        _, u_full = tde.bracket(i, sigma, powers)
        tau = i.robot.inverse_dynamics(i.q, i.qd, u_full) + h_res
    x_next = ca.vertcat(tau, i.q, i.qd, ca.if_else(started > 0, qdd_hat, 0), ca.DM.ones(n))
    return tau, sigma, x_next


def _torque_plain(i, sigma, powers):
    """The torque with the limit options off (tau_max = v_max = 0), one Newton-Euler pass
    fewer: the controller's stage while they are, bit for bit the full one's result there."""
    return _torque(i, sigma, powers, limits=False)


LAW = Law(name="foptsmc_tde_hybrid", title="FoPtSMC on the model plus a time-delay estimate "
          "of its residual", params=PARAMS, order="alpha", signal=paper._signal,
          surface=paper._surface, torque=_torque, aux=len(fl.POWER_NAMES), state=STATE,
          state_init=0.0, state_doc="tau(k-1), q(k-1), qd(k-1), filtered qdd_hat, started",
          applied_torque=True, plain_torque=_torque_plain, plain_when_zero=al.ROWS)
