"""Python reference simulation: the oracle the C loop is tested against.

Independent of ``csrc/`` in everything that is hand-written -- its own fractional
derivative (the direct full-memory Gruenwald-Letnikov sum, O(n) per sample), its own RK4
and LAPACK's solve -- while the equations come from the same CasADi functions of
``symbolic/`` that the C code is generated from (no second copy of the model or the law).
"""
from __future__ import annotations

import numpy as np

from . import _extras
from .errors import FoptsmcError

_functions = _extras.symbolic("functions", "the Python reference (backend='python')")

_NUMERIC = 7  # fop_status FOP_ERR_NUMERIC, as the C loop reports these failures


def _fail(t: float, what: str):
    raise FoptsmcError(f"reference: at t = {t:g}: {what}", _NUMERIC)


#: The plant's default runtime parameters: the disturbance scale 1.
PLANT_PARAMS = np.array([1.0])


def gl_weights(alpha: float, n: int) -> np.ndarray:
    """w_0 .. w_(n-1) of GL order alpha: w_0 = 1, w_k = w_(k-1) (1 - (alpha+1)/k)."""
    w = np.empty(n)
    w[0] = 1.0
    if n > 1:
        k = np.arange(1, n, dtype=np.float64)
        w[1:] = np.cumprod(1.0 - (alpha + 1.0) / k)
    return w


class FullMemoryGL:
    """D^alpha and D^(1+alpha) (by differencing) with the whole history, for up to
    ``n_max`` samples of ``channels`` signals."""

    def __init__(self, alpha: float, dt: float, channels: int, n_max: int):
        self.dt = dt
        self.scale = dt ** (-alpha)
        self.w = gl_weights(alpha, n_max)
        # Samples stored newest-first at the end of the row: rev[:, N-1-n] = x_n, so the
        # history of sample n is the contiguous slice rev[:, N-1-n:] against w[:n+1].
        self.rev = np.zeros((channels, n_max))
        self.n = 0
        self.y_prev = np.zeros(channels)

    def step(self, x) -> tuple[np.ndarray, np.ndarray]:
        n_max = self.w.size
        if self.n >= n_max:
            raise IndexError(f"FullMemoryGL sized for {n_max} samples")
        start = n_max - 1 - self.n
        self.rev[:, start] = x
        y = self.scale * (self.rev[:, start:] @ self.w[: self.n + 1])
        d1 = (y - self.y_prev) / self.dt
        self.y_prev = y
        self.n += 1
        return y, d1


class ReferencePlant:
    """M qdd = tau + v - h (eq. 3; for the PUMA Section 4's v = v_d + v_u), RK4 with ZOH.

    The plant function gives (M, force), solved here by LAPACK, or qdd itself (a URDF arm's
    generated forward dynamics, :func:`symbolic.functions.plant_outputs`), told apart by
    its number of outputs as in C."""

    def __init__(self, fns, disturbance_scale: float = 1.0):
        self._plant = fns["plant"]
        n_out = getattr(self._plant, "n_out", None)  # a casadi.Function (or a stand-in)
        self._forward = n_out is not None and n_out() == 1
        self._p = np.array([disturbance_scale])

    def acceleration(self, t, q, qd, tau) -> np.ndarray:
        if self._forward:
            qdd = np.asarray(self._plant(t, q, qd, tau, self._p)).ravel()
            if not np.all(np.isfinite(qdd)):
                _fail(t, "plant: the acceleration is not finite (inputs too large?)")
            return qdd
        m, force = self._plant(t, q, qd, tau, self._p)
        m, force = np.asarray(m), np.asarray(force).ravel()
        if not (np.all(np.isfinite(m)) and np.all(np.isfinite(force))):
            _fail(t, "plant: the acceleration is not finite (inputs too large?)")
        try:  # as in C: M must be positive definite (Cholesky), not merely invertible
            np.linalg.cholesky(m)
        except np.linalg.LinAlgError:
            _fail(t, "plant: the inertia matrix is not positive definite")
        qdd = np.linalg.solve(m, force)
        if not np.all(np.isfinite(qdd)):
            _fail(t, "plant: the acceleration is not finite (inputs too large?)")
        return qdd

    def rk4(self, t, q, qd, tau, h):
        k1q, k1v = qd, self.acceleration(t, q, qd, tau)
        k2q = qd + 0.5 * h * k1v
        k2v = self.acceleration(t + 0.5 * h, q + 0.5 * h * k1q, k2q, tau)
        k3q = qd + 0.5 * h * k2v
        k3v = self.acceleration(t + 0.5 * h, q + 0.5 * h * k2q, k3q, tau)
        k4q = qd + h * k3v
        k4v = self.acceleration(t + h, q + h * k3q, k4q, tau)
        return (q + h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q),
                qd + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v))


def _col(x) -> np.ndarray:
    return np.asarray(x).ravel()


class LawReference:
    """One law's step from its CasADi functions (``symbolic/law.py``): signal -> full-memory
    GL (laws with channels) -> [surface] -> torque, the state x updated to x_next -- the
    same sequence as the C controller, with the independent fractional sum."""

    def __init__(self, spec, p, dt: float, n: int, fns, nq: int):
        self._signal, self._surface = fns.get("signal"), fns.get("surface")
        self._torque = fns["torque"]
        self._p = np.asarray(p, dtype=float)
        self._dt = dt
        self._nq = nq
        self._frac = None
        if spec.order is not None:
            offset = [o for r, o, _ in spec.layout(nq) if r.name == spec.order][0]
            self._frac = FullMemoryGL(float(self._p[offset]), dt, spec.channels(nq), n)
        self.x = np.full(spec.state * nq, float(spec.state_init))
        self._applied = bool(getattr(spec, "applied_torque", False))
        self._empty = np.zeros(0)

    def applied(self, tau) -> None:
        """The torque the plant received (after limits): a law that estimates from its last
        torque keeps it in x[:n] (``applied_torque``), as fop_controller_set_applied_torque."""
        if self._applied:
            self.x[:self._nq] = tau

    def step(self, q, qd, q_des, qd_des, qdd_des):
        base = (q, qd, q_des, qd_des, qdd_des)
        if self._frac is not None:
            d_alpha, d_1alpha = self._frac.step(_col(self._signal(*base, self.x, self._p)))
        else:
            d_alpha = d_1alpha = self._empty
        stage = base + (d_alpha, d_1alpha, self.x, self._p, self._dt)
        if self._surface is not None:
            sigma, aux = self._surface(*stage)
            tau, _, x_next = self._torque(*stage, sigma, aux)
        else:
            tau, sigma, x_next = self._torque(*stage, np.zeros(self._nq), self._empty)
        self.x = _col(x_next)
        return _col(tau), _col(sigma)


def law_functions(law, robot):
    """The CasADi functions of ``law`` (a :class:`foptsmc.Law`) for ``robot``."""
    spec = law.spec
    if robot is None or (robot.name == "puma560" and robot.key == "builtin" and law.is_builtin):
        return spec, _functions.puma560_law_functions(spec.name)
    return spec, _functions.law_functions(spec, robot.model, f"fopgen_{robot.name}_")


def simulate(controller: str, params, dt: float, n: int, q0, qd0, substeps: int = 1,
             progress=None, robot=None, trajectory=None, io=None,
             disturbance_scale: float = 1.0, plant_robot=None,
             log_every: int = 1) -> dict[str, np.ndarray]:
    """Closed loop, n samples t_k = k dt, for ``robot`` (a :class:`foptsmc.Robot`, default
    the PUMA 560) on ``trajectory`` (``t -> (q_d, qd_d, qdd_d)``, default the paper's),
    with the loop options ``io`` (:class:`foptsmc.loop_io.LoopIO`: torque limits, noise,
    quantisation), the plant's disturbance scale and a plant robot (model error).

    Same sampling convention as ``fop_loop_run``: sample k logs the state at t_k and the
    torque held over [t_k, t_k + dt); every ``log_every``-th sample is returned;
    ``saturated`` counts, per joint, the samples whose command exceeded its limit.
    """
    if robot is None:
        fns, nq = _functions.puma560_functions(), 3
    else:
        fns, nq = robot.functions, robot.n
    if trajectory is None:
        paper = _functions.get("paper_trajectory")
        trajectory = lambda t: tuple(_col(v) for v in paper(t))  # noqa: E731
    if io is None:
        from .loop_io import LoopIO
        io = LoopIO.from_options(nq)
    plant_fns = fns if plant_robot is None else plant_robot.functions
    from .controller import param_vector, resolve_law
    from .robot import resolve as resolve_robot
    law = resolve_law(controller)
    spec, law_fns = law_functions(law, robot)
    ctl = LawReference(spec, param_vector(params, resolve_robot(robot)), dt, n, law_fns, nq)
    plant = ReferencePlant(plant_fns, disturbance_scale)
    rng = io.source()
    names = ("q", "qd", "q_des", "qd_des", "e", "tau", "sigma", "tau_command")
    out = {name: np.zeros((n, nq)) for name in names}
    out["t"] = np.arange(n) * dt
    saturated = np.zeros(nq)
    q, qd = np.array(q0, dtype=float), np.array(qd0, dtype=float)
    h = dt / substeps
    for k in range(n):
        q_des, qd_des, qdd_des = (_col(v) for v in trajectory(out["t"][k]))
        if not (np.all(np.isfinite(q_des)) and np.all(np.isfinite(qd_des))
                and np.all(np.isfinite(qdd_des))):
            _fail(out["t"][k], "the trajectory is not finite")
        q_meas, qd_meas = io.measure(q, qd, rng)
        with np.errstate(all="ignore"):  # overflow is detected below, as in C
            command, sigma = ctl.step(q_meas, qd_meas, q_des, qd_des, qdd_des)
        if not (np.all(np.isfinite(command)) and np.all(np.isfinite(sigma))):
            _fail(out["t"][k], "fop_controller_step: the law produced a non-finite torque")
        tau, sat = io.apply_limit(command)
        if np.any(sat) and hasattr(ctl, "applied"):
            ctl.applied(tau)
        saturated += sat
        out["q"][k], out["qd"][k], out["q_des"][k], out["qd_des"][k] = q, qd, q_des, qd_des
        out["e"][k], out["tau"][k], out["sigma"][k] = q - q_des, tau, sigma
        out["tau_command"][k] = command
        if k + 1 < n:
            for j in range(substeps):
                with np.errstate(all="ignore"):
                    q, qd = plant.rk4(out["t"][k] + j * h, q, qd, tau, h)
                if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
                    _fail(out["t"][k] + j * h, "plant: the integrated state is not finite")
        if progress is not None:
            progress.update(1)
    if log_every > 1:
        out = {name: v[::log_every] for name, v in out.items()}
    out["saturated"] = saturated
    return out
