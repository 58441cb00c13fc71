"""The work of one task: a batch of runs, in whatever process executes it.

:func:`run_batch` takes the normalised spec (plain dict) and the columns of a batch of the
:class:`~foptsmc.sweep.spec.Plan`, and returns one row per run (a dict of columns).  It
receives robot *names / paths*, never cffi objects: the robot is loaded (and, for a URDF,
generated and compiled, or found in ``~/.cache/foptsmc``) by the process itself, once, and
kept in a per-process cache with the trajectory.
"""
from __future__ import annotations

import atexit
import json
import math
import pathlib
import shutil
import tempfile
import time

import numpy as np

from ..errors import FoptsmcError
from ..loop_options import LoopOptions
from ..metrics import settling_time
from ..params import predefined_time_bound
from ..robot import Robot
from ..simulate import initial_state, simulate
from ..trajectory import Trajectory
from .spec import controller_params, mjcf_file

_CACHE: dict = {}


def load_robot(robot: dict) -> Robot:
    """The :class:`Robot` of a spec's ``robot`` table (cached per process)."""
    key = ("robot", json.dumps(robot, sort_keys=True))
    if key not in _CACHE:
        if "name" in robot:
            _CACHE[key] = Robot.builtin(robot["name"])
        elif "mjcf" in robot:
            _CACHE[key] = Robot.from_mjcf(mjcf_file(robot), joints=robot.get("joints"))
        else:
            _CACHE[key] = Robot.from_urdf(robot["urdf"], joints=robot.get("joints"),
                                          root=robot.get("root"), tip=robot.get("tip"),
                                          name=robot.get("urdf_name"))
    return _CACHE[key]


def load_trajectory(traj: dict, robot: Robot) -> Trajectory:
    """The task :class:`Trajectory` of a spec's ``trajectory`` table (cached per process;
    its ``smooth_start`` is applied per run, from the run's initial state:
    :func:`run_trajectory`)."""
    traj = {k: v for k, v in traj.items() if k != "smooth_start"}
    key = ("trajectory", json.dumps(traj, sort_keys=True), robot.content_hash)
    if key not in _CACHE:
        kind = traj["kind"]
        if kind == "default":
            t = robot.default_trajectory()
        elif kind == "paper":
            t = Trajectory.paper()
        elif kind == "around":
            t = Trajectory.around(robot, amplitude=traj["amplitude"])
        else:
            t = Trajectory.sinusoid(traj["center"], traj["amplitude"], traj["omega"],
                                    traj.get("phase"))
        _CACHE[key] = t
    return _CACHE[key]


def run_trajectory(traj: dict, task: Trajectory, q0, qd0) -> Trajectory:
    """The reference of one run: the task, or with ``smooth_start`` (s) the task entered
    from the run's own start (q0, qd0), so that e(0) = 0."""
    if "smooth_start" not in traj:
        return task
    return task.smooth_start(q0, traj["smooth_start"], qd0)


def _plant_folder() -> pathlib.Path:
    """This process's folder for the MuJoCo variants it writes (removed at exit)."""
    if "plant_folder" not in _CACHE:
        folder = pathlib.Path(tempfile.mkdtemp(prefix="foptsmc-sweep-plants-"))
        atexit.register(shutil.rmtree, folder, True)
        _CACHE["plant_folder"] = folder
    return _CACHE["plant_folder"]


def run_plant(plant: dict, robot: Robot, frictionloss: float, payload: float):
    """The :class:`~foptsmc.MujocoPlant` of one run: the [plant]'s MJCF with
    ``frictionloss`` and ``payload`` (:func:`foptsmc.mujoco_variant.write_variant`, joints
    renamed to the controller robot's), written once per process per value pair."""
    from ..mujoco_plant import MujocoPlant
    from ..mujoco_variant import write_variant

    key = ("plant", json.dumps(plant, sort_keys=True), frictionloss, payload,
           robot.joint_names)
    if key not in _CACHE:
        path = write_variant(mjcf_file({"mjcf": plant["mujoco"]}), _plant_folder(),
                             frictionloss=frictionloss, payload=payload,
                             payload_pos=plant["payload_pos"],
                             payload_body=plant["payload_body"],
                             joint_names=robot.joint_names)
        _CACHE[key] = MujocoPlant(path, timestep=plant["timestep"])
    return _CACHE[key]


def run_seed(seed: int, run: int) -> int:
    """The seed of run ``run`` of a sweep seeded ``seed`` (for noisy runs): independent of
    the batching and of the process that executes it."""
    return int(np.random.SeedSequence([seed, run]).generate_state(1, np.uint32)[0])


def _value(cols: dict, name: str, i: int):
    if name not in cols:
        return None
    v = cols[name][i]
    if np.ndim(v) == 0:
        return None if math.isnan(v) else float(v)
    return None if np.all(np.isnan(v)) else np.asarray(v, dtype=float)


def _saturation(sat, n: int) -> np.ndarray:
    """Fraction of samples each joint saturated: ``SimulationResult.saturation`` as the
    fractions (n,) or as per-sample flags (N, n); NaN where the result has none."""
    if sat is None:
        return np.full(n, math.nan)
    sat = np.asarray(sat, dtype=float)
    if sat.ndim == 2:
        sat = sat.mean(axis=0)
    if sat.shape != (n,):
        raise ValueError(f"SimulationResult.saturation has shape {sat.shape}; expected "
                         f"({n},) fractions or (samples, {n}) flags")
    return sat


def _metrics(res, band: float, bound: float) -> dict:
    t, e, tau = res.t, res.e, res.tau
    finite = bool(np.isfinite(e).all() and np.isfinite(tau).all())
    ts = settling_time(t, e, band) if finite else None
    after = t >= bound if math.isfinite(bound) else np.zeros(t.size, bool)
    sat = res.saturation
    n = tau.shape[1]
    return {
        "settling_time": math.nan if ts is None else ts,
        "settled_within_bound": bool(ts is not None and ts <= bound),
        "max_abs_e_after_bound": float(np.max(np.abs(e[after]))) if after.any() else math.nan,
        "final_abs_e": float(np.max(np.abs(e[-1]))),
        "peak_abs_tau_j": np.max(np.abs(tau), axis=0),
        "rms_tau_j": np.sqrt(np.mean(tau ** 2, axis=0)),
        "total_variation_tau_j": np.sum(np.abs(np.diff(tau, axis=0)), axis=0),
        "saturation_j": _saturation(sat, n),
        "diverged": not finite,
        # the monitor's verdict (foptsmc.guarantee; FoPtSMC runs only, else None)
        "guarantee_held": None if res.guarantee is None else bool(res.guarantee.held),
    }


def run_batch(data: dict, cols: dict) -> dict:
    """Run the batch ``cols`` of the sweep ``data`` (:attr:`Spec.data`); return its rows
    as columns (see :func:`foptsmc.sweep.store.row_schema`)."""
    robot = load_robot(data["robot"])
    traj = load_trajectory(data["trajectory"], robot)
    n = robot.n
    band = data["sweep"]["band"]
    q_des0 = traj.evaluate(0.0)[0]
    default_q0, default_qd0 = initial_state(robot, traj, None, None)
    err_dir = np.asarray(data["initial"]["error_direction"])
    speed_dir = np.asarray(data["initial"]["speed_direction"])
    runs = cols["run"]
    out: dict = {}

    def put(name, value):
        out.setdefault(name, []).append(value)

    for i in range(len(runs)):
        c = data["controllers"][int(cols["controller"][i])]
        opts = {k: tuple(v) if isinstance(v, list) and k == "noise_std" else v
                for k, v in data["run"].items()}
        # --- initial state -----------------------------------------------------------
        size, offset = _value(cols, "error_size", i), _value(cols, "q0_offset", i)
        q0 = q_des0 + size * err_dir if size is not None else (
            q_des0 + offset if offset is not None else default_q0)
        speed, qd = _value(cols, "speed", i), _value(cols, "qd0", i)
        qd0 = speed * speed_dir if speed is not None else (qd if qd is not None
                                                           else default_qd0)
        # --- the loop options (foptsmc.LoopOptions) ----------------------------------
        for name in ("dt", "t_final", "disturbance_scale", "quantization", "torque_limit"):
            v = _value(cols, name, i)
            if v is not None:
                opts[name] = v
        noise = _value(cols, "noise_std", i)
        if noise is not None:
            opts["noise_std"] = tuple(noise) if noise[0] != noise[1] else float(noise[0])
        seed = run_seed(data["sweep"]["seed"], int(runs[i]))
        options = LoopOptions(**opts, seed=seed)
        # torque_limit_scale: a factor on the spec's limits, by default the robot's own
        scale = _value(cols, "torque_limit_scale", i)
        if scale is not None:
            base = options if options.torque_limit is not None else options.replace(
                torque_limit="robot")
            options = options.replace(torque_limit=scale * base.torque_limit_for(robot))
        elif isinstance(options.torque_limit, str):  # "robot": the numbers, for the row
            options = options.replace(torque_limit=options.torque_limit_for(robot))
        plant = data.get("plant")
        if plant is not None:  # MuJoCo, with this run's friction and payload
            friction = _value(cols, "frictionloss", i)
            payload = _value(cols, "payload", i)
            friction = plant["frictionloss"] if friction is None else friction
            payload = plant["payload"] if payload is None else payload
        # --- controller parameters ---------------------------------------------------
        overrides = {name[7:]: float(cols[name][i]) for name in cols
                     if name.startswith("params.") and not math.isnan(cols[name][i])}
        times = _value(cols, "T1_T2", i)
        try:
            params = controller_params(c, n, overrides, None if times is None
                                       else (float(times[0]), float(times[1])))
            t1, t2 = predefined_time_bound(params, n=n) if c["kind"] == "foptsmc" \
                else (math.nan, math.nan)
        except FoptsmcError as exc:  # pragma: no cover - refused by the spec check
            params, t1, t2, error = None, math.nan, math.nan, str(exc)
        else:
            error = ""
        bound = t1 + t2
        t0, c0 = time.perf_counter(), time.process_time()
        res = None
        if params is not None and plant is not None:
            try:
                options = options.replace(plant=run_plant(plant, robot, friction, payload))
            except FoptsmcError as exc:
                params, error = None, str(exc)
        if params is not None:
            try:
                res = simulate(c["kind"], q0=q0, qd0=qd0, params=params, robot=robot,
                               trajectory=run_trajectory(data["trajectory"], traj, q0, qd0),
                               options=options)
            except FoptsmcError as exc:
                error = str(exc) or type(exc).__name__
        m = _metrics(res, band, bound) if res is not None else None
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        put("run", int(runs[i]))
        put("controller", c["label"])
        put("kind", c["kind"])
        put("sample", int(cols["sample"][i]))
        put("seed", seed)
        for name, value in (("q0", q0), ("qd0", qd0)):
            for j in range(n):
                put(f"{name}_{j}", float(value[j]))
        put("dt", options.dt)
        put("t_final", options.t_final)
        tl = options.torque_limit_for(robot)
        for j in range(n):
            put(f"torque_limit_{j}", math.nan if tl is None else float(tl[j]))
        for name in ("error_size", "speed", "disturbance_scale", "quantization",
                     "torque_limit_scale"):
            if name in cols:
                put(name, float(cols[name][i]))
        if plant is not None:  # the MuJoCo plant's variant of this run
            put("frictionloss", float(friction))
            put("payload", float(payload))
        if "noise_std" in cols:
            put("noise_std_q", float(cols["noise_std"][i][0]))
            put("noise_std_qd", float(cols["noise_std"][i][1]))
        for name in cols:
            if name.startswith("params."):
                put(name, float(cols[name][i]))
        put("T1", t1)
        put("T2", t2)
        put("bound", bound)
        if "check_after" in data["sweep"] or "smooth_start" in data["trajectory"]:
            # max |e| from [sweep] check_after on (the same time for every controller), by
            # default after the blend and then T1 + T2 (the smooth start's own bound)
            check = data["sweep"]["check_after"] if "check_after" in data["sweep"] else \
                data["trajectory"]["smooth_start"] + bound
            after = None if res is None or not math.isfinite(check) else res.t >= check
            put("check_from", check)
            put("max_abs_e_after_check", float(np.max(np.abs(res.e[after])))
                if after is not None and after.any() else math.nan)
        put("error", error)
        put("diverged", bool(m is None or m["diverged"]))
        for key in ("settling_time", "max_abs_e_after_bound", "final_abs_e"):
            put(key, math.nan if m is None else float(m[key]))
        put("settled_within_bound", bool(m is not None and m["settled_within_bound"]))
        # 1.0 / 0.0: the guarantee monitor's verdict (foptsmc.guarantee); a FoPtSMC run
        # that failed counts as 0.0; NaN for the comparison controller (no such bound)
        held = m["guarantee_held"] if m is not None else (
            False if c["kind"] == "foptsmc" else None)
        put("guarantee_held", math.nan if held is None else float(held))
        for key in ("peak_abs_tau", "rms_tau", "total_variation_tau", "saturation"):
            per = np.full(n, math.nan) if m is None else m[f"{key}_j"]
            for j in range(n):
                put(f"{key}_{j}", float(per[j]))
            agg = float(np.sum(per)) if key == "total_variation_tau" else float(np.max(per))
            put(key, agg)
        put("wall_time_s", wall)
        put("cpu_time_s", cpu)
    return out
