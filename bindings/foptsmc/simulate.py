"""Closed-loop simulation, for any robot and trajectory (default: the paper's scenario):
in C (one call) or in the Python reference."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import check_memory, integer, positive_dt, real_scalar, show, vector
from .controller import checked_params, create_c_controller
from .errors import InvalidInputError, check_create
from . import _layout
from .robot import resolve as resolve_robot
from .trajectory import Trajectory

#: The C loop's limit on RK4 substeps per controller period (fop_loop_run checks it too).
MAX_SUBSTEPS = int(lib.FOP_MAX_SUBSTEPS)

LOGGED = ("q", "qd", "q_des", "qd_des", "e", "tau", "sigma")


@dataclasses.dataclass
class SimulationResult:
    """Time series of one run: ``t`` (N,), the others (N, n); sample k holds the state at
    t_k = k dt and the torque applied over [t_k, t_k + dt)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_des: np.ndarray
    qd_des: np.ndarray
    e: np.ndarray
    tau: np.ndarray
    sigma: np.ndarray
    controller: str
    backend: str
    dt: float
    params: object
    robot: str = "puma560"
    trajectory: str = "paper"

    def max_abs_error_after(self, t0: float) -> float:
        """max |e_i(t)| over joints and t >= t0 (rad)."""
        mask = self.t >= t0
        return float(np.max(np.abs(self.e[mask]))) if mask.any() else float("nan")


def _samples(t_final: float, dt: float) -> int:
    t_final = real_scalar(t_final, "t_final", finite=False)
    if not math.isfinite(t_final) or t_final < 0:
        raise InvalidInputError(f"t_final = {t_final!r} must be finite and >= 0")
    cfg = ffi.new("fop_loop_config *")
    cfg.t_final = t_final
    n = lib.fop_loop_samples(cfg, dt)
    if n < 0:
        raise InvalidInputError(f"t_final / dt = {t_final / dt:g} samples is too many")
    return int(n)


def log_bytes(samples: int, nq: int) -> int:
    """Bytes of the logged arrays of a run: t and the seven (samples, nq) series."""
    return samples * (1 + len(LOGGED) * nq) * 8


def initial_state(robot, trajectory, q0, qd0):
    """(q0, qd0): the given values, or the paper's x(0) = x_d(0) - 0.2 rad per joint and
    xd(0) = 0 (for the paper's scenario: (-0.2, -0.2, -0.2), 0)."""
    n = robot.n
    if q0 is None and trajectory.kind == "paper":
        q0 = _layout.PAPER_Q0  # Table 1, exactly (symbolic/scenario.py)
    elif q0 is None:
        q0 = trajectory.evaluate(0.0)[0] - 0.2
    if qd0 is None:
        qd0 = np.zeros(n)
    return vector(q0, "q0", n), vector(qd0, "qd0", n)


def simulate(controller: str = "foptsmc", backend: str = "c", t_final: float = 10.0,
             dt: float = 1e-4, q0=None, qd0=None, params=None,
             substeps: int = 1, fractional: dict | None = None,
             progress: bool = False, robot=None, trajectory=None) -> SimulationResult:
    """Run one closed loop and return the logged time series.

    Defaults are the paper's scenario (Section 4): the PUMA 560, the paper's trajectory,
    x(0) = (-0.2, -0.2, -0.2) rad, xd(0) = 0.  ``robot``: a :class:`Robot` or a built-in name
    (``"puma560"``, ``"ur5"``, ``"panda"``); ``trajectory``: a :class:`Trajectory` (default:
    the robot's, :meth:`Robot.default_trajectory`); ``q0`` default: 0.2 rad below the
    trajectory's start.

    ``backend="c"``: the whole run is one call into the C loop (``fop_loop_run``); it is
    not interruptible -- Ctrl-C takes effect when the call returns.  Its cost is bounded
    before it starts (at most ``FOP_MAX_SUBSTEPS`` RK4 substeps per sample and 8 GiB of
    logs): about 1.3 us x samples x substeps for the PUMA 560 on a 2-core VM, so a 10 s run
    at 10 kHz takes 0.14 s; split longer studies into several calls.
    ``backend="python"``: the reference simulation of :mod:`foptsmc.reference` (full-memory
    fractional derivative; minutes-scale for 10 s -- it is the oracle, not the product).
    """
    dt = positive_dt(dt)
    if backend not in ("c", "python"):
        raise InvalidInputError(f"backend = {show(backend)} must be 'c' or 'python'")
    robot = resolve_robot(robot)
    if trajectory is None:
        trajectory = robot.default_trajectory()
    if not isinstance(trajectory, Trajectory):
        raise InvalidInputError(f"trajectory must be a foptsmc.Trajectory, got "
                                f"{type(trajectory).__name__}")
    if trajectory.n != robot.n:
        raise InvalidInputError(f"the trajectory has {trajectory.n} joints, the robot "
                                f"{robot.name} {robot.n}")
    q0, qd0 = initial_state(robot, trajectory, q0, qd0)
    if isinstance(substeps, (bool, np.bool_)) or not isinstance(substeps, (int, np.integer)) \
            or not 1 <= substeps <= MAX_SUBSTEPS:
        raise InvalidInputError(f"substeps = {show(substeps)} must be an integer in "
                                f"[1, {MAX_SUBSTEPS}] (FOP_MAX_SUBSTEPS)")
    substeps = integer(substeps, "substeps", 1, MAX_SUBSTEPS)
    n = _samples(t_final, dt)
    nq = robot.n
    # Refuse before allocating: the logged arrays (and, in the reference, the full-memory
    # history and weights of the fractional sum).
    need = log_bytes(n, nq) + (n * (nq + 1) * 8 if backend == "python" else 0)
    check_memory(need, f"simulate(t_final={t_final!r}, dt={dt!r}): {n} samples of "
                 f"{nq} joints")
    if backend == "c":
        ptr, params = create_c_controller(controller, params, dt, fractional, robot)
        out = {name: np.zeros((n, nq)) for name in LOGGED}
        t = np.zeros(n)
        cfg = ffi.new("fop_loop_config *")
        lib.fop_loop_config_default(cfg)
        cfg.t_final, cfg.substeps = float(t_final), substeps
        for i in range(nq):
            cfg.q0[i], cfg.qd0[i] = q0[i], qd0[i]
        cfg.trajectory = trajectory._ptr
        log = ffi.new("fop_log *")
        log.capacity = n
        log.t = as_ptr(t)
        for name in LOGGED:
            setattr(log, name, as_ptr(out[name]))
        plant = ffi.new("fop_plant **")
        check_create(lib.fop_plant_create_for(robot._ptr, plant))
        plant_ptr = ffi.gc(plant[0], lib.fop_plant_destroy)
        written = ffi.new("long long *")
        check_create(lib.fop_loop_run(ptr, plant_ptr, cfg, log, written))
    elif backend == "python":
        from . import reference  # the oracle: loads CasADi

        params = checked_params(controller, params)
        if fractional:
            raise InvalidInputError("the Python reference always uses the full-memory sum; "
                                    "'fractional' applies to backend='c' only")
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=n, desc=f"python reference ({controller})", unit="step")
        try:
            out = reference.simulate(controller, params, dt, n, q0, qd0, int(substeps), bar,
                                     robot=robot, trajectory=trajectory.reference_evaluator())
        finally:
            if bar is not None:
                bar.close()
        t = out.pop("t")
    else:
        raise InvalidInputError(f"backend = {show(backend)} must be 'c' or 'python'")
    return SimulationResult(t=t, controller=controller, backend=backend, dt=dt,
                            params=params, robot=robot.name, trajectory=trajectory.kind,
                            **{k: out[k] for k in LOGGED})
