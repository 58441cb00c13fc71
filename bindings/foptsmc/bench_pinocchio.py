"""The generated dynamics side by side with Pinocchio (``foptsmc bench``, issue 23).

Pinocchio (the ``pin`` wheel, the test oracle of the URDF dynamics) is what a user of a
URDF arm would otherwise call.  This module builds ``pinocchio_bench/`` (C++, CMake) against
the package's ``libfoptsmc`` and the wheel's headers and libraries, and runs it per robot:
the robot's generated package (its inverse dynamics, M + h, one plant evaluation and the
RK4 plant step through ``fop_plant_step``) and Pinocchio's ``rnea``, ``crba`` +
``nonLinearEffects`` and ``aba`` are timed in one process on the same random states (see
``pin_bench.cpp`` for the method).  The Pinocchio model is built by the Python bindings from
the same URDF and handed over with ``Model.saveToBinary`` (the wheel's C++ URDF parser needs
urdfdom headers it does not ship).

Nothing here is required: without Pinocchio, CMake or a C++ compiler, :func:`run` returns
``{"skipped": reason}`` and ``foptsmc bench`` prints that one line.
"""
from __future__ import annotations

import hashlib
import json
import pathlib
import shutil
import subprocess
import tempfile

import numpy as np

from . import robot_build
from .errors import FoptsmcError

SOURCE = pathlib.Path(__file__).resolve().parent / "pinocchio_bench"
ROBOTS = ("ur5", "panda")


def pinocchio_prefix():
    """(module, prefix): the ``pinocchio`` module and the wheel's install prefix
    (``cmeel.prefix``, which holds include/ and lib/), or (None, reason)."""
    try:
        import pinocchio
    except ImportError as exc:
        return None, f"Pinocchio is not installed ({exc}); pip install pin"
    path = pathlib.Path(pinocchio.__file__).resolve()
    for parent in path.parents:
        if (parent / "include" / "pinocchio" / "algorithm" / "aba.hpp").is_file():
            return pinocchio, parent
    return None, f"no Pinocchio C++ headers beside {path} (the pin wheel ships them)"


def build(prefix, jobs: int = 2) -> pathlib.Path:
    """The compiled benchmark (cached under the foptsmc cache, keyed by its sources, the
    runtime library and the Pinocchio prefix; ``prefix`` None: without Pinocchio, the
    generated code only); RuntimeError with CMake's output if it does not build."""
    lib = robot_build.runtime_dir() / "libfoptsmc.so"
    h = hashlib.sha256()
    for part in (SOURCE / "CMakeLists.txt", SOURCE / "pin_bench.cpp", lib,
                 robot_build.header_path()):
        h.update(hashlib.sha256(part.read_bytes()).digest())
    h.update(str(prefix).encode())
    options = ([f"-DPINOCCHIO_PREFIX={prefix}"] if prefix is not None
               else ["-DFOP_BENCH_PINOCCHIO=OFF"])
    out = robot_build.cache_root() / "pinocchio-bench" / h.hexdigest()[:20]
    exe = out / "fop_pin_bench"
    if exe.is_file():
        return exe
    cmake = shutil.which("cmake")
    if cmake is None:
        raise FoptsmcError("cmake not found")
    work = out.with_name(out.name + ".build")
    shutil.rmtree(work, ignore_errors=True)
    steps = ([cmake, "-S", str(SOURCE), "-B", str(work), "-DCMAKE_BUILD_TYPE=Release",
              f"-DFOPTSMC_INCLUDE_DIR={robot_build.header_path().parent}",
              f"-DFOPTSMC_LIBRARY={lib}", *options],
             [cmake, "--build", str(work), "-j", str(jobs), "--target", "fop_pin_bench"])
    for cmd in steps:
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            raise FoptsmcError(f"building the Pinocchio benchmark failed: {' '.join(cmd)}\n"
                               f"{res.stdout[-2000:]}\n{res.stderr[-2000:]}")
    out.mkdir(parents=True, exist_ok=True)
    shutil.copy2(work / "fop_pin_bench", exe)
    shutil.rmtree(work, ignore_errors=True)
    return exe


def write_states(path: pathlib.Path, robot, count: int, seed: int) -> None:
    """``count`` random states of ``robot`` for pin_bench.cpp: q uniform within its limits
    (and [-pi, pi]), qd in [-2, 2] rad/s, tau within its torque limits (else +-50 N m),
    a in [-20, 20] rad/s^2."""
    rng = np.random.default_rng(seed)
    n = robot.n
    lo = np.maximum(np.array(robot.position_lower or (-np.pi,) * n), -np.pi)
    hi = np.minimum(np.array(robot.position_upper or (np.pi,) * n), np.pi)
    limit = np.array(robot.torque_limit or (50.0,) * n)
    rows = np.hstack([rng.uniform(lo, hi, (count, n)), rng.uniform(-2.0, 2.0, (count, n)),
                      rng.uniform(-limit, limit, (count, n)),
                      rng.uniform(-20.0, 20.0, (count, n))])
    with open(path, "wb") as f:
        np.array([count, n], dtype=np.int64).tofile(f)
        np.ascontiguousarray(rows, dtype=np.float64).tofile(f)


RATIOS = {  # name -> (Pinocchio part, its count, generated part)
    "pinocchio_rnea_over_generated_inverse_dynamics": ("pinocchio_rnea", 1,
                                                       "generated_inverse_dynamics"),
    "pinocchio_crba_nle_over_generated_mass_bias": ("pinocchio_crba_nle", 1,
                                                    "generated_mass_bias"),
    "pinocchio_aba_over_generated_plant_eval": ("pinocchio_aba", 1, "generated_plant_eval"),
    "pinocchio_aba_x4_over_generated_plant_step": ("pinocchio_aba", 4, "generated_plant_step"),
}


def run_robot(exe: pathlib.Path, pinocchio, name: str, states: int = 1024,
              seed: int = 23) -> dict:
    """One robot's timings (ns, medians) and the ratios Pinocchio / generated
    (``pinocchio`` None: the generated code only)."""
    from .robot import Robot

    robot = Robot.builtin(name)
    if robot.key == f"builtin-{robot.name}":  # the UR5 and the Panda: in the runtime library
        so = robot_build.runtime_dir() / "libfoptsmc.so"
    else:
        so = robot_build.library_for(robot.model, robot.key)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        write_states(tmp / "states.bin", robot, states, seed)
        cmd = [str(exe), str(tmp / "states.bin"), str(so), f"fop_robot_desc_{robot.name}"]
        if pinocchio is not None:
            pmodel = pinocchio.buildModelFromUrdf(str(_urdf_path(name)))
            if pmodel.nq != robot.n or pmodel.nv != robot.n:
                raise FoptsmcError(f"{name}: Pinocchio's model has nq = {pmodel.nq}, nv = "
                                   f"{pmodel.nv}, the robot {robot.n} joints")
            pmodel.saveToBinary(str(tmp / "model.bin"))
            cmd.append(str(tmp / "model.bin"))
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if res.returncode != 0:
        raise FoptsmcError(f"fop_pin_bench failed for {name}: {res.stderr.strip()}")
    out = json.loads(res.stdout)
    med = out["median_ns"]
    out["ratios"] = {key: count * med[p] / med[g] for key, (p, count, g) in RATIOS.items()
                     if p in med and g in med}
    if pinocchio is not None:
        out["pinocchio_version"] = pinocchio.__version__
    return out


def _urdf_path(name: str) -> pathlib.Path:
    from . import robots
    return pathlib.Path(str(robots.path(name)))


def run(robots=ROBOTS, progress: bool = True) -> dict:
    """``{"robots": {name: run_robot(...)}, ...}``, or ``{"skipped": reason}`` when
    Pinocchio or a tool to build the benchmark is missing."""
    say = print if progress else (lambda *a, **k: None)
    pinocchio, prefix = pinocchio_prefix()
    if pinocchio is None:
        return {"skipped": prefix}
    try:
        say("Pinocchio side by side: building the C++ benchmark (cached) ...")
        exe = build(prefix)
    except (RuntimeError, OSError) as exc:
        return {"skipped": str(exc).splitlines()[0]}
    out = {"pinocchio_version": pinocchio.__version__, "prefix": str(prefix),
           "executable": str(exe), "robots": {}}
    for name in robots:
        say(f"  {name}: generated code and Pinocchio on the same states ...")
        out["robots"][name] = run_robot(exe, pinocchio, name)
    return out


LABELS = {"generated_inverse_dynamics": "generated: inverse dynamics M a + h (Newton-Euler)",
          "generated_mass_bias": "generated: M + h",
          "generated_plant_eval": "generated: plant function, one evaluation",
          "generated_plant_step": "generated: plant step (RK4, fop_plant_step)",
          "pinocchio_rnea": "Pinocchio rnea", "pinocchio_crba_nle":
          "Pinocchio crba + nonLinearEffects", "pinocchio_aba": "Pinocchio aba"}


def to_markdown(r: dict) -> list[str]:
    """The section of ``foptsmc bench``'s report."""
    if "skipped" in r:
        return [f"Pinocchio side by side: skipped ({r['skipped']})."]
    names = list(r["robots"])
    lines = [f"| same states, median ns (Pinocchio {r['pinocchio_version']}) | "
             + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for key, label in LABELS.items():
        lines.append(f"| {label} | " + " | ".join(
            f"{r['robots'][k]['median_ns'][key]:,.0f}" if key in r["robots"][k]["median_ns"]
            else "-" for k in names) + " |")
    for key in RATIOS:
        lines.append(f"| ratio {key.replace('_', ' ')} | " + " | ".join(
            f"{r['robots'][k]['ratios'][key]:.2f}" for k in names) + " |")
    lines += ["", "Pinocchio side by side: bindings/foptsmc/pinocchio_bench (C++, -O3) against "
              "the package's libfoptsmc and the pin wheel; "
              f"{next(iter(r['robots'].values()))['states']} random states per robot, the "
              "parts interleaved, median over groups of 16 calls."]
    return lines
