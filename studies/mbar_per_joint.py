"""M_bar per joint (issue 27, item 4): the TDE law's old default, the single k and the
per-joint default, on MuJoCo plants with 1 N m more dry friction and a 1 kg payload the
controller does not know (tests/test_law_tde.py's set-up: 0.2 rad off the task's start,
1 s smooth start, Table 1 gains, 10 kHz, MuJoCo at 1e-4 s), max |e| after 1 s + T1 + T2.

    python studies/mbar_per_joint.py OUT.json [--zoo DIR]
    python studies/mbar_per_joint.py --markdown OUT.json    # the tables of the docs

Arms: the shipped MJCF Panda and UR5e (controller: the project's URDF Panda / UR5, as the
tests), each shipped MJCF with its own model, and, with ``--zoo DIR``, the dynamics-only
Menagerie copies there (their actuators deleted with MjSpec, effort limits from the
actuators' force ranges x gear, as /work/shared/reference/zoo.md).  Plus the built-in Panda
and UR5 and the shipped xArm7 on the project's plant (RK4 on their own model, the xArm7 with
its URDF's joint damping and friction, at their URDF effort limits; no MuJoCo file ships for
the xArm7).
"""
from __future__ import annotations

import json
import pathlib
import sys
import tempfile
import time

import numpy as np

import foptsmc
from foptsmc import Robot, Trajectory, mbar

BLEND = 1.0
SHIPPED = {  # MJCF, URDF model, effort limits, payload position, task amplitude
    "panda": ("panda", "panda", [87.0] * 4 + [12.0] * 3, (0.0, 0.0, 0.107), 0.3),
    "ur5e": ("ur5e", "ur5", [150.0] * 3 + [28.0] * 3, (0.0, 0.1, 0.0), 0.2),
}
ZOO = ("franka_fr3/fr3.xml", "kinova_gen3/gen3.xml", "kuka_iiwa_14/iiwa14.xml",
       "universal_robots_ur10e/ur10e.xml", "ufactory_xarm7/xarm7_nohand.xml")


def _configs(model):
    """(label, params, report) of the M_bar choices compared."""
    home = np.array(model.home)
    full = mbar.admissible_mbar(model)  # the position limits: the default's box
    near = mbar.admissible_mbar(model, box=(home - 0.5, home + 0.5), samples=300)
    return [
        ("old default 0.25 diag(M(home))", {"m_bar_scale": 0.25}, None),
        ("single k, limits box", {"m_bar": list(full.m_bar)}, full.recommended),
        ("single k, home +- 0.5", {"m_bar": list(near.m_bar)}, near.recommended),
        ("per joint, home +- 0.5", {"m_bar": list(near.per_joint.m_bar)}, None),
        ("new default (per joint, limits box)", None, None),
    ], full, near


def _run(model, plant, limit, amplitude, params, t_extra=0.2):
    task = Trajectory.around(model, amplitude=amplitude)
    q0 = task.evaluate(0.0)[0] - 0.2
    t1, t2 = foptsmc.predefined_time_bound(n=model.n)
    t_check = BLEND + t1 + t2
    kw = dict(controller="foptsmc_tde", params=params, robot=model,
              trajectory=task.smooth_start(q0, BLEND), t_final=t_check + t_extra,
              torque_limit=limit)
    if plant is not None:
        kw["plant"] = plant
    with np.errstate(all="ignore"):
        try:
            run = foptsmc.simulate(**kw)
        except foptsmc.errors.FoptsmcError as exc:  # a plant that diverged
            return {"max_abs_e": None, "error": str(exc)[:200]}
    e = run.max_abs_error_after(t_check)
    g = run.guarantee
    out = {"max_abs_e": float(e) if np.isfinite(e) else None,
           "held": None if g is None else bool(g.held),
           "m_bar_option": run.options.get("m_bar", {}).get("m_bar")}
    if limit is not None:
        out["peak_cmd_over_limit"] = float(np.max(np.abs(run.tau_command).max(axis=0)
                                                  / np.array(limit)))
    return out


def _zoo_plant(src: pathlib.Path, folder: pathlib.Path):
    """(model file, plant file, effort limits or None): the actuators deleted (keys' ctrl
    emptied), frictionloss + 1 N m, a 1 kg payload at the last body's origin."""
    import mujoco
    from foptsmc.mujoco_variant import write_variant

    spec = mujoco.MjSpec.from_file(str(src))
    m = spec.compile()
    limit = []
    for j in range(m.njnt):
        lim = np.inf
        for a in range(m.nu):
            if m.actuator_trnid[a, 0] == j and m.actuator_forcelimited[a]:
                lim = float(np.max(np.abs(m.actuator_forcerange[a])) * abs(m.actuator_gear[a, 0]))
        if m.jnt_actfrclimited[j]:
            lim = min(lim, float(np.max(np.abs(m.jnt_actfrcrange[j]))))
        limit.append(lim)
    friction = [float(v) + 1.0 for v in m.dof_frictionloss]
    for act in list(spec.actuators):
        spec.delete(act)
    for key in spec.keys:
        key.ctrl = []
    bare = folder / f"{src.stem}-bare.xml"
    bare.write_text(spec.to_xml())
    plant = write_variant(bare, folder, frictionloss=friction, payload=1.0)
    return bare, plant, (None if not np.all(np.isfinite(limit)) else limit)


def main(argv):
    out_path = pathlib.Path(argv[0])
    zoo = pathlib.Path(argv[argv.index("--zoo") + 1]) if "--zoo" in argv else None
    rows = []
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        arms = []
        from foptsmc.mujoco_variant import write_variant
        for arm, (mjcf, urdf, limit, pos, amp) in SHIPPED.items():
            path = foptsmc.robots.mjcf_path(mjcf)
            for which, model in (("URDF model", Robot.builtin(urdf)),
                                 ("own MJCF model", Robot.from_mjcf(path))):
                plant = foptsmc.MujocoPlant(write_variant(
                    path, tmp, frictionloss=1.0, payload=1.0, payload_pos=pos,
                    joint_names=model.joint_names), timestep=1e-4)
                arms.append((f"{arm} (MuJoCo, {which})", model, plant, limit, amp))
        if zoo is not None:
            for rel in ZOO:
                src = zoo / rel
                if not src.is_file():
                    continue
                bare, plant_file, limit = _zoo_plant(src, tmp)
                model = Robot.from_mjcf(bare)
                arms.append((f"{src.stem} (Menagerie, MuJoCo, own MJCF model)", model,
                             foptsmc.MujocoPlant(plant_file, timestep=1e-4), limit, 0.3))
        for arm, amp in (("panda", 0.3), ("ur5", 0.2), ("xarm7", 0.3)):
            arms.append((f"{arm} (project's plant, own model)", Robot.builtin(arm), None,
                         "robot", amp))
        for label, model, plant, limit, amp in arms:
            configs, full, near = _configs(model)
            lim = list(model.torque_limit) if limit == "robot" else limit
            dflt = mbar.default_mbar(model)
            info = {"arm": label, "n": model.n, "d": full.d.tolist(),
                    "single_k_limits": list(full.recommended),
                    "single_k_home": list(near.recommended),
                    "per_joint_limits": full.per_joint.to_dict(),
                    "per_joint_home": near.per_joint.to_dict(),
                    "default_equals_limits_report": bool(np.array_equal(
                        dflt.m_bar, full.per_joint.m_bar)),
                    "runs": []}
            for name, params, _ in configs:
                r = _run(model, plant, lim, amp, params)
                info["runs"].append({"m_bar": name, **r})
                print(f"{label:55s} {name:38s} {r.get('max_abs_e')}", flush=True)
            rows.append(info)
    data = {"rows": rows, "wall_s": time.perf_counter() - t0,
            "numpy": np.__version__, "foptsmc": foptsmc.__version__}
    out_path.write_text(json.dumps(data, indent=1))
    return 0




def markdown(data: dict) -> str:
    """The tables of docs/unknown-dynamics.md ("M_bar per joint") from main()'s JSON."""
    def e(v):
        return "diverged" if v is None else f"{v:.2g}"

    def ks(v):
        return " / ".join(f"{x:.3g}" for x in v)

    lines = ["| arm | n | one k (limits box): k, worst contraction | per joint (limits box, "
             "the default): k_i | worst contraction | no diagonal below | 2-norm |",
             "|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        pj = r["per_joint_limits"]
        lines.append(f"| {r['arm']} | {r['n']} | {r['single_k_limits'][0]:.3g}, "
                     f"{r['single_k_limits'][1]:.4f} | {ks(pj['k'])} | "
                     f"{pj['contraction']:.4f} | {pj['lower_bound']:.4f} | "
                     f"{pj['norm2']:.3g} |")
    names = [x["m_bar"] for x in data["rows"][0]["runs"]]
    lines += ["", "| arm | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for r in data["rows"]:
        cells = []
        for x in r["runs"]:
            held = x.get("held")
            cells.append(e(x["max_abs_e"]) + ("" if held in (None, True) else ", not held"))
        lines.append(f"| {r['arm']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    if sys.argv[1:2] == ["--markdown"]:
        print(markdown(json.loads(pathlib.Path(sys.argv[2]).read_text())))
        sys.exit(0)
    sys.exit(main(sys.argv[1:]))
