"""``foptsmc montecarlo``: the predefined-time claim tested from many initial conditions.

For N initial conditions drawn with a seed -- positions uniform within +-1.5 rad of
x_d(0), velocities uniform in [-2, 2] rad/s -- both controllers run the paper's scenario in
C.  Reported per controller: the fraction of runs whose max_i |e_i| stays below the error
band from T1 + T2 on, and the distribution of settling times (the time after which the
error stays in the band) against the bound.  Runs that fail numerically are counted and
reported, not dropped.
"""
from __future__ import annotations

import json
import math
import pathlib

import numpy as np

from .errors import FoptsmcError
from .metrics import settling_time
from .model import paper_trajectory
from .params import BaselineParams, FoPtSMCParams, predefined_time_bound
from .simulate import simulate


def draw_initial_conditions(n: int, seed: int, q_spread: float = 1.5, qd_spread: float = 2.0):
    rng = np.random.default_rng(seed)
    q_des0 = paper_trajectory(0.0)[0]
    q0 = q_des0 + rng.uniform(-q_spread, q_spread, size=(n, 3))
    qd0 = rng.uniform(-qd_spread, qd_spread, size=(n, 3))
    return q0, qd0


def run(n: int = 200, seed: int = 1, band: float = 1e-3, t_final: float = 6.0,
        dt: float = 1e-4, params: FoPtSMCParams | None = None,
        baseline: BaselineParams | None = None, progress: bool = True) -> dict:
    params = params or FoPtSMCParams()
    baseline = baseline or BaselineParams()
    t1, t2 = predefined_time_bound(params)
    bound = t1 + t2
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n <= 0:
        raise ValueError(f"n = {n!r} must be a positive integer")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed = {seed!r} must be an integer >= 0")
    for name, value in (("band", band), ("t_final", t_final), ("dt", dt)):
        if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)
                and value > 0):
            raise ValueError(f"{name} = {value!r} must be a positive finite number")
    if t_final <= bound:
        raise ValueError(f"t_final = {t_final:g} s must exceed T1 + T2 = {bound:.4f} s")
    q0s, qd0s = draw_initial_conditions(n, seed)
    ctrls = {"foptsmc": params, "baseline": baseline}
    per = {name: {"settling_time": [], "inside_band_after_bound": [], "failed": []}
           for name in ctrls}
    iterator = range(n)
    if progress:
        from tqdm import tqdm
        # disable=None: no bar when stderr is not a terminal (logs, CI, pipes).
        iterator = tqdm(iterator, desc="monte carlo", unit="initial condition", disable=None)
    for i in iterator:
        for name, p in ctrls.items():
            try:
                r = simulate(name, t_final=t_final, dt=dt, q0=q0s[i], qd0=qd0s[i], params=p)
            except FoptsmcError as exc:
                per[name]["settling_time"].append(None)
                per[name]["inside_band_after_bound"].append(False)
                per[name]["failed"].append({"index": i, "error": str(exc)})
                continue
            ts = settling_time(r.t, r.e, band)
            per[name]["settling_time"].append(ts)
            per[name]["inside_band_after_bound"].append(bool(ts is not None and ts <= bound))
    summary = {}
    for name, d in per.items():
        ts = np.array([np.nan if v is None else v for v in d["settling_time"]])
        ok = np.isfinite(ts)
        summary[name] = {
            "fraction_inside_band_after_bound": float(np.mean(d["inside_band_after_bound"])),
            "settling_time_median": float(np.median(ts[ok])) if ok.any() else None,
            "settling_time_max": float(np.max(ts[ok])) if ok.any() else None,
            "settling_time_min": float(np.min(ts[ok])) if ok.any() else None,
            "never_settled": int((~ok).sum()),
            "failed_runs": len(d["failed"]),
        }
    return {"n": n, "seed": seed, "band_rad": band, "t_final": t_final, "dt": dt,
            "T1": t1, "T2": t2, "bound": bound,
            "initial_conditions": {"q0": q0s.tolist(), "qd0": qd0s.tolist(),
                                   "q_spread_rad": 1.5, "qd_spread_rad_s": 2.0},
            "summary": summary, "runs": per}


def histogram(report: dict, path: pathlib.Path) -> pathlib.Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    top = report["t_final"]
    bins = np.linspace(0, top, 61)
    for name, color in (("foptsmc", "tab:blue"), ("baseline", "tab:orange")):
        ts = [v for v in report["runs"][name]["settling_time"] if v is not None]
        s = report["summary"][name]
        median = s["settling_time_median"]
        median = "n/a" if median is None else f"{median:.3f} s"
        ax.hist(ts, bins=bins, alpha=0.6, color=color,
                label=f"{name}: {100 * s['fraction_inside_band_after_bound']:.1f}% settled "
                      f"by T1+T2, median {median}")
    ax.axvline(report["bound"], color="k", ls="--", label=f"T1 + T2 = {report['bound']:.3f} s")
    ax.set_xlabel(f"settling time to |e|_inf < {report['band_rad']:g} rad (s)")
    ax.set_ylabel("initial conditions")
    ax.set_title(f"Settling times from {report['n']} initial conditions (seed {report['seed']})")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write(report: dict, out: pathlib.Path) -> list[pathlib.Path]:
    out.mkdir(parents=True, exist_ok=True)
    js = out / "montecarlo.json"
    js.write_text(json.dumps(report, indent=2))
    return [js, histogram(report, out / "montecarlo_settling_times.png")]
