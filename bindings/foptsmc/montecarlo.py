"""``foptsmc montecarlo``: the predefined-time claim tested from many initial conditions.

For N initial conditions drawn with a seed -- positions uniform within +-1.5 rad of
x_d(0), velocities uniform in [-2, 2] rad/s -- both controllers run the paper's scenario in
C.  The study is a sweep (:func:`spec`, run by :mod:`foptsmc.sweep`): in this process by
default, or fanned out on Dask workers.  Reported per controller: the fraction of runs whose max_i |e_i| stays below the error
band from T1 + T2 on, and the distribution of settling times (the time after which the
error stays in the band) against the bound.  Runs that fail numerically are counted and
reported, not dropped.
"""
from __future__ import annotations

import dataclasses
import json
import math
import pathlib

import numpy as np

from .errors import InvalidInputError
from .model import paper_trajectory
from .params import BaselineParams, FoPtSMCParams, predefined_time_bound


Q_SPREAD, QD_SPREAD = 1.5, 2.0


def draw_initial_conditions(n: int, seed: int, q_spread: float = Q_SPREAD,
                            qd_spread: float = QD_SPREAD):
    """(q0, qd0), each (n, 3): the initial conditions of :func:`run` -- the ones its sweep
    spec (:func:`spec`) expands to."""
    rng = np.random.default_rng(seed)
    q_des0 = paper_trajectory(0.0)[0]
    q0 = q_des0 + rng.uniform(-q_spread, q_spread, size=(n, 3))
    qd0 = rng.uniform(-qd_spread, qd_spread, size=(n, 3))
    return q0, qd0


T_FINAL, DT = 6.0, 1e-4


def _loop(t_final, dt, options):
    """The study's loop options: ``options`` (a :class:`foptsmc.LoopOptions`) or
    t_final / dt (default 6 s at 1e-4 s) -- not both."""
    from .loop_options import LoopOptions
    if options is None:
        return LoopOptions(t_final=T_FINAL if t_final is None else t_final,
                           dt=DT if dt is None else dt)
    if t_final is not None or dt is not None:
        raise InvalidInputError("give t_final / dt or options=LoopOptions(...), not both")
    if not isinstance(options, LoopOptions):
        raise InvalidInputError(f"options must be a foptsmc.LoopOptions, got "
                         f"{type(options).__name__}")
    return options


def spec(n: int = 200, seed: int = 1, band: float = 1e-3, t_final: float | None = None,
         dt: float | None = None, params: FoPtSMCParams | None = None,
         baseline: BaselineParams | None = None, batch_size: int = 8,
         options=None, smooth_start: float | None = None) -> dict:
    """The Monte Carlo study as a sweep spec (:mod:`foptsmc.sweep.spec`): the PUMA 560 on
    the paper's trajectory, both controllers, ``n`` random draws of q(0) - x_d(0) in
    [-1.5, 1.5]^3 rad and qd(0) in [-2, 2]^3 rad/s (in this order, from
    ``default_rng(seed)``).  The runs' loop: ``t_final`` (default 6 s) and ``dt`` (default
    1e-4 s), or ``options``, a :class:`foptsmc.LoopOptions` (its fields a sweep's ``[run]``
    holds: :func:`foptsmc.sweep.spec.run_table`).  ``smooth_start`` (s): each run's
    reference starts at its drawn state and blends into the paper's trajectory
    (:meth:`foptsmc.Trajectory.smooth_start`; default None: the paper's start)."""
    from .sweep.spec import run_table
    run_options = run_table(_loop(t_final, dt, options))
    params = params or FoPtSMCParams()
    baseline = baseline or BaselineParams()
    return {
        "sweep": {"name": "montecarlo", "mode": "random", "samples": n, "seed": seed,
                  "batch_size": batch_size, "band": band},
        "robot": {"name": "puma560"},
        "trajectory": {"kind": "paper", **({} if smooth_start is None
                                           else {"smooth_start": smooth_start})},
        "run": run_options,
        "controllers": [
            {"label": "foptsmc", "kind": "foptsmc", "params": dataclasses.asdict(params)},
            {"label": "baseline", "kind": "baseline", "params": dataclasses.asdict(baseline)}],
        "axes": {"q0_offset": {"uniform": [-Q_SPREAD, Q_SPREAD]},
                 "qd0": {"uniform": [-QD_SPREAD, QD_SPREAD]}},
    }


def run(n: int = 200, seed: int = 1, band: float = 1e-3, t_final: float | None = None,
        dt: float | None = None, params: FoPtSMCParams | None = None,
        baseline: BaselineParams | None = None, progress: bool = True,
        workers: int | None = None, scheduler: str | None = None, store=None,
        options=None, smooth_start: float | None = None) -> dict:
    """The study, run as a sweep: in this process (``workers`` None or 0), on a local Dask
    cluster of ``workers`` processes, or on the cluster at ``scheduler``.  ``store``: a
    folder that keeps every finished batch (Parquet, :mod:`foptsmc.sweep.store`), so that
    an interrupted study resumes where it stopped when run again with the same arguments
    (default None: nothing is kept).  The loop: ``t_final`` (default 6 s) and ``dt``
    (default 1e-4 s), or ``options=LoopOptions(...)`` (see :func:`spec`)."""
    from . import sweep

    params = params or FoPtSMCParams()
    baseline = baseline or BaselineParams()
    t1, t2 = predefined_time_bound(params)
    bound = t1 + t2
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n <= 0:
        raise ValueError(f"n = {n!r} must be a positive integer")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed = {seed!r} must be an integer >= 0")
    checks = [("band", band)] + ([("t_final", T_FINAL if t_final is None else t_final),
                                  ("dt", DT if dt is None else dt)] if options is None else [])
    for name, value in checks:
        if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)
                and value > 0):
            raise ValueError(f"{name} = {value!r} must be a positive finite number")
    loop = _loop(t_final, dt, options)
    t_final, dt = loop.t_final, loop.dt
    if t_final <= bound:
        raise ValueError(f"t_final = {t_final:g} s must exceed T1 + T2 = {bound:.4f} s")
    study = spec(int(n), int(seed), float(band), params=params, baseline=baseline,
                 options=loop, smooth_start=smooth_start)
    outcome = sweep.execute(study, out=store, workers=0 if workers is None and scheduler is None
                            else workers, scheduler=scheduler, progress=progress,
                            desc="monte carlo")
    rows = outcome.table.to_pydict()
    q0s, qd0s = (np.column_stack([rows[f"{k}_{j}"] for j in range(3)])
                 for k in ("q0", "qd0"))
    per = {}
    for name in ("foptsmc", "baseline"):
        mine = [i for i, c in enumerate(rows["controller"]) if c == name]
        d = per[name] = {"settling_time": [], "inside_band_after_bound": [], "failed": []}
        for i in mine:
            ts = rows["settling_time"][i]
            ts = None if math.isnan(ts) else ts
            d["settling_time"].append(ts)
            d["inside_band_after_bound"].append(bool(ts is not None and ts <= bound))
            if rows["error"][i]:
                d["failed"].append({"index": rows["sample"][i], "error": rows["error"][i]})
    q0s, qd0s = q0s[:n], qd0s[:n]  # the foptsmc rows: one per draw, in draw order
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
            **({} if smooth_start is None else {"smooth_start": smooth_start}),
            "T1": t1, "T2": t2, "bound": bound,
            "initial_conditions": {"q0": q0s.tolist(), "qd0": qd0s.tolist(),
                                   "q_spread_rad": Q_SPREAD, "qd_spread_rad_s": QD_SPREAD},
            "summary": summary, "runs": per}


def histogram(report: dict, path: pathlib.Path) -> pathlib.Path:
    from . import _extras
    matplotlib = _extras.require("matplotlib", "the figures of foptsmc montecarlo")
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
