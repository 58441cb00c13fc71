"""Real arms on an independent physics engine: robot x controller model x plant.

For each arm, the controller's model with and without the joint terms (armature, damping)
against the project's own plant (the model itself, RK4) and MuJoCo (the arm's file, mj_step
at the controller period): settling time to 1e-3 rad, max |e| after T1 + T2, peak torque
against the limits, and the guarantee monitor's verdict (``run.guarantee``).  Used by
``docs/real-arms.md`` (``python -m foptsmc.real_arms``) and meant for ``foptsmc
reproduce``'s independent-engine section.  Needs the ``mujoco`` extra.
"""
from __future__ import annotations

import pathlib

import numpy as np

DT = 1e-4


def cases():
    """(arm, model label, Robot, plant label, plant factory) rows."""
    import foptsmc
    out = []
    for arm, name in (("Panda (Menagerie)", "panda"), ("UR5e (Menagerie)", "ur5e")):
        path = foptsmc.robots.mjcf_path(name)
        own = foptsmc.Robot.from_mjcf(path)
        rigid = foptsmc.Robot.from_mjcf(path, armature=0.0, damping=0.0,
                                        name=f"{own.name}_rigid")
        for label, robot in (("rigid bodies only (a URDF without joint terms)", rigid),
                             ("MJCF: with armature and damping", own)):
            out.append((arm, label, robot, "own (RK4 of the model)", lambda r=robot: None))
            out.append((arm, label, robot, "MuJoCo",
                        lambda p=path: foptsmc.MujocoPlant(p, timestep=DT)))
    urdf = foptsmc.robots.path("ur5")
    ur5 = foptsmc.Robot.ur5()
    out.append(("UR5 (shipped URDF)", "Robot.ur5()", ur5, "own (RK4 of the model)",
                lambda: None))
    out.append(("UR5 (shipped URDF)", "Robot.ur5()", ur5, "MuJoCo (the same URDF)",
                lambda: foptsmc.MujocoPlant(urdf, timestep=DT)))
    return out


def table() -> list[dict]:
    import foptsmc
    from . import metrics
    rows = []
    t1, t2 = foptsmc.predefined_time_bound()
    for arm, label, robot, plant_label, make in cases():
        run = foptsmc.simulate(robot=robot, plant=make(), t_final=t1 + t2 + 1.0, dt=DT)
        settle = metrics.settling_time(run.t, run.e, 1e-3)
        peak = np.abs(run.tau).max(axis=0)
        lim = robot.torque_limit
        rows.append({"arm": arm, "model": label, "plant": plant_label,
                     "settling_s": settle,
                     "max_abs_e_after": run.max_abs_error_after(t1 + t2),
                     "peak_over_limit": None if lim is None else float(
                         (peak / np.array(lim)).max()),
                     "held": run.guarantee.held,
                     "joints_missed": [jn for jn, ok in zip(robot.joint_names,
                                                            run.guarantee.band_held)
                                       if not ok]})
    return rows


def markdown(rows: list[dict]) -> str:
    lines = ["| arm | controller's model | plant | settling to 1e-3 rad | max abs e after "
             "T1 + T2 | peak torque / limit | guarantee |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        settle = "never" if r["settling_s"] is None else f"{r['settling_s']:.3f} s"
        peak = "-" if r["peak_over_limit"] is None else f"{r['peak_over_limit']:.1f}x"
        verdict = "held" if r["held"] else \
            f"NOT held ({', '.join(r['joints_missed']) or 'sigma late'})"
        lines.append(f"| {r['arm']} | {r['model']} | {r['plant']} | {settle} | "
                     f"{r['max_abs_e_after']:.1e} rad | {peak} | {verdict} |")
    return "\n".join(lines)


def write(out: pathlib.Path) -> list[pathlib.Path]:
    """The section for ``foptsmc reproduce``: ``real_arms.md`` and ``real_arms.json`` in
    ``out``, or, without the mujoco package, ``real_arms.md`` saying it was skipped."""
    import json
    md = out / "real_arms.md"
    head = ("# On an independent physics engine (MuJoCo)\n\nThe FoPtSMC law (Table 1 "
            "gains, 0.2 rad off, 10 kHz) on each arm with the controller's model with and "
            "without the arm's joint terms, against the project's own plant and MuJoCo "
            "(mj_step at 1e-4 s, the file's integrator).  Guarantee: the monitor's verdict "
            "(foptsmc.guarantee).\n\n")
    try:
        import mujoco  # noqa: F401
    except ImportError:
        md.write_text(head + "Skipped: the mujoco package is not installed "
                      "(pip install 'foptsmc[mujoco]').\n")
        return [md]
    rows = table()
    md.write_text(head + markdown(rows) + "\n")
    js = out / "real_arms.json"
    js.write_text(json.dumps(rows, indent=2))
    return [md, js]


if __name__ == "__main__":  # python -m foptsmc.real_arms
    print(markdown(table()))
