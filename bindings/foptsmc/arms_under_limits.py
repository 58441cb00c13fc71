"""Arms under their own effort limits: the paper's law against the limit-respecting options
(issue "Unknown dynamics and real actuators", item 3, measured).

The paper's law (eq. 10) from a start off the trajectory at rest asks several times an arm's
effort limits at t = 0; under ``torque_limit="robot"`` the loop clips each joint on its
own, and on some arms the run never recovers.  The limit options of
:mod:`symbolic.actuator_limits` (bounded reaching ``tau_max``, speed protection ``v_max``)
are rows of the TDE laws; with the exact model, ``foptsmc_tde_hybrid`` is the paper's law
plus a time-delay estimate of the model's residual, which on the project's own plant
(the model itself, RK4) is only the discretisation residual -- so "the hybrid with the
exact model" is the paper's law with those options.  Rows:

* ``paper``: ``foptsmc``, Table 1 gains;
* ``hybrid``: ``foptsmc_tde_hybrid`` with every option off (what the residual alone does);
* ``bounded``: the hybrid with ``tau_max`` = the arm's effort limits;
* ``bounded + speed``: also ``v_max`` = the arm's velocity limits (``v_horizon`` 0.05 s).

Arms (:data:`ARMS`): the shipped xArm7 (``Robot.builtin("xarm7")``), the TALOS left arm
(torso_2_link to arm_left_7_link of ``talos_reduced.urdf`` from an installed
``example-robot-data``: not shipped, see ``robots/README.md``) about its default home (the
middle of its ranges, where the task itself needs 1.11x joint 2's limit: no law can track
it there) and about a lowered home (arm_left_2 = 0.4 rad, the task within 0.71x of every
limit), each with the URDF's ``<dynamics damping friction>`` as joint terms (in the model
and the plant alike) and with rigid bodies only (what a loader that ignores them, or a
rigid-body library, gives); and the shipped Panda (its URDF has no joint terms).  Each from 0.2 rad (the paper's offset) and 2 rad below the task's start, at rest,
on the arm's default task (:meth:`Trajectory.around`), 10 kHz, 10 s, on the project's plant.

Reported per run: max |q|, max |qd| / velocity limit, final |e| (max over joints over the
last second), the peak commanded |tau| / limit, the saturated share of samples, the
settling time to 1e-3 rad -- these from the logged samples (every 10th, 1 ms apart) -- and
the guarantee monitor's verdict (``run.guarantee``, which sees every sample, with the joints
it flags).  ``python -m foptsmc.arms_under_limits [OUT.json]`` prints the table of
``docs/unknown-dynamics.md``.
"""
from __future__ import annotations

import json
import pathlib
import sys

import numpy as np

T_FINAL = 10.0
DT = 1e-4
OFFSETS = (0.2, 2.0)
LAWS = ("paper", "hybrid", "bounded", "bounded + speed")
#: TALOS: arm_left_2 of the lowered home (rad); the other joints keep the default home.
TALOS_LOWERED = 0.4
TALOS_FILE = "cmeel.prefix/share/example-robot-data/robots/talos_data/robots/talos_reduced.urdf"


def talos_path() -> pathlib.Path | None:
    """``talos_reduced.urdf`` of an installed ``example-robot-data``, or None."""
    from importlib import metadata
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    path = pathlib.Path(str(dist.locate_file(TALOS_FILE)))
    return path if path.is_file() else None


def talos_arm(lowered: bool = False, rigid: bool = False):
    """The TALOS left arm (7 joints, torso_2_link to arm_left_7_link), with the file's joint
    terms (``rigid``: without them); ``lowered``: home with arm_left_2 =
    :data:`TALOS_LOWERED`.  Needs ``example-robot-data`` installed
    (``pip install example-robot-data==6.0.0``)."""
    import foptsmc
    from .errors import InvalidInputError
    path = talos_path()
    if path is None:
        raise InvalidInputError("the TALOS arm needs the example-robot-data package "
                                "(pip install example-robot-data==6.0.0); foptsmc does not "
                                "ship its URDF (licence: see foptsmc/robots/README.md)")
    kw = dict(root="torso_2_link", tip="arm_left_7_link", **_rigid(rigid))
    name = "talos_left_arm" + ("_rigid" if rigid else "")
    if not lowered:
        return foptsmc.Robot.from_urdf(path, name=name, **kw)
    home = list(foptsmc.Robot.from_urdf(path, name=name, **kw).home)
    home[1] = TALOS_LOWERED
    return foptsmc.Robot.from_urdf(path, name=name + "_lowered", home=home, **kw)


def xarm7(rigid: bool = False):
    """The shipped xArm7 (``Robot.builtin("xarm7")``: the file's damping and friction as
    joint terms); ``rigid``: its rigid bodies only."""
    import foptsmc
    if not rigid:
        return foptsmc.Robot.builtin("xarm7")
    return foptsmc.Robot.from_urdf(foptsmc.robots.path("xarm7"), name="xarm7_rigid",
                                   **_rigid(True))


def _rigid(rigid: bool) -> dict:
    return {"damping": 0.0, "friction": 0.0} if rigid else {}


#: The arms of the table: label -> (factory, needs example-robot-data).
ARMS = {
    "xArm7, rigid bodies": (lambda: xarm7(rigid=True), False),
    "xArm7, URDF joint terms": (xarm7, False),
    "TALOS arm, rigid bodies": (lambda: talos_arm(rigid=True), True),
    "TALOS arm, URDF joint terms": (talos_arm, True),
    "TALOS arm lowered, rigid bodies": (lambda: talos_arm(lowered=True, rigid=True), True),
    "TALOS arm lowered, URDF joint terms": (lambda: talos_arm(lowered=True), True),
    "Panda": (lambda: __import__("foptsmc").Robot.panda(), False),
}


def arms(include_talos: bool = True) -> dict:
    """{label: Robot} of :data:`ARMS` (the TALOS rows only when example-robot-data is
    installed)."""
    have_talos = include_talos and talos_path() is not None
    return {label: make() for label, (make, talos) in ARMS.items() if have_talos or not talos}


def law_options(law: str, robot) -> dict:
    """``controller`` and ``params`` of simulate for a row of :data:`LAWS`."""
    if law == "paper":
        return {"controller": "foptsmc"}
    params = {}
    if law in ("bounded", "bounded + speed"):
        params["tau_max"] = list(robot.torque_limit)
    if law == "bounded + speed":
        params["v_max"] = list(robot.velocity_limit)
    if law not in LAWS:
        raise ValueError(f"unknown row {law!r}; rows: {', '.join(LAWS)}")
    return {"controller": "foptsmc_tde_hybrid", "params": params or None}


def run(robot, law: str, offset: float, t_final: float = T_FINAL, log_every: int = 10):
    """One run: the arm's default task, ``offset`` rad below its start, at rest, under
    the arm's own effort limits."""
    import foptsmc
    task = robot.default_trajectory()
    q0 = task.evaluate(0.0)[0] - offset
    return foptsmc.simulate(robot=robot, trajectory=task, q0=q0, t_final=t_final, dt=DT,
                            torque_limit="robot", log_every=log_every,
                            **law_options(law, robot))


def row(arm: str, robot, law: str, offset: float, result) -> dict:
    """The measured quantities of one run (see the module docstring)."""
    from . import metrics
    lim = np.array(robot.torque_limit)
    vel = np.array(robot.velocity_limit)
    e = np.abs(result.e)
    last = result.t >= result.t[-1] - 1.0
    g = result.guarantee
    flags = []
    if g is not None:
        for i, jn in enumerate(robot.joint_names):
            if g.diverged[i]:
                flags.append(f"{jn} diverged")
    return {
        "arm": arm, "law": law, "offset_rad": offset,
        "max_abs_q": float(np.abs(result.q).max()),
        "max_speed_over_limit": float((np.abs(result.qd).max(axis=0) / vel).max()),
        "final_abs_e": float(e[last].max()),
        "peak_command_over_limit": float((np.abs(result.tau_command).max(axis=0) / lim).max()),
        "saturated": float(np.mean(result.saturation)),
        "settling_s": metrics.settling_time(result.t, result.e, 1e-3),
        "held": None if g is None else bool(g.held),
        "diverged_joints": flags,
        "speed_ok": None if g is None or g.speed_ok is None else bool(all(g.speed_ok)),
        "position_ok": None if g is None or g.position_ok is None else bool(all(g.position_ok)),
    }


def table(include_talos: bool = True, offsets=OFFSETS, laws=LAWS,
          t_final: float = T_FINAL) -> list[dict]:
    rows = []
    for arm, robot in arms(include_talos).items():
        for offset in offsets:
            for law in laws:
                rows.append(row(arm, robot, law, offset, run(robot, law, offset, t_final)))
    return rows


def markdown(rows: list[dict]) -> str:
    lines = ["| arm | start | law | max abs q (rad) | max abs qd / limit | final abs e (rad) | "
             "peak cmd / limit | saturated | settled (1e-3 rad) | monitor |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        settle = "never" if r["settling_s"] is None else f"{r['settling_s']:.2f} s"
        if r["held"] is None:
            verdict = "-"
        else:
            verdict = "held" if r["held"] else "**not held**"
            if r["diverged_joints"]:
                verdict += f", {len(r['diverged_joints'])} diverged"
            if r["speed_ok"] is False:
                verdict += ", over speed"
        lines.append(f"| {r['arm']} | {r['offset_rad']:g} rad | {r['law']} | "
                     f"{r['max_abs_q']:.3g} | {r['max_speed_over_limit']:.3g} | "
                     f"{r['final_abs_e']:.2g} | {r['peak_command_over_limit']:.3g} | "
                     f"{r['saturated']:.3f} | {settle} | {verdict} |")
    return "\n".join(lines)


if __name__ == "__main__":  # python -m foptsmc.arms_under_limits [OUT.json]
    measured = table()
    print(markdown(measured))
    if len(sys.argv) > 1:
        pathlib.Path(sys.argv[1]).write_text(json.dumps(measured, indent=2))
