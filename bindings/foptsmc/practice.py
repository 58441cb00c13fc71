"""The practice section of ``foptsmc reproduce``: where the paper's claims hold on a real
arm, measured (a practice review's figures, reproduced by this code: ``docs/results.md``).

Two studies, both on the PUMA 560 and the paper's trajectory, in C:

1. **Torque limits.**  Settling time to ``band`` (1e-3 rad) against the size of the initial
   error e0 (0.2 ... 6 rad; q0 = q_des(0) + e0 s with sign patterns s, default
   (-,-,-), (+,+,+), (+,-,+), (-,+,-)) and the initial speed v (0, 10, 50 rad/s;
   qd0 = v s, the velocity pointing away from the target), with no torque limit (the
   paper) and with the robot's limits (AKB Table 7: 97.6 / 186.4 / 89.4 N m; the plant
   receives clip(tau)).  A run that never re-enters the band is reported "not settled", one
   whose state stops being finite "diverged": nothing is dropped.  T1 + T2 is marked.
2. **Chattering and boundary layers** (the paper's initial condition): error band (max |e|
   over joints for t >= 3 s), total variation of tau per second and high-frequency rms of
   tau (tau minus its centred 10 ms moving mean) of joint 2 over t in [3, t_final], for
   boundary_layer phi in {0, 1e-3, 1e-2, 1e-1} with and without error_layer 1e-4, for the
   paper's law at dt = 1e-3, 1e-4, 1e-5, and with a3 = 0 (the relay rho sign(sigma) alone).

Everything is measured by :func:`run` and written by :func:`write` (Markdown table, JSON,
two PNG figures); nothing is typed in by hand.
"""
from __future__ import annotations

import json
import math
import pathlib
import time

import numpy as np

from .arrays import integer
from .errors import FoptsmcError
from .metrics import settling_time
from .params import FoPtSMCParams, predefined_time_bound
from .robot import Robot
from .simulate import simulate

SIZES = (0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0)
SPEEDS = (0.0, 10.0, 50.0)
PATTERNS = ((-1, -1, -1), (1, 1, 1), (1, -1, 1), (-1, 1, -1))
PHIS = (0.0, 1e-3, 1e-2, 1e-1)
ERROR_LAYERS = (0.0, 1e-4)
DTS = (1e-3, 1e-4, 1e-5)
JOINT = 1           # joint 2 (0-based index)
WINDOW_START = 3.0  # s
MOVING_MEAN = 0.01  # s
WORKERS = 2         # threads running the independent runs (1: one after the other)


# --- study 1: torque limits ------------------------------------------------------------------
def _one_settling_run(q0, qd0, limit, t_final, dt, band):
    try:
        r = simulate(t_final=t_final, dt=dt, q0=q0, qd0=qd0, torque_limit=limit)
    except FoptsmcError as exc:
        return {"status": "diverged", "settling_time": None, "message": str(exc),
                "peak_command": None, "saturation": None, "final_error": None}
    ts = settling_time(r.t, r.e, band)
    return {"status": "settled" if ts is not None else "not settled",
            "settling_time": ts,
            "peak_command": np.abs(r.tau_command).max(axis=0).tolist(),
            "saturation": r.saturation.tolist(),
            "final_error": float(np.abs(r.e[-1]).max())}


def _map(fn, tasks, workers, progress, desc):
    """[fn(t) for t in tasks], in order, on ``workers`` threads (each run is one C call
    that releases the GIL and owns its controller and plant: the results are the serial
    ones, bit for bit)."""
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(tasks), desc=desc, unit="run", disable=None)

    def step(t):
        r = fn(t)
        if bar is not None:
            bar.update()
        return r

    try:
        if workers <= 1 or len(tasks) <= 1:
            return [step(t) for t in tasks]
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=workers) as ex:
            return list(ex.map(step, tasks))
    finally:
        if bar is not None:
            bar.close()


def limits_study(t_final=10.0, dt=1e-4, sizes=SIZES, speeds=SPEEDS, patterns=PATTERNS,
                 band=1e-3, progress=False, workers=WORKERS) -> dict:
    robot = Robot.puma560()
    limit = np.array(robot.torque_limit, dtype=float)
    q_des0 = robot.default_trajectory().evaluate(0.0)[0]
    cases = [(v, e, lim) for v in speeds for e in sizes for lim in ("none", "robot")]
    tasks = [(v, e, lim, np.asarray(s, dtype=float)) for v, e, lim in cases for s in patterns]

    def one(task):
        v, e, lim, s = task
        res = _one_settling_run(q_des0 + e * s, v * s, None if lim == "none" else limit,
                                t_final, dt, band)
        res["pattern"] = s.tolist()
        return res

    results = _map(one, tasks, workers, progress, "practice: torque limits")
    rows = []
    for k, (v, e, lim) in enumerate(cases):
        runs = results[k * len(patterns):(k + 1) * len(patterns)]
        ts = [r["settling_time"] for r in runs if r["settling_time"] is not None]
        peaks = [max(r["peak_command"]) for r in runs if r["peak_command"] is not None]
        rows.append({"error": e, "speed": v, "limits": lim,
                     "settling_min": min(ts) if ts else None,
                     "settling_median": float(np.median(ts)) if ts else None,
                     "settling_max": max(ts) if ts else None,
                     "settled": len(ts), "not_settled": sum(r["status"] == "not settled"
                                                             for r in runs),
                     "diverged": sum(r["status"] == "diverged" for r in runs),
                     "runs": len(runs),
                     "peak_command_max": max(peaks) if peaks else None,
                     "saturation_joint_max": None if lim == "none" else max(
                         (max(r["saturation"]) for r in runs if r["saturation"] is not None),
                         default=None),
                     "details": runs})
    return {"t_final": t_final, "dt": dt, "band": band, "torque_limit": limit.tolist(),
            "sizes": list(sizes), "speeds": list(speeds),
            "patterns": [list(p) for p in patterns], "rows": rows}


# --- study 2: chattering and boundary layers -------------------------------------------------
def chattering_metrics(t, e, tau, dt, start, joint=JOINT, moving_mean=MOVING_MEAN) -> dict:
    """Error band (max |e| over joints, t >= start), total variation of tau_joint per
    second and high-frequency rms (tau minus its centred moving mean of ``moving_mean``
    seconds; samples whose window lies inside [start, end]) over t >= start."""
    m = t >= start - 1e-12
    x = tau[m, joint]
    span = t[m][-1] - t[m][0] if m.sum() > 1 else float("nan")
    w = max(1, int(round(moving_mean / dt)))
    hf = float("nan")
    if x.size >= w:
        c = np.concatenate([[0.0], np.cumsum(x)])
        mean = (c[w:] - c[:-w]) / w              # mean of x[k : k + w]
        centre = x[w // 2: w // 2 + mean.size]  # sample at the window's centre
        hf = float(np.sqrt(np.mean((centre - mean) ** 2)))
    return {"error_band": float(np.abs(e[m]).max()) if m.any() else None,
            "tv_per_s": float(np.abs(np.diff(x)).sum() / span) if span > 0 else None,
            "hf_rms": hf if math.isfinite(hf) else None,
            "moving_mean_samples": w}


def _chatter_run(label, group, params, dt, t_final, start, band):
    t0 = time.perf_counter()
    try:
        r = simulate(t_final=t_final, dt=dt, params=params)
    except FoptsmcError as exc:
        return {"label": label, "group": group, "dt": dt, "status": "diverged",
                "message": str(exc), "error_band": None, "tv_per_s": None, "hf_rms": None,
                "settling_time": None}
    row = {"label": label, "group": group, "dt": dt, "status": "ok",
           "boundary_layer": params.boundary_layer, "error_layer": params.error_layer,
           "a3": params.a3, "settling_time": settling_time(r.t, r.e, band),
           **chattering_metrics(r.t, r.e, r.tau, dt, start)}
    row["wall_s"] = time.perf_counter() - t0
    return row


def boundary_layer_study(t_final=10.0, dt=1e-4, phis=PHIS, error_layers=ERROR_LAYERS,
                         dts=DTS, band=1e-3, relay=True, progress=False,
                         workers=WORKERS) -> dict:
    start = WINDOW_START if t_final > WINDOW_START + 0.5 else 0.5 * t_final
    cases = []
    for d in dts:
        cases.append((f"sign, as the paper, dt = {d:g}", "dt", FoPtSMCParams(), d))
    if relay:
        cases.append(("a3 = 1e-300 (~0, a3 > 0 is required): the relay rho sign(sigma) alone", "relay",
                      FoPtSMCParams(a3=1e-300), dt))
    for eps in error_layers:
        for phi in phis:
            if phi == 0 and eps == 0:
                label = "sign, as the paper"
            else:
                label = (f"phi = {phi:g}" if phi else "phi = 0 (sign)") + \
                    (f", error_layer = {eps:g}" if eps else "")
            cases.append((label, "layers", FoPtSMCParams(boundary_layer=phi, error_layer=eps),
                          dt))
    # the paper's law at dt appears in both groups: run it once
    unique = list(dict.fromkeys((p, d) for _, _, p, d in cases))
    # the longest runs (smallest dt) first, so that the threads finish together
    order = sorted(range(len(unique)), key=lambda i: unique[i][1])
    done = _map(lambda i: _chatter_run("", "", unique[i][0], unique[i][1], t_final, start,
                                       band), order, workers, progress,
                "practice: boundary layers")
    by_key = {unique[i]: row for i, row in zip(order, done)}
    rows = [{**by_key[(p, d)], "label": label, "group": group}
            for label, group, p, d in cases]
    return {"t_final": t_final, "dt": dt, "window": [start, t_final], "joint": JOINT + 1,
            "moving_mean_s": MOVING_MEAN, "band": band, "rows": rows}


def run(t_final=10.0, dt=1e-4, sizes=SIZES, speeds=SPEEDS, patterns=PATTERNS, phis=PHIS,
        error_layers=ERROR_LAYERS, dts=DTS, band=1e-3, progress=False,
        workers=WORKERS) -> dict:
    """Both studies; returns the report that :func:`write` writes.  ``workers``: threads
    for the independent runs (the numbers do not depend on it)."""
    workers = integer(workers, "workers", 1, 64)
    t0 = time.perf_counter()
    t1, t2 = predefined_time_bound()
    lim = limits_study(t_final, dt, sizes, speeds, patterns, band, progress, workers)
    t_mid = time.perf_counter()
    bl = boundary_layer_study(t_final, dt, phis, error_layers, dts, band, progress=progress,
                              workers=workers)
    end = time.perf_counter()
    return {"T1": t1, "T2": t2, "bound": t1 + t2, "limits": lim, "boundary_layers": bl,
            "workers": workers, "wall_s": {"limits": t_mid - t0, "boundary_layers": end - t_mid,
                       "total": end - t0}}


# --- output ---------------------------------------------------------------------------------
def _g(v, spec=".3g"):
    return "n/a" if v is None else format(v, spec)


def settling_cell(row, t_final=None) -> str:
    """A table cell of one (error, speed, limits) row: the settling-time range over its
    runs, and how many did not settle or diverged (the run length given: said in full)."""
    parts = []
    if row["settled"]:
        lo, hi = row["settling_min"], row["settling_max"]
        parts.append(f"{lo:.3f}" if abs(hi - lo) < 5e-4 else f"{lo:.3f}-{hi:.3f}")
    if row["not_settled"]:
        parts.append(f"{row['not_settled']} not settled"
                     + (f" by {t_final:g} s" if t_final is not None else ""))
    if row["diverged"]:
        parts.append(f"{row['diverged']} diverged" + (" (non-finite)" if t_final else ""))
    return "; ".join(parts)


def to_markdown(report: dict) -> str:
    lim, bl = report["limits"], report["boundary_layers"]
    bound = report["bound"]
    L = " / ".join(f"{v:g}" for v in lim["torque_limit"])
    lines = [
        "## Practice: where the claims hold (PUMA 560, in C)",
        "",
        f"### Torque limits: settling time to {lim['band']:g} rad (s)",
        "",
        f"{lim['t_final']:g} s runs at dt = {lim['dt']:g} s from q0 = q_des(0) + e0 s, "
        f"qd0 = v s for the sign patterns s = "
        + ", ".join("(" + ",".join("+" if x > 0 else "-" for x in p) + ")"
                    for p in lim["patterns"])
        + f" (min-max over them); limits: none (the paper) or AKB Table 7 ({L} N m, "
          f"the plant receives clip(tau)). Predefined-time bound T1 + T2 = {bound:.4f} s.",
        "",
        "| e0 (rad) | v (rad/s) | no limit | peak command, no limit (N m) "
        "| with limits | beyond T1 + T2 | max saturated fraction |",
        "|---|---|---|---|---|---|---|",
    ]
    by = {(r["error"], r["speed"], r["limits"]): r for r in lim["rows"]}
    for v in lim["speeds"]:
        for e in lim["sizes"]:
            free, cap = by[(e, v, "none")], by[(e, v, "robot")]
            late = [x for x in cap["details"] if x["status"] != "settled"
                    or x["settling_time"] > bound]
            lines.append(
                f"| {e:g} | {v:g} | {settling_cell(free, lim['t_final'])} "
                f"| {_g(free['peak_command_max'], '.3g')} "
                f"| {settling_cell(cap, lim['t_final'])} | {len(late)} of {cap['runs']} "
                f"| {_g(cap['saturation_joint_max'], '.2f')} |")
    lines += [
        "",
        f"### Chattering and boundary layers (paper's initial condition, joint "
        f"{bl['joint']}, t in [{bl['window'][0]:g}, {bl['window'][1]:g}] s)",
        "",
        f"error band = max |e| over joints for t >= {bl['window'][0]:g} s; high-frequency "
        f"= tau minus its centred {1e3 * bl['moving_mean_s']:g} ms moving mean; "
        f"settling to {bl['band']:g} rad.",
        "",
        "| variant | dt (s) | error band (rad) | total variation of tau per s (N m/s) "
        "| high-frequency rms tau (N m) | settling time (s) |",
        "|---|---|---|---|---|---|",
    ]
    for r in bl["rows"]:
        if r["status"] != "ok":
            lines.append(f"| {r['label']} | {r['dt']:g} | diverged (non-finite) | | | |")
            continue
        lines.append(f"| {r['label']} | {r['dt']:g} | {_g(r['error_band'], '.2e')} "
                     f"| {_g(r['tv_per_s'], '.2e')} | {_g(r['hf_rms'], '.3g')} "
                     f"| {_g(r['settling_time'], '.4f')} |")
    lines += ["", "Inside a boundary layer the predefined-time argument no longer applies "
                  "(the proof needs sign()): the error converges to a band, not to zero.", "",
              f"Measured in {report['wall_s']['total']:.1f} s (torque limits "
              f"{report['wall_s']['limits']:.1f} s, boundary layers "
              f"{report['wall_s']['boundary_layers']:.1f} s) on {report['workers']} "
              f"thread{'s' if report['workers'] > 1 else ''}."]
    return "\n".join(lines) + "\n"


def figures(report: dict, out: pathlib.Path) -> list[pathlib.Path]:
    from . import _extras
    matplotlib = _extras.require("matplotlib", "the practice figures")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    lim, bl = report["limits"], report["boundary_layers"]
    bound, tf = report["bound"], lim["t_final"]
    paths = []
    fig, axes = plt.subplots(1, len(lim["speeds"]), figsize=(5 * len(lim["speeds"]), 4.5),
                             sharey=True, squeeze=False)
    axes = axes[0]
    styles = {"none": ("tab:blue", "no torque limit (paper)"),
              "robot": ("tab:red", "AKB Table 7 limits, clipped")}
    for ax, v in zip(axes, lim["speeds"]):
        for key, (color, label) in styles.items():
            rows = [r for r in lim["rows"] if r["speed"] == v and r["limits"] == key]
            es = [r["error"] for r in rows]
            for r in rows:
                for d in r["details"]:
                    if d["status"] == "settled":
                        ax.plot(r["error"], d["settling_time"], "o", color=color, ms=3,
                                alpha=0.6)
                    elif d["status"] == "not settled":
                        ax.plot(r["error"], tf, "^", color=color, ms=7, mfc="none")
                    else:
                        ax.plot(r["error"], tf * 1.08, "x", color=color, ms=8)
            med = [r["settling_median"] if r["settling_median"] is not None else np.nan
                   for r in rows]
            ax.plot(es, med, "-", color=color, lw=1.2, label=label)
        ax.axhline(bound, color="k", ls="--", lw=1, label=f"T1 + T2 = {bound:.2f} s")
        ax.axhline(tf, color="0.6", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_xticks(lim["sizes"])
        ax.set_xticklabels([f"{e:g}" for e in lim["sizes"]])
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("initial error |e0| per joint (rad)")
        ax.set_title(f"initial speed {v:g} rad/s")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel(f"settling time to {lim['band']:g} rad (s)")
    axes[0].plot([], [], "^", color="0.3", mfc="none", label=f"not settled by {tf:g} s")
    axes[0].plot([], [], "x", color="0.3", label="diverged (non-finite)")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[0].set_ylim(0, tf * 1.15)
    fig.suptitle("PUMA 560: settling time against initial error, with and without torque "
                 "limits")
    fig.tight_layout()
    paths.append(out / "practice_torque_limits.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)

    rows = [r for r in bl["rows"] if r["group"] == "layers" and r["status"] == "ok"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    metrics = (("error_band", "error band (rad)"), ("tv_per_s", "total variation of tau per s"),
               ("hf_rms", "high-frequency rms tau (N m)"))
    phis = sorted({r["boundary_layer"] for r in rows})
    xs = [p if p > 0 else min(p for p in phis if p > 0) / 10 for p in phis] if len(phis) > 1 \
        else phis
    for ax, (key, label) in zip(axes, metrics):
        for eps, color in ((0.0, "tab:blue"), (1e-4, "tab:green")):
            sel = {r["boundary_layer"]: r[key] for r in rows if r["error_layer"] == eps}
            ys = [sel.get(p) for p in phis]
            ax.plot(xs, [np.nan if y is None else y for y in ys], "o-", color=color,
                    label="sign(e) (paper)" if eps == 0 else f"sat(e / {eps:g})")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(xs)
        ax.set_xticklabels(["0 (sign)" if p == 0 else f"{p:g}" for p in phis])
        ax.set_xlabel("boundary layer phi in sat(sigma / phi)")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Boundary-layer trade-off, joint {bl['joint']}, t in "
                 f"[{bl['window'][0]:g}, {bl['window'][1]:g}] s, dt = {bl['dt']:g} s")
    fig.tight_layout()
    paths.append(out / "practice_boundary_layer.png")
    fig.savefig(paths[-1], dpi=120)
    plt.close(fig)
    return paths


def write(report: dict, out) -> list[pathlib.Path]:
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = figures(report, out)
    md = out / "practice.md"
    md.write_text(to_markdown(report))
    js = out / "practice.json"
    js.write_text(json.dumps(report, indent=2, allow_nan=False))
    return files + [md, js]
