"""Closed-loop simulation, for any robot and trajectory (default: the paper's scenario):
in C (one call) or in the Python reference."""
from __future__ import annotations

import dataclasses
import math
import os

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import check_memory, integer, positive_dt, real_scalar, show, vector
from .controller import checked_params, create_c_controller
from .errors import InvalidInputError, check_create
from .loop_io import LoopIO
from .loop_options import UNSET, LoopOptions, ResolvedLoopOptions
from . import _layout, guarantee as _guarantee
from .robot import resolve as resolve_robot
from .trajectory import Trajectory

#: The C loop's limit on RK4 substeps per controller period (fop_loop_run checks it too).
MAX_SUBSTEPS = int(lib.FOP_MAX_SUBSTEPS)

LOGGED = ("q", "qd", "q_des", "qd_des", "e", "tau", "sigma", "tau_command")


@dataclasses.dataclass
class SimulationResult:
    """Time series of one run: ``t`` (N,), the others (N, n); sample k holds the state at
    t_k = k dt and the torque applied over [t_k, t_k + dt) (every ``log_every``-th sample
    of the run is logged).

    ``tau`` is the torque the plant received, ``tau_command`` the controller's command
    (equal without torque limits); ``saturation[i]`` is the fraction of all the run's
    samples (logged or not) at which joint i's command exceeded its limit.  ``seed`` is the
    noise seed (the one given, or the one drawn when there is noise and none was given);
    ``options`` the scenario options of the run."""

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
    tau_command: np.ndarray | None = None
    saturation: np.ndarray | None = None
    seed: int | None = None
    log_every: int = 1
    plant: str | None = None
    options: dict = dataclasses.field(default_factory=dict)
    #: FoPtSMC runs (foptsmc, foptsmc_tde, foptsmc_tde_hybrid): did the predefined-time
    #: guarantee hold (foptsmc.guarantee.Guarantee: ``held`` and per-joint fields); None for
    #: the other laws, and then ``guarantee_reason`` says why (guarantee.reason_none).
    guarantee: object = None
    guarantee_reason: str | None = None
    #: The run's :class:`foptsmc.loop_options.ResolvedLoopOptions` (the loop options as
    #: given, ``.options``, and as resolved against the robot: limits, plant, seed).
    loop_options: object = None

    def max_abs_error_after(self, t0: float) -> float:
        """max |e_i(t)| over joints and t >= t0 (rad); NaN if no sample has t >= t0.
        ``t0``: a real number (not NaN)."""
        t0 = real_scalar(t0, "t0", finite=False)
        if math.isnan(t0):
            raise InvalidInputError("t0 is NaN")
        mask = self.t >= t0
        return float(np.max(np.abs(self.e[mask]))) if mask.any() else float("nan")


def _samples(t_final: float, dt: float, log_every: int = 1) -> tuple[int, int]:
    """(samples of the run, samples logged)."""
    t_final = real_scalar(t_final, "t_final", finite=False)
    if not math.isfinite(t_final) or t_final < 0:
        raise InvalidInputError(f"t_final = {t_final!r} must be finite and >= 0")
    cfg = ffi.new("fop_loop_config *")
    lib.fop_loop_config_default(cfg)
    cfg.t_final = t_final
    cfg.log_every = log_every
    n = lib.fop_loop_steps(cfg, dt)
    if n < 0:
        raise InvalidInputError(f"t_final / dt = {t_final / dt:g} samples is too many")
    return int(n), int(lib.fop_loop_samples(cfg, dt))


def log_bytes(samples: int, nq: int) -> int:
    """Bytes of the logged arrays of a run: t and the (samples, nq) series."""
    return samples * (1 + len(LOGGED) * nq) * 8


def initial_state(robot, trajectory, q0, qd0):
    """(q0, qd0): the given values; for a smooth start, the state it starts from; else the
    paper's x(0) = x_d(0) - 0.2 rad per joint and xd(0) = 0 (for the paper's scenario:
    (-0.2, -0.2, -0.2), 0)."""
    n = robot.n
    if trajectory.kind == "smooth_start":
        q0 = trajectory._data["q0"] if q0 is None else q0
        qd0 = trajectory._data["qd0"] if qd0 is None else qd0
    if q0 is None and trajectory.kind == "paper":
        q0 = _layout.PAPER_Q0  # Table 1, exactly (symbolic/scenario.py)
    elif q0 is None:
        q0 = trajectory.evaluate(0.0)[0] - 0.2
    if qd0 is None:
        qd0 = np.zeros(n)
    return vector(q0, "q0", n), vector(qd0, "qd0", n)


def max_run_steps() -> int:
    """Cap on samples x substeps of one ``simulate`` call in C: FOPTSMC_MAX_RUN_STEPS, or
    10^9 (a call cannot be interrupted; :class:`foptsmc.Loop` runs any length in chunks)."""
    text = os.environ.get("FOPTSMC_MAX_RUN_STEPS")
    if not text:
        return 10**9
    try:
        value = int(float(text))
    except (ValueError, OverflowError):
        raise InvalidInputError(f"FOPTSMC_MAX_RUN_STEPS = {text!r} must be a number") from None
    if value <= 0:
        raise InvalidInputError(f"FOPTSMC_MAX_RUN_STEPS = {text!r} must be positive")
    return value


def _plant_robot(plant, robot):
    if plant is None:
        return robot
    from .mujoco_plant import MujocoPlant
    if isinstance(plant, MujocoPlant):  # joint names are checked when it is created
        return plant
    plant = resolve_robot(plant)
    if plant.n != robot.n:
        raise InvalidInputError(f"the plant {plant.name} has {plant.n} joints, the "
                                f"controller's robot {robot.name} {robot.n}")
    return plant


@dataclasses.dataclass
class Scenario:
    """The checked inputs of one closed-loop run (see :func:`simulate`): the task (robot,
    trajectory, initial state) and the loop options resolved against the robot
    (``loop``, a :class:`foptsmc.loop_options.ResolvedLoopOptions`)."""

    dt: float
    t_final: float
    robot: object
    plant: object
    trajectory: Trajectory
    q0: np.ndarray
    qd0: np.ndarray
    substeps: int
    log_every: int
    disturbance_scale: float
    io: LoopIO
    steps: int      # samples of the run
    samples: int    # samples logged
    loop: ResolvedLoopOptions | None = None

    @property
    def fractional(self) -> dict | None:
        return None if self.loop is None else self.loop.fractional

    def options(self) -> dict:
        io = self.io
        return {"torque_limit": None if io.torque_limit is None else io.torque_limit.tolist(),
                "disturbance_scale": self.disturbance_scale,
                "noise_std_q": None if not io.noisy else io.noise_std_q.tolist(),
                "noise_std_qd": None if not io.noisy else io.noise_std_qd.tolist(),
                "quantization": None if io.quantum_q is None else io.quantum_q.tolist()}

    def c_config(self):
        """(cdata fop_loop_config, buffers it points to: keep them alive)."""
        cfg = ffi.new("fop_loop_config *")
        lib.fop_loop_config_default(cfg)
        cfg.t_final, cfg.substeps, cfg.log_every = self.t_final, self.substeps, self.log_every
        for i in range(self.robot.n):
            cfg.q0[i], cfg.qd0[i] = self.q0[i], self.qd0[i]
        cfg.trajectory = self.trajectory._ptr
        keep = [self.trajectory]
        self.io.fill_c(cfg.io, keep)
        return cfg, keep


def scenario(robot, trajectory, q0, qd0, options: LoopOptions) -> Scenario:
    """Check and complete the task of a run (robot, trajectory: default the robot's, q0,
    qd0: see :func:`initial_state`) and resolve ``options`` against the robot, once."""
    if not isinstance(options, LoopOptions):
        raise InvalidInputError(f"options must be a foptsmc.LoopOptions, got "
                                f"{type(options).__name__}")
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
    loop = options.resolve(robot)
    return Scenario(dt=options.dt, t_final=options.t_final, robot=robot, plant=loop.plant,
                    trajectory=trajectory, q0=q0, qd0=qd0, substeps=options.substeps,
                    log_every=options.log_every,
                    disturbance_scale=options.disturbance_scale, io=loop.io,
                    steps=loop.steps, samples=loop.samples, loop=loop)


def prepare(dt, t_final, q0, qd0, substeps, robot, trajectory, torque_limit=None,
            disturbance_scale=1.0, noise_std=0.0, quantization=None, seed=None,
            log_every=1, plant=None) -> Scenario:
    """:func:`scenario` with the loop options as arguments (defaults: the paper's)."""
    return scenario(robot, trajectory, q0, qd0, LoopOptions(
        dt=dt, t_final=t_final, substeps=substeps, log_every=log_every,
        torque_limit=torque_limit, disturbance_scale=disturbance_scale, noise_std=noise_std,
        quantization=quantization, seed=seed, plant=plant))


def simulate(controller: str = "foptsmc", backend: str = "c", t_final: float = UNSET,
             dt: float = UNSET, q0=None, qd0=None, params=None,
             substeps: int = UNSET, fractional: dict | None = UNSET,
             progress: bool = False, robot=None, trajectory=None, *,
             torque_limit=UNSET, disturbance_scale: float = UNSET, noise_std=UNSET,
             quantization=UNSET, seed=UNSET, log_every: int = UNSET, plant=UNSET,
             options: LoopOptions | None = None) -> SimulationResult:
    """Run one closed loop and return the logged time series.

    Defaults are the paper's scenario (Section 4): the PUMA 560, the paper's trajectory,
    x(0) = (-0.2, -0.2, -0.2) rad, xd(0) = 0, 10 s at dt = 1e-4.  ``controller``: a law's
    name (``foptsmc.laws()``) or a :class:`foptsmc.Law`; ``params``: its parameters;
    ``robot``: a :class:`Robot` or a built-in name (``"puma560"``, ``"ur5"``, ``"panda"``);
    ``trajectory``: a :class:`Trajectory` (default: the robot's,
    :meth:`Robot.default_trajectory`); ``q0`` default: 0.2 rad below the trajectory's start.

    The loop options -- ``t_final``, ``dt``, ``substeps``, ``fractional``,
    ``torque_limit``, ``disturbance_scale``, ``noise_std``, ``quantization``, ``seed``,
    ``log_every``, ``plant`` -- are documented once, in :class:`foptsmc.LoopOptions`: give
    them as keywords or as one ``options=LoopOptions(...)`` (not both for the same option);
    every default is the paper's loop, bit for bit.

    ``backend="c"``: the whole run is one call into the C loop (``fop_loop_run``); it is
    not interruptible -- Ctrl-C takes effect when the call returns.  Its cost is bounded
    before it starts (at most ``FOP_MAX_SUBSTEPS`` RK4 substeps per sample and 8 GiB of
    logs): about 1.3 us x samples x substeps for the PUMA 560 on a 2-core VM, so a 10 s run
    at 10 kHz takes 0.14 s; for longer runs in chunks see :class:`foptsmc.Loop`.
    ``backend="python"``: the reference simulation of :mod:`foptsmc.reference` (full-memory
    fractional derivative; minutes-scale for 10 s -- it is the oracle, not the product),
    with the same options.
    """
    if backend not in ("c", "python"):
        raise InvalidInputError(f"backend = {show(backend)} must be 'c' or 'python'")
    options = LoopOptions.merge(options, "simulate()", t_final=t_final, dt=dt,
                                substeps=substeps, fractional=fractional,
                                torque_limit=torque_limit,
                                disturbance_scale=disturbance_scale, noise_std=noise_std,
                                quantization=quantization, seed=seed, log_every=log_every,
                                plant=plant)
    sc = scenario(robot, trajectory, q0, qd0, options)
    t_final, fractional = sc.t_final, sc.fractional
    dt, robot, plant_robot, trajectory = sc.dt, sc.robot, sc.plant, sc.trajectory
    q0, qd0, substeps, log_every, scale, io = (sc.q0, sc.qd0, sc.substeps, sc.log_every,
                                               sc.disturbance_scale, sc.io)
    steps, n, nq = sc.steps, sc.samples, robot.n
    # Refuse before allocating: the logged arrays (and, in the reference, the full-memory
    # history and weights of the fractional sum).
    need = log_bytes(n, nq) + (steps * (nq + 1) * 8 + log_bytes(steps, nq)
                               if backend == "python" else 0)
    check_memory(need, f"simulate(t_final={t_final!r}, dt={dt!r}): {n} samples of "
                 f"{nq} joints")
    work = steps * substeps
    if backend == "c" and work > max_run_steps():
        raise InvalidInputError(
            f"simulate(t_final={t_final!r}, dt={dt!r}, substeps={substeps}): {work:.3g} RK4 "
            f"steps in one uninterruptible C call, more than the cap of {max_run_steps():.3g} "
            "(about 20 min for the PUMA 560); run it in chunks with foptsmc.Loop, or set "
            "FOPTSMC_MAX_RUN_STEPS")
    options = sc.options()
    if backend == "c":
        ptr, params = create_c_controller(controller, params, dt, fractional, robot)
        _note_default_mbar(options, params, robot)
        out = {name: np.zeros((n, nq)) for name in LOGGED}
        t = np.zeros(n)
        cfg, keep = sc.c_config()
        log = ffi.new("fop_log *")
        log.capacity = n
        log.t = as_ptr(t)
        for name in LOGGED:
            setattr(log, name, as_ptr(out[name]))
        monitor = None
        if _guarantee.monitored(controller):  # the monitor, updated inside the C loop
            monitor = _guarantee.new_monitor(params, robot, dt)
            log.monitor = monitor
        written = ffi.new("long long *")
        if _is_mujoco(plant_robot):  # MuJoCo's mj_step as the plant, still one C call
            plant_ptr, options["mujoco"] = plant_robot.create(robot, dt)
            check_create(lib.fop_loop_run_ops(ptr, plant_robot.ops(plant_ptr), cfg, log,
                                              written))
        else:
            plant_ptr = create_c_plant(plant_robot, scale)
            check_create(lib.fop_loop_run(ptr, plant_ptr, cfg, log, written))
        saturated = np.array([log.saturated[i] for i in range(nq)], dtype=float)
        verdict = None if monitor is None else _guarantee.from_monitor(
            monitor, robot, (steps - 1) * dt)
    elif backend == "python":
        from . import reference  # the oracle: loads CasADi

        params = checked_params(controller, params)
        _note_default_mbar(options, params, robot)
        if _is_mujoco(plant_robot):
            raise InvalidInputError("a MujocoPlant runs in C only (backend='c')")
        if fractional:
            raise InvalidInputError("the Python reference always uses the full-memory sum; "
                                    "'fractional' applies to backend='c' only")
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=steps, desc=f"python reference ({controller})", unit="step")
        try:
            out = reference.simulate(controller, params, dt, steps, q0, qd0, int(substeps),
                                     bar, robot=robot, trajectory=trajectory.reference_evaluator(),
                                     io=io, disturbance_scale=scale, plant_robot=plant_robot,
                                     log_every=log_every)
        finally:
            if bar is not None:
                bar.close()
        t = out.pop("t")
        saturated = out.pop("saturated")
        verdict = None
        if _guarantee.monitored(controller):
            verdict = _guarantee.from_log(_LogView(t, dt, out), robot, params)
    else:
        raise InvalidInputError(f"backend = {show(backend)} must be 'c' or 'python'")
    name = getattr(controller, "name", controller)  # a foptsmc.Law or a built-in name
    return SimulationResult(t=t, controller=name, backend=backend, dt=dt,
                            params=params, robot=robot.name, trajectory=trajectory.kind,
                            saturation=saturated / steps, seed=io.seed, log_every=log_every,
                            plant=plant_robot.name, options=options, guarantee=verdict,
                            guarantee_reason=_guarantee.reason_none(controller),
                            loop_options=sc.loop, **{k: out[k] for k in LOGGED})


def _note_default_mbar(options: dict, params, robot) -> None:
    """options["m_bar"]: the default M_bar a TDE law given none used, and why."""
    from .controller import default_mbar_used

    used = default_mbar_used(params, robot)
    if used is not None:
        options["m_bar"] = used.to_dict()


@dataclasses.dataclass
class _LogView:
    """What guarantee.from_log reads of a run, before the result exists."""
    t: np.ndarray
    dt: float
    out: dict

    def __getattr__(self, name):
        return self.out[name]


def _is_mujoco(plant) -> bool:
    from .mujoco_plant import MujocoPlant
    return isinstance(plant, MujocoPlant)


def create_c_plant(robot, disturbance_scale: float = 1.0):
    """A C plant (cdata fop_plant*, owned by the GC) for ``robot`` with the given scale of
    its uncertainty terms."""
    plant = ffi.new("fop_plant **")
    check_create(lib.fop_plant_create_for(robot._ptr, plant))
    ptr = ffi.gc(plant[0], lib.fop_plant_destroy)
    check_create(lib.fop_plant_set_disturbance_scale(ptr, disturbance_scale))
    return ptr
