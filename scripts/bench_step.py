"""Controller.step from Python against a bare cffi call, written to a JSON file.

    .venv/bin/python scripts/bench_step.py [OUT.json]     (default build/bench_step.json)

Timed the same way for each form (a loop of 2000 calls, best of 15 passes, ns per call):
a bare cffi call (lib.fop_version), Controller.step with the desired values passed, with the
controller's own trajectory (fop_controller_step_traj, one C call), and the form before
that function existed (the trajectory evaluated from Python, then the explicit step).
"""
from __future__ import annotations

import datetime
import json
import pathlib
import platform
import sys
import time

import numpy as np

import foptsmc
from foptsmc._ffi import lib


def best(fn, n: int = 2000, repeat: int = 15) -> float:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter_ns()
        for _ in range(n):
            fn()
        out.append((time.perf_counter_ns() - t0) / n)
    return min(out)


def main(out: pathlib.Path) -> dict:
    q, z = np.array([0.1, 0.2, 0.3]), np.zeros(3)
    traj = foptsmc.Trajectory.paper()
    own, explicit, python_eval = foptsmc.Controller(), foptsmc.Controller(), foptsmc.Controller()
    qs, qds, qdds = traj.evaluate(0.0)
    r = {
        "bare_cffi_call_ns": best(lambda: lib.fop_version()),
        "step_explicit_ns": best(lambda: explicit.step(0.0, q, z, qs, qds, qdds)),
        "step_own_trajectory_ns": best(lambda: own.step(0.0, q, z)),
        "step_trajectory_from_python_ns": best(
            lambda: python_eval.step(0.0, q, z, *traj.evaluate(0.0))),
    }
    bare = r["bare_cffi_call_ns"]
    r["ratios_over_bare"] = {k: v / bare for k, v in r.items() if k != "bare_cffi_call_ns"}
    r["machine"] = {"cpu": platform.processor() or platform.machine(),
                    "python": sys.version.split()[0], "load_1min": _load(),
                    "date": datetime.datetime.now(datetime.timezone.utc).isoformat(
                        timespec="seconds")}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(r, indent=2))
    return r


def _load():
    try:
        return float(pathlib.Path("/proc/loadavg").read_text().split()[0])
    except OSError:  # pragma: no cover
        return None


if __name__ == "__main__":
    path = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build/bench_step.json")
    print(json.dumps(main(path), indent=2))
