"""The zoo: MuJoCo Menagerie's fixed-base arms as downloaded, every law, 10 kHz and 1 kHz.

Each arm is a dynamics-only copy of its Menagerie file (``foptsmc/robots/zoo/``: meshes,
textures and mesh geoms removed, nothing else changed; licences beside them), used as a
user would use the file they downloaded, with no edit:

* the controller's model is ``Robot.from_mjcf(file)`` (the file's joint terms, gravcomp,
  effort limits from joints and actuators; fingers welded);
* the plant is ``MujocoPlant`` of the same file with the file's ``frictionloss`` **plus**
  :data:`EXTRA_FRICTION` N m on every joint and an unknown :data:`PAYLOAD` kg point mass on
  the chain's last link (:func:`foptsmc.mujoco_variant.write_variant`), MuJoCo stepping at
  1e-4 s whatever the controller's rate (servos off, motors driven, fingers welded:
  :mod:`foptsmc.mujoco_plant`);
* the task: ``Trajectory.around(robot)`` started :data:`OFFSET` rad below its start (inside
  the joint ranges) through a :data:`BLEND` s smooth start; every law at its defaults; the
  file's effort limits as the loop's torque limit where the file has them (else none).

Per run: max |e| after BLEND + T1 + T2, the monitor's verdict (FoPtSMC laws), the peak
command over the limit and the share of saturated samples.  ``foptsmc reproduce`` writes the
table in its independent-engine section; ``python -m foptsmc.zoo OUT`` alone.  Needs the
``mujoco`` extra.
"""
from __future__ import annotations

import json
import pathlib
import sys
import tempfile
import time
from importlib import resources

import numpy as np

BLEND = 1.0
PAYLOAD = 1.0
EXTRA_FRICTION = 1.0
OFFSET = 0.2
RATES = (1e-4, 1e-3)
LAWS = ("foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid", "computed_torque", "super_twisting")
#: The target of the unknown-dynamics laws (rad) after BLEND + T1 + T2.
TARGET = 1e-4


def arms() -> dict:
    """name -> path of every arm file in the zoo (``robots/zoo/<folder>/<file>.xml``)."""
    root = pathlib.Path(str(resources.files("foptsmc.robots") / "zoo"))
    out = {}
    for path in sorted(root.glob("*/*.xml")):
        out[path.stem] = path
    return out


def _task(robot):
    import foptsmc
    task = foptsmc.Trajectory.around(robot)
    q_task = np.asarray(task.evaluate(0.0)[0], float)
    q0 = q_task - OFFSET
    lo, hi = robot.position_lower, robot.position_upper
    if lo is not None and hi is not None:  # stay inside the ranges (a margin of 0.05 rad)
        lo, hi = np.asarray(lo) + 0.05, np.asarray(hi) - 0.05
        q0 = np.where(q0 < lo, np.minimum(q_task + OFFSET, hi), q0)
    return task.smooth_start(q0, BLEND)


def run_arm(path, laws=LAWS, rates=RATES, folder=None) -> list[dict]:
    """Every (law, rate) run of one arm file (module docstring), as plain rows."""
    import foptsmc
    from .mujoco_variant import write_variant

    path = pathlib.Path(path)
    try:
        robot = foptsmc.Robot.from_mjcf(path)
    except foptsmc.InvalidInputError as exc:  # refused, naming the element and the fix
        return [{"arm": path.stem, "folder": path.parent.name, "dof": None, "law": law,
                 "rate_hz": round(1 / dt), "limits": None, "welded": [], "servos_off": [],
                 "gravcomp": None, "error": None, "refused": str(exc),
                 "max_abs_e_after": None, "held": None, "failed": [],
                 "peak_command_over_limit": None, "peak_command_over_limit_task": None,
                 "saturated_fraction": None, "saturated_after_t0": None}
                for law in laws for dt in rates]
    arm = robot.mjcf_options["arm"]
    tmp = tempfile.TemporaryDirectory() if folder is None else None
    out_dir = pathlib.Path(folder if folder is not None else tmp.name)
    try:
        variant = write_variant(path, out_dir, frictionloss=EXTRA_FRICTION, payload=PAYLOAD)
        plant = foptsmc.MujocoPlant(variant, timestep=1e-4)
        limit = robot.torque_limit
        t1, t2 = foptsmc.predefined_time_bound(n=robot.n)
        t_check = BLEND + t1 + t2
        rows = []
        for law in laws:
            for dt in rates:
                start = time.perf_counter()
                row = {"arm": path.stem, "folder": path.parent.name, "dof": robot.n,
                       "refused": None,
                       "law": law, "rate_hz": round(1 / dt),
                       "limits": "file" if limit is not None else "none",
                       "welded": list(arm.welded), "servos_off": list(arm.servos_off),
                       "gravcomp": bool(arm.gravcomp)}
                try:
                    res = foptsmc.simulate(controller=law, robot=robot, plant=plant,
                                           trajectory=_task(robot), dt=dt,
                                           t_final=t_check + 0.5,
                                           torque_limit="robot" if limit is not None else None)
                except foptsmc.FoptsmcError as exc:
                    row.update(error=str(exc).splitlines()[0][:200], max_abs_e_after=None,
                               held=None, failed=[], peak_command_over_limit=None,
                               peak_command_over_limit_task=None, saturated_fraction=None,
                               saturated_after_t0=None)
                    rows.append(row)
                    continue
                e = res.max_abs_error_after(t_check)
                peak = peak_task = None
                g = res.guarantee
                if limit is not None:  # the run's, the smooth start's included
                    peak = float((np.abs(res.tau_command).max(axis=0) / np.array(limit)).max())
                    task = res.t >= BLEND  # the task's (the monitor's window, t >= t0)
                    peak_task = float((np.abs(res.tau_command[task]).max(axis=0)
                                       / np.array(limit)).max())
                row.update(error=None, max_abs_e_after=float(e) if np.isfinite(e) else None,
                           held=None if g is None else bool(g.held),
                           failed=list(getattr(g, "failed", ()) or ()),
                           peak_command_over_limit=peak,
                           peak_command_over_limit_task=peak_task,
                           saturated_fraction=float(np.max(res.saturation))
                           if limit is not None else 0.0,
                           saturated_after_t0=None if g is None else
                           int(sum(getattr(g, "saturated_samples", ()) or (0,))),
                           wall_s=round(time.perf_counter() - start, 2))
                rows.append(row)
        return rows
    finally:
        if tmp is not None:
            tmp.cleanup()


def table(names=None, laws=LAWS, rates=RATES, progress=None) -> dict:
    """Every run of the zoo (or of the arms ``names``), as plain data."""
    found = arms()
    names = list(found) if names is None else list(names)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            if progress:
                progress(name)
            rows.extend(run_arm(found[name], laws, rates, folder=tmp))
    return {"payload_kg": PAYLOAD, "extra_friction_nm": EXTRA_FRICTION, "blend_s": BLEND,
            "offset_rad": OFFSET, "target_rad": TARGET, "rows": rows}


def best_tde(rows, arm: str, rate: int):
    """The better of ``foptsmc_tde`` and the hybrid for one arm and rate (held first)."""
    cands = [r for r in rows if r["arm"] == arm and r["rate_hz"] == rate
             and r["law"] in ("foptsmc_tde", "foptsmc_tde_hybrid")
             and r["max_abs_e_after"] is not None]
    if not cands:
        return None
    return min(cands, key=lambda r: (not r["held"], r["max_abs_e_after"]))


def _e(v) -> str:
    return "diverged" if v is None or not np.isfinite(v) else f"{v:.2g}"


def _verdict(r) -> str:
    if r.get("refused"):
        return "refused: " + r["refused"].split(": ", 1)[-1][:80]
    if r.get("error"):
        return "error: " + r["error"][:80]
    if r["held"] is None:
        return "-"
    return "held" if r["held"] else "not held (" + ", ".join(r["failed"] or ["?"]) + ")"


def markdown(data: dict) -> str:
    rows = data["rows"]
    lines = [f"# The zoo: Menagerie arms as downloaded (file friction + "
             f"{data['extra_friction_nm']:g} N m, unknown {data['payload_kg']:g} kg payload)",
             "", f"max |e| (rad) after the {data['blend_s']:g} s smooth start + T1 + T2; the "
             "monitor's verdict (its window starts at the task, t0 = the end of the smooth "
             "start); the peak command over the file's effort limit in the task (t >= t0) "
             "and over the whole run (the smooth start's first samples included: the loop "
             "clamps them to the limit; the monitor counts them but judges from t0); the "
             "share of samples the loop clamped.  '-': the file has no effort limits.", "",
             "| arm | dof | law | rate (Hz) | max abs e | monitor | peak cmd / limit, task "
             "(run) | clamped |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["peak_command_over_limit"] is None:
            peak = "-"
        else:
            peak = (f"{r.get('peak_command_over_limit_task') or 0:.2f} "
                    f"({r['peak_command_over_limit']:.2f})")
        sat = "-" if r["saturated_fraction"] is None else f"{r['saturated_fraction']:.3f}"
        lines.append(f"| {r['arm']} | {r['dof']} | {r['law']} | {r['rate_hz']} | "
                     f"{_e(r['max_abs_e_after'])} | {_verdict(r)} | {peak} | {sat} |")
    lines += ["", "## Best unknown-dynamics law per arm (TDE or hybrid)", "",
              "| arm | 10 kHz | 1 kHz |", "|---|---|---|"]
    for arm in dict.fromkeys(r["arm"] for r in rows):
        cells = []
        for rate in (10000, 1000):
            b = best_tde(rows, arm, rate)
            cells.append("-" if b is None else
                         f"{b['law'].replace('foptsmc_', '')} {_e(b['max_abs_e_after'])} "
                         f"{_verdict(b)}")
        lines.append(f"| {arm} | {cells[0]} | {cells[1]} |")
    return "\n".join(lines) + "\n"


def write(out: pathlib.Path, names=None) -> list[pathlib.Path]:
    """The zoo's files in ``out`` (skipped with a message without ``mujoco``)."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        print("zoo section skipped: pip install 'foptsmc[mujoco]'")
        return []
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    data = table(names, progress=lambda name: print(f"zoo: {name}", flush=True))
    md, js = out / "zoo.md", out / "zoo.json"
    md.write_text(markdown(data))
    js.write_text(json.dumps(data, indent=2))
    return [md, js]


if __name__ == "__main__":  # pragma: no cover
    for f in write(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/zoo"),
                   sys.argv[2:] or None):
        print("wrote", f)
