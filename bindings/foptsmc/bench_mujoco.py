"""``foptsmc bench --mujoco FILE``: the cost of the MuJoCo closed loop and of the monitor.

Two measurements, each in one run of the same process:

* **MuJoCo loop.**  The closed loop in C (``fop_loop_run_ops``: trajectory, controller,
  MuJoCo plant, no log) per sample, against its parts measured alone: ``mj_step`` alone
  (``fop_mujoco_plant_bench``: the plant's mj_step calls of one sample under a constant
  torque, timed inside C) plus the controller step (``fop_bench_loop``'s median).  The
  target is loop <= 1.3 x (mj_step + controller).
* **Monitor A/B.**  The built-in PUMA 560 loop (``fop_loop_run``, RK4 plant, no log) with
  and without the guarantee monitor, alternated over ``passes`` short passes; the
  monitor's cost per sample is the difference of the fastest passes (the minimum filters
  out preemption by other processes, which on a shared machine is far larger than the
  monitor's few comparisons; the medians are reported too) against the controller step.
  Target <= 5 %.
"""
from __future__ import annotations

import pathlib
import time

import numpy as np

from ._ffi import ffi, lib
from .errors import check_create


def _config(robot, t_final: float, q0, qd0, traj):
    cfg = ffi.new("fop_loop_config *")
    lib.fop_loop_config_default(cfg)
    cfg.t_final = t_final
    for i in range(robot.n):
        cfg.q0[i], cfg.qd0[i] = q0[i], qd0[i]
    cfg.trajectory = traj._ptr
    return cfg


def bench_mujoco_loop(path, samples: int = 20_000, passes: int = 5, dt: float = 1e-4,
                      timestep: float | None = None) -> dict:
    from . import bench
    from .controller import create_c_controller
    from .mujoco_plant import MujocoPlant
    from .robot import Robot
    from .simulate import initial_state

    robot = Robot.from_mjcf(path)
    # the file's timestep when dt is a whole number of it, else dt (one mj_step a sample)
    file_step = MujocoPlant(path).file_timestep
    whole = abs(round(dt / file_step) * file_step - dt) <= 1e-9 * dt and dt >= file_step
    plant = MujocoPlant(path, timestep=timestep if timestep is not None else
                        (None if whole else dt))
    traj = robot.default_trajectory()
    q0, qd0 = initial_state(robot, traj, None, None)
    ptr, info = plant.create(robot, dt)
    ops = plant.ops(ptr)
    ctl, _ = create_c_controller("foptsmc", None, dt, None, robot)
    cfg = _config(robot, (samples - 1) * dt, q0, qd0, traj)
    loop_ns, mj_ns = [], []
    tau = robot.gravity(q0)
    for _ in range(passes):
        t0 = time.perf_counter_ns()
        check_create(lib.fop_loop_run_ops(ctl, ops, cfg, ffi.NULL, ffi.NULL))
        loop_ns.append((time.perf_counter_ns() - t0) / samples)
        mj_ns.append(plant.bench(ptr, q0, qd0, tau, samples))
    ctl_ns = bench.bench_robot_steps(robot, samples)["controller_step_ns"]["median"]
    loop, mj = float(np.median(loop_ns)), float(np.median(mj_ns))
    return {"file": str(path), "robot": robot.name, "n": robot.n, "samples": samples,
            "passes": passes, "mujoco": info, "loop_ns_per_sample": loop,
            "mj_step_alone_ns_per_sample": mj, "controller_step_ns_median": ctl_ns,
            "ratio_loop_over_parts": loop / (mj + ctl_ns)}


def bench_monitor(samples: int = 5_000, passes: int = 61, dt: float = 1e-4) -> dict:
    from . import bench, guarantee
    from .controller import create_c_controller
    from .robot import Robot
    from .simulate import create_c_plant, initial_state

    robot = Robot.puma560()
    traj = robot.default_trajectory()
    q0, qd0 = initial_state(robot, traj, None, None)
    ctl, params = create_c_controller("foptsmc", None, dt, None, robot)
    plant = create_c_plant(robot)
    cfg = _config(robot, (samples - 1) * dt, q0, qd0, traj)
    log = ffi.new("fop_log *")  # no series logged: the loop's own cost
    times = {"off": [], "on": []}
    for _ in range(passes):
        for mode in ("off", "on"):
            monitor = guarantee.new_monitor(params, robot, dt)  # log.monitor borrows it
            log.monitor = monitor if mode == "on" else ffi.NULL
            t0 = time.perf_counter_ns()
            check_create(lib.fop_loop_run(ctl, plant, cfg, log, ffi.NULL))
            times[mode].append((time.perf_counter_ns() - t0) / samples)
    ctl_ns = bench.bench_robot_steps(robot, samples)["controller_step_ns"]["median"]
    off, on = float(np.min(times["off"])), float(np.min(times["on"]))
    return {"robot": robot.name, "samples": samples, "passes": passes,
            "loop_ns_per_sample_without": off, "loop_ns_per_sample_with": on,
            "loop_ns_per_sample_median_without": float(np.median(times["off"])),
            "loop_ns_per_sample_median_with": float(np.median(times["on"])),
            "monitor_ns_per_sample": on - off, "controller_step_ns_median": ctl_ns,
            "monitor_over_controller_step": (on - off) / ctl_ns}


def run(paths, quick: bool = False) -> dict:
    samples = 5_000 if quick else 20_000
    return {"mujoco_loops": [bench_mujoco_loop(p, samples=samples) for p in paths],
            "monitor": bench_monitor(passes=11 if quick else 61)}


def to_markdown(report: dict) -> str:
    lines = ["## MuJoCo closed loop and guarantee monitor", "",
             "| arm (file) | integrator, timestep | loop / sample | mj_step alone | "
             "controller step | loop / (mj_step + controller) |", "|---|---|---|---|---|---|"]
    for r in report["mujoco_loops"]:
        mj = r["mujoco"]
        lines.append(f"| {r['robot']} ({pathlib.Path(r['file']).name}) | {mj['integrator']}, "
                     f"{mj['timestep']:g} s | {r['loop_ns_per_sample'] / 1e3:.2f} us | "
                     f"{r['mj_step_alone_ns_per_sample'] / 1e3:.2f} us | "
                     f"{r['controller_step_ns_median'] / 1e3:.2f} us | "
                     f"{r['ratio_loop_over_parts']:.2f} |")
    m = report["monitor"]
    lines += ["", f"Monitor A/B ({m['robot']}, {m['samples']} samples x {m['passes']} passes, "
              f"fastest pass): loop {m['loop_ns_per_sample_without']:.0f} ns/sample without, "
              f"{m['loop_ns_per_sample_with']:.0f} with; monitor "
              f"{m['monitor_ns_per_sample']:.1f} ns = "
              f"{100 * m['monitor_over_controller_step']:.1f} % of the controller step "
              f"({m['controller_step_ns_median']:.0f} ns)."]
    return "\n".join(lines)


__all__ = ["bench_monitor", "bench_mujoco_loop", "run", "to_markdown"]
