"""``foptsmc reproduce``: the paper's Section 4 for FoPtSMC and the comparison controller,
in C -- Figures 2-4, the data behind them, and a metrics table.

Controllers compared (10 s, 10 kHz, Table 1, x(0) = (-0.2, -0.2, -0.2), xd(0) = 0):

* ``foptsmc`` -- Table 1 gains and the phi bound of the README;
* ``baseline`` -- the restatement of ref. 31 with the starting gains of
  ``baseline-controller.md`` (k1 = 1, k2 = 0.2, g1 = 1.8, g2 = 1.5, kappa0 = 0.5,
  kappa1 = 5, rho_a = 5, alpha = 0.01);
* ``baseline_matched`` -- the same with kappa1 raised until its largest peak |tau| equals
  FoPtSMC's (within 2 %, by bisection): the "similar peak torque" criterion of a fair
  comparison, computed, not chosen by hand.

With ``practice=True`` (the command line's default; ``--no-practice`` skips it) the
practice section of :mod:`foptsmc.practice` follows -- the PUMA 560 under its real torque
limits, boundary layers, dt -- and writes its own files beside these, which it leaves
unchanged.
"""
from __future__ import annotations

import dataclasses
import json
import pathlib

import numpy as np

from . import metrics
from .params import BaselineParams, FoPtSMCParams, predefined_time_bound
from .simulate import simulate

#: The series saved for the paper's runs (no torque limit: tau_command would equal tau).
SAVED = ("q", "qd", "q_des", "qd_des", "e", "tau", "sigma")

LABELS = {"foptsmc": "FoPtSMC (Table 1)",
          "baseline": "baseline, restated ref. 31 (reference gains)",
          "baseline_matched": "baseline, peak-torque matched",
          "computed_torque": "computed torque, peak-torque matched (kd = 2 sqrt(kp))",
          "super_twisting": "super-twisting on eq. 6 (gains from the ST condition)",
          "super_twisting_layer": "super-twisting, error layer 1e-4 rad"}

#: Laws compared in the metrics table (and saved in the data file) but not drawn: the
#: figures stay those of FoPtSMC and the baseline.
TABLE_ONLY = ("computed_torque", "super_twisting", "super_twisting_layer")


def matched_computed_torque(target_peak: float, t_final: float, dt: float, tol: float = 0.02,
                            lo: float = 1.0, hi: float = 1e6, max_iter: int = 40) -> dict:
    """computed_torque gains {kp, kd = 2 sqrt(kp)} (critically damped) whose max_j peak
    |tau_j| ~= target_peak (bisection in log kp; at t = 0 the torque is M (qdd_d - kd edot
    - kp e) + h, growing with kp)."""
    def peak(kp: float) -> float:
        p = {"kp": kp, "kd": 2.0 * np.sqrt(kp)}
        return float(np.abs(simulate("computed_torque", t_final=t_final, dt=dt,
                                     params=p).tau).max())

    for _ in range(max_iter):
        mid = float(np.sqrt(lo * hi))
        value = peak(mid)
        if abs(value - target_peak) <= tol * target_peak:
            break
        lo, hi = (mid, hi) if value < target_peak else (lo, mid)
    return {"kp": mid, "kd": 2.0 * float(np.sqrt(mid))}


def run_table_only(runs: dict, t_final: float, dt: float) -> dict:
    """The runs of :data:`TABLE_ONLY` on the paper's scenario: computed torque matched to
    FoPtSMC's peak torque (as baseline_matched), super-twisting with its defaults (the
    gains' condition of symbolic/laws/super_twisting.py with the measured L)."""
    target = float(np.abs(runs["foptsmc"].tau).max())
    ct = matched_computed_torque(target, t_final=min(t_final, 0.05), dt=dt)
    return {"computed_torque": simulate("computed_torque", t_final=t_final, dt=dt, params=ct),
            "super_twisting": simulate("super_twisting", t_final=t_final, dt=dt),
            "super_twisting_layer": simulate("super_twisting", t_final=t_final, dt=dt,
                                             params={"error_layer": 1e-4})}


def matched_baseline(target_peak: float, t_final: float, dt: float, tol: float = 0.02,
                     lo: float = 5.0, hi: float = 5000.0, max_iter: int = 30) -> BaselineParams:
    """BaselineParams with kappa1 such that max_j peak |tau_j| ~= target_peak (bisection in
    log kappa1; peak torque grows monotonically with kappa1 over this range)."""
    def peak(kappa1: float) -> float:
        p = BaselineParams(kappa1=kappa1)
        return float(np.abs(simulate("baseline", t_final=t_final, dt=dt, params=p).tau).max())

    for _ in range(max_iter):
        mid = float(np.sqrt(lo * hi))
        value = peak(mid)
        if abs(value - target_peak) <= tol * target_peak:
            break
        lo, hi = (mid, hi) if value < target_peak else (lo, mid)
    return BaselineParams(kappa1=mid)


def run_all(t_final: float = 10.0, dt: float = 1e-4, match: bool = True,
            progress: bool = False) -> dict:
    from tqdm import tqdm

    stages = ["foptsmc", "baseline"] + (["baseline_matched"] if match else [])
    # disable=None: a bar only when asked for and stderr is a terminal.
    bar = tqdm(stages, desc="reproduce", unit="run", disable=None if progress else True)
    runs = {}
    for name in bar:
        bar.set_postfix_str(name)
        if name == "foptsmc":
            runs[name] = simulate("foptsmc", t_final=t_final, dt=dt, params=FoPtSMCParams())
        elif name == "baseline":
            runs[name] = simulate("baseline", t_final=t_final, dt=dt, params=BaselineParams())
        else:
            target = float(np.abs(runs["foptsmc"].tau).max())
            # The peak happens in the first instants: match it on a short run.
            params = matched_baseline(target, t_final=min(t_final, 0.5), dt=dt)
            runs[name] = simulate("baseline", t_final=t_final, dt=dt, params=params)
    return runs


def table(runs: dict, t_bound: float, dt: float) -> dict:
    rows = {}
    for name, r in runs.items():
        params = r.params.values if hasattr(r.params, "values") and not \
            dataclasses.is_dataclass(r.params) else dataclasses.asdict(r.params)
        rows[name] = {"label": LABELS[name], "params": params,
                      **metrics.compute(r.t, r.e, r.tau, dt, t_bound)}
    return rows


def _fmt(v, spec=".3g"):
    if v is None:
        return "n/a (not within run)"
    if isinstance(v, list):
        return " / ".join("n/a" if x is None else format(x, spec) for x in v)
    return format(v, spec)


def to_markdown(rows: dict, t1: float, t2: float, t_final: float, dt: float) -> str:
    names = list(rows)
    lines = [
        f"Paper scenario, {t_final:g} s at {1 / dt:g} Hz; predefined-time bound "
        f"T1 + T2 = {t1:.4f} + {t2:.4f} = {t1 + t2:.4f} s. Per-joint values are joint 1 / 2 / 3.",
        "",
        "| metric | " + " | ".join(rows[n]["label"] for n in names) + " |",
        "|---|" + "---|" * len(names),
    ]
    spec = [("IAE (rad s)", "iae", ".3e"), ("ISE (rad^2 s)", "ise", ".3e"),
            ("time until |e|_inf stays < 1e-3 rad (s)", "settling_time_1e-3", ".4f"),
            ("time until |e|_inf stays < 1e-6 rad (s)", "settling_time_1e-6", ".4f"),
            ("max |e| for t >= T1 + T2 (rad)", "max_abs_e_after_bound", ".3e"),
            ("peak |tau| (N m)", "peak_abs_tau", ".1f"), ("RMS tau (N m)", "rms_tau", ".2f"),
            ("total variation of tau (N m)", "total_variation_tau", ".3e")]
    for label, key, fmt in spec:
        cell = label.replace("|", "\\|")  # a literal | inside a Markdown table cell
        lines.append(f"| {cell} | " + " | ".join(_fmt(rows[n][key], fmt) for n in names) + " |")
    bound = {n: (f"{t1 + t2:.4f}" if n == "foptsmc" else
                 "none (exponential)" if n == "computed_torque" else "none (finite-time)")
             for n in names}
    lines.append("| predefined-time bound T1 + T2 (s) | " + " | ".join(bound[n] for n in names)
                 + " |")
    if "baseline_matched" in rows:
        lines += ["", f"baseline_matched uses kappa1 = "
                      f"{rows['baseline_matched']['params']['kappa1']:.4g}."]
    if "computed_torque" in rows:
        p = rows["computed_torque"]["params"]
        lines += ["", f"computed_torque uses kp = {p['kp']:.4g}, kd = {p['kd']:.4g} "
                      "(kd = 2 sqrt(kp), peak |tau| matched to FoPtSMC's)."]
    if "super_twisting" in rows:
        lines += ["", "super_twisting uses its defaults (k1 = 10, k2 = 6: k2 > L, "
                      "k1^2 >= 4 L (k2 + L) / (k2 - L) with L = 2.5 rad/s^3 measured; "
                      "the surface gains of Table 1)."]
    return "\n".join(lines) + "\n"


def figures(runs: dict, out: pathlib.Path, t_bound: float) -> list[pathlib.Path]:
    from . import _extras
    matplotlib = _extras.require("matplotlib", "the figures of foptsmc reproduce")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"foptsmc": "tab:blue", "baseline": "tab:orange", "baseline_matched": "tab:green"}
    ref = runs["foptsmc"]
    paths = []

    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(ref.t, ref.q_des[:, i], "k--", lw=1.5, label="desired $x_d$")
        for name, r in runs.items():
            ax.plot(r.t, r.q[:, i], color=colors[name], lw=1, label=LABELS[name])
        ax.set_ylabel(f"$x_{i + 1}$ (rad)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Figure 2: position tracking under uncertain dynamics")
    fig.tight_layout()
    paths.append(out / "fig2_position_tracking.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    for i in range(3):
        for name, r in runs.items():
            axes[i, 0].plot(r.t, r.e[:, i], color=colors[name], lw=1, label=LABELS[name])
            axes[i, 1].semilogy(r.t, np.maximum(np.abs(r.e[:, i]), 1e-12), color=colors[name],
                                lw=0.6, label=LABELS[name])
        for ax in axes[i]:
            ax.axvline(t_bound, color="k", ls=":", lw=1)
            ax.grid(alpha=0.3)
        axes[i, 0].set_ylabel(f"$\\varepsilon_{i + 1}$ (rad)")
        axes[i, 1].set_ylabel(f"$|\\varepsilon_{i + 1}|$ (rad)")
        axes[i, 1].set_ylim(1e-12, 2)
    axes[0, 0].legend(loc="lower right", fontsize=8)
    axes[0, 1].text(t_bound, 0.1, " $T_1 + T_2$", fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    axes[-1, 1].set_xlabel("time (s)")
    axes[0, 0].set_title("tracking error")
    axes[0, 1].set_title("|tracking error|, log scale (floor 1e-12)")
    fig.suptitle("Figure 3: tracking error under uncertain dynamics")
    fig.tight_layout()
    paths.append(out / "fig3_tracking_error.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(3, 2, figsize=(12, 8))
    zoom = (ref.t >= t_bound) & (ref.t <= t_bound + 0.02)
    for i in range(3):
        for name, r in runs.items():
            axes[i, 0].plot(r.t, r.tau[:, i], color=colors[name], lw=0.6, label=LABELS[name])
            axes[i, 1].plot(r.t[zoom], r.tau[zoom, i], color=colors[name], lw=0.8,
                            marker=".", ms=2, label=LABELS[name])
        axes[i, 0].set_ylabel(f"$v_{i + 1}$ (N m)")
        for ax in axes[i]:
            ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[0, 0].set_title("control torque, whole run")
    axes[0, 1].set_title("zoom: 20 ms after $T_1 + T_2$ (every sample; chattering and "
                         "$D^{1+\\alpha}$ impulses)", fontsize=9)
    axes[-1, 0].set_xlabel("time (s)")
    axes[-1, 1].set_xlabel("time (s)")
    fig.suptitle("Figure 4: control input under uncertain dynamics")
    fig.tight_layout()
    paths.append(out / "fig4_control_torque.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)
    return paths


def save_data(runs: dict, out: pathlib.Path) -> pathlib.Path:
    arrays = {"t": runs["foptsmc"].t}
    for name, r in runs.items():
        for key in SAVED:
            arrays[f"{name}__{key}"] = getattr(r, key)
    path = out / "reproduce_data.npz"
    np.savez_compressed(path, **arrays)
    return path


def reproduce(out: str | pathlib.Path = "results/reproduce", t_final: float = 10.0,
              dt: float = 1e-4, match: bool = True, progress: bool = False,
              practice: bool = False, practice_options: dict | None = None,
              engine: bool = False) -> dict:
    """Run, plot, tabulate; return {"files": [...], "table": rows} (and "practice": the
    practice report when ``practice``).

    ``practice``: also the practice section (:mod:`foptsmc.practice`: the PUMA 560 under
    its torque limits, boundary layers, dt), with runs of ``t_final`` at ``dt`` and
    ``practice_options`` passed to :func:`foptsmc.practice.run`; its files
    (``practice.md``, ``practice.json``, ``practice_*.png``) are written beside the
    paper's, which it leaves unchanged.  ``foptsmc reproduce`` turns it on
    (``--no-practice`` skips it).

    ``engine``: also the independent-engine section (:mod:`foptsmc.real_arms`: Menagerie
    arms x model with / without joint terms x own plant / MuJoCo, ``real_arms.md``; and
    :mod:`foptsmc.unknown_dynamics`: dry friction and a payload no model holds, the laws
    side by side, TDE's rate and noise limits, ``unknown_dynamics.md``; and
    :mod:`foptsmc.zoo`: every Menagerie arm file as downloaded, every law, 10 kHz and
    1 kHz, ``zoo.md``), skipped
    with a message when ``mujoco`` is not installed; ``foptsmc reproduce`` turns it on
    (``--no-engine`` skips it)."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t1, t2 = predefined_time_bound()
    runs = run_all(t_final, dt, match, progress)
    every = {**runs, **run_table_only(runs, t_final, dt)}
    rows = table(every, t1 + t2, dt)
    files = figures(runs, out, t1 + t2)
    files.append(save_data(every, out))
    md = out / "metrics.md"
    md.write_text(to_markdown(rows, t1, t2, t_final, dt))
    js = out / "metrics.json"
    js.write_text(json.dumps({"t_final": t_final, "dt": dt, "T1": t1, "T2": t2,
                              "controllers": rows}, indent=2))
    files += [md, js]
    result = {"files": files, "table": rows}
    if practice:
        from . import practice as _practice

        report = _practice.run(t_final=t_final, dt=dt, progress=progress,
                               **(practice_options or {}))
        result["files"] += _practice.write(report, out)
        result["practice"] = report
    if engine:
        from . import real_arms, unknown_dynamics, zoo
        result["files"] += real_arms.write(out)
        result["files"] += unknown_dynamics.write(out)
        result["files"] += zoo.write(out)
        result["files"] += study_figures(out)
    return result


#: The published friction x payload map (docs/robustness-map.md), found from a source tree.
ROBUSTNESS_MAP = pathlib.Path("studies/published/panda_mujoco_robustness_map/robustness_map.csv")


def study_figures(out: pathlib.Path) -> list[pathlib.Path]:
    """The studies as pictures (:mod:`foptsmc.figures`): ``unknown_dynamics.png`` and
    ``zoo.png`` from the sections' ``unknown_dynamics.json`` and ``zoo.json`` (when they
    were written) and ``robustness_map.png`` from the published map (when run from the
    source tree, where it is)."""
    from . import figures as study

    files = []
    data = out / "unknown_dynamics.json"
    if data.is_file():
        files.append(study.errors_by_arm_law(
            study.unknown_dynamics_rows(json.loads(data.read_text())),
            out / "unknown_dynamics.png",
            title="unknown friction and payload on MuJoCo: max |e| after the smooth start "
                  "+ T1 + T2"))
    zoo = out / "zoo.json"
    if zoo.is_file():
        rows = study.zoo_rows(json.loads(zoo.read_text()))
        if rows:
            files.append(study.errors_by_arm_law(
                rows, out / "zoo.png", title="the Menagerie zoo: max |e| after the smooth "
                                             "start + T1 + T2"))
    if ROBUSTNESS_MAP.is_file():
        files.append(study.robustness_heatmap(
            study.read_robustness_csv(ROBUSTNESS_MAP), out / "robustness_map.png",
            title="MuJoCo Panda: max |e| after 3.96 s, frictionloss x payload"))
    return files
