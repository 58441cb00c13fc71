"""Unknown dynamics on an independent physics engine: which law settles when the arm has
dry friction and a payload that no model of the controller holds.

MuJoCo's Menagerie Panda and UR5e (``tests/data/mjcf``: armature and damping as shipped)
with ``frictionloss`` on every joint and a 1 kg payload on the last link
(:func:`foptsmc.mujoco_variant.write_variant`), at their effort limits, from 0.2 rad off the
task's start with a 1 s smooth start (:meth:`foptsmc.Trajectory.smooth_start`).  Laws:

* the paper's FoPtSMC on the project's URDF of the arm (no joint terms; for the UR5e the
  UR5's rigid bodies), and on the MJCF's own model (rigid bodies, armature, damping);
* FoPtSMC + TDE (``foptsmc_tde``) on the URDF, M_bar from :func:`foptsmc.mbar.admissible_mbar`
  on that model over home +- 0.5 rad;
* the hybrid (``foptsmc_tde_hybrid``) on the MJCF's model;
* computed torque and super-twisting on the MJCF's model (their defaults).

Then the honest failure modes of TDE: the controller rate (1, 2, 5, 10 kHz), and noise on
the measured q and qd (with and without the ``accel_filter`` low-pass).  Used by
``foptsmc reproduce`` (its independent-engine section) and ``docs/unknown-dynamics.md``
(``python -m foptsmc.unknown_dynamics OUT``).  Needs the ``mujoco`` extra.
"""
from __future__ import annotations

import json
import pathlib
import sys
import tempfile

import numpy as np

BLEND = 1.0
PAYLOAD = 1.0
ARMS = {  # name: (MJCF, effort limits, payload position in the last link, task amplitude)
    "panda": ("panda", [87.0] * 4 + [12.0] * 3, (0.0, 0.0, 0.107), 0.3),
    "ur5": ("ur5e", [150.0] * 3 + [28.0] * 3, (0.0, 0.1, 0.0), 0.2),
}
LAWS = (  # label, law, model ("urdf" | "mjcf")
    ("FoPtSMC (paper), URDF model", "foptsmc", "urdf"),
    ("FoPtSMC (paper), MJCF model", "foptsmc", "mjcf"),
    ("FoPtSMC + TDE, URDF's M_bar", "foptsmc_tde", "urdf"),
    ("FoPtSMC + TDE hybrid, MJCF model", "foptsmc_tde_hybrid", "mjcf"),
    ("computed torque, MJCF model", "computed_torque", "mjcf"),
    ("super-twisting, MJCF model", "super_twisting", "mjcf"),
)


class _Arm:
    """One arm's models, plant files and M_bar."""

    def __init__(self, arm: str, friction: float, folder: pathlib.Path):
        import foptsmc
        from . import mbar
        from .mujoco_variant import write_variant

        mjcf, self.limit, payload_pos, self.amplitude = ARMS[arm]
        path = foptsmc.robots.mjcf_path(mjcf)
        self.models = {"urdf": foptsmc.Robot.builtin(arm), "mjcf": foptsmc.Robot.from_mjcf(path)}
        self.plant_files = {k: write_variant(path, folder, frictionloss=friction,
                                             payload=PAYLOAD, payload_pos=payload_pos,
                                             joint_names=m.joint_names)
                            for k, m in self.models.items()}
        urdf = self.models["urdf"]
        home = np.array(urdf.home)
        rep = mbar.admissible_mbar(urdf, box=(home - 0.5, home + 0.5), samples=300)
        self.m_bar = list(rep.m_bar)
        self.k = rep.recommended[0]

    def run(self, law: str, model: str, dt: float = 1e-4, noise=None, params=None):
        import foptsmc

        robot = self.models[model]
        params = dict(params or {})
        if law == "foptsmc_tde":
            params.setdefault("m_bar", self.m_bar)
        task = foptsmc.Trajectory.around(robot, amplitude=self.amplitude)
        q0 = task.evaluate(0.0)[0] - 0.2
        t1, t2 = foptsmc.predefined_time_bound(n=robot.n)
        t_check = BLEND + t1 + t2
        plant = foptsmc.MujocoPlant(self.plant_files[model], timestep=min(dt, 1e-4))
        run = foptsmc.simulate(controller=law, params=params or None, robot=robot,
                               plant=plant, trajectory=task.smooth_start(q0, BLEND), dt=dt,
                               t_final=t_check + 0.5, torque_limit=self.limit,
                               noise_std=noise or 0.0, seed=1 if noise else None)
        peak = np.abs(run.tau_command).max(axis=0) / np.array(self.limit)
        g = run.guarantee
        return {"max_abs_e_after": run.max_abs_error_after(t_check),
                "peak_command_over_limit": float(peak.max()),
                "saturated_fraction": float(np.max(run.saturation)),
                "held": None if g is None else bool(g.held)}


def table(frictions=(0.5, 1.0)) -> dict:
    """Every run of the section (see the module docstring), as plain data."""
    rows, rates, noise = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for arm in ARMS:
            for friction in frictions:
                a = _Arm(arm, friction, pathlib.Path(tmp))
                for label, law, model in LAWS:
                    rows.append({"arm": arm, "friction": friction, "law": label,
                                 **a.run(law, model)})
                if friction != max(frictions):
                    continue
                for label, law, model in LAWS[2:4]:
                    for dt in (1e-3, 5e-4, 2e-4, 1e-4):
                        rates.append({"arm": arm, "law": label, "rate_hz": round(1 / dt),
                                      **a.run(law, model, dt=dt)})
                    for std, filt in ((1e-5, 0.0), (1e-5, 2e-3)):
                        noise.append({"arm": arm, "law": label, "noise_q": std,
                                      "noise_qd": 100 * std, "accel_filter": filt,
                                      **a.run(law, model, noise=(std, 100 * std),
                                              params={"accel_filter": filt})})
    return {"payload_kg": PAYLOAD, "blend_s": BLEND, "rows": rows, "rates": rates,
            "noise": noise}


def _e(v) -> str:
    return "diverged" if v is None or not np.isfinite(v) else f"{v:.2g}"


def _held(v) -> str:
    return "-" if v is None else ("held" if v else "**not held**")


def markdown(data: dict) -> str:
    lines = [f"# Unknown dynamics on MuJoCo (friction and a {data['payload_kg']:g} kg payload "
             "the controller does not know)", "",
             "max |e| after the smooth start + T1 + T2 (rad); peak command over the effort "
             "limit; the monitor's verdict (FoPtSMC laws).  10 kHz, MuJoCo at 1e-4 s.", "",
             "| arm | frictionloss (N m) | law | max abs e | peak cmd / limit | saturated | "
             "monitor |", "|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        lines.append(f"| {r['arm']} | {r['friction']:g} | {r['law']} | "
                     f"{_e(r['max_abs_e_after'])} | {r['peak_command_over_limit']:.2f} | "
                     f"{r['saturated_fraction']:.3f} | {_held(r['held'])} |")
    lines += ["", "## TDE and the controller rate (frictionloss 1 N m)", "",
              "| arm | law | rate (Hz) | max abs e | peak cmd / limit |", "|---|---|---|---|---|"]
    for r in data["rates"]:
        lines.append(f"| {r['arm']} | {r['law']} | {r['rate_hz']} | {_e(r['max_abs_e_after'])} "
                     f"| {r['peak_command_over_limit']:.2f} |")
    lines += ["", "## TDE and measurement noise (10 kHz, frictionloss 1 N m)", "",
              "| arm | law | noise q (rad) | noise qd (rad/s) | accel_filter (s) | max abs e "
              "| peak cmd / limit |", "|---|---|---|---|---|---|---|"]
    for r in data["noise"]:
        lines.append(f"| {r['arm']} | {r['law']} | {r['noise_q']:g} | {r['noise_qd']:g} | "
                     f"{r['accel_filter']:g} | {_e(r['max_abs_e_after'])} | "
                     f"{r['peak_command_over_limit']:.2f} |")
    return "\n".join(lines) + "\n"


def write(out: pathlib.Path) -> list[pathlib.Path]:
    """The section's files in ``out`` (skipped with a message without ``mujoco``)."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        print("unknown-dynamics section skipped: pip install 'foptsmc[mujoco]'")
        return []
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    data = table()
    md, js = out / "unknown_dynamics.md", out / "unknown_dynamics.json"
    md.write_text(markdown(data))
    js.write_text(json.dumps(data, indent=2))
    return [md, js]


if __name__ == "__main__":  # pragma: no cover
    for f in write(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/unknown")):
        print("wrote", f)
