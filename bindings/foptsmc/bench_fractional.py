"""Benchmark of the fractional-derivative engine: cost per step against history length,
and accuracy against the exact full-memory sum, for GL ring buffers and SOE.

Timing is of ``fop_frac_run`` (the C loop over a block of samples, one cffi call per
block), so the per-step figure is the engine's own cost plus < 1 % call overhead.
"""
from __future__ import annotations

import json
import pathlib
import platform
import statistics
import time

import numpy as np
from . import _extras
from .fractional import FractionalDerivative

METHODS = {
    "gl L=100": dict(method="gl", memory=100),
    "gl L=1000": dict(method="gl", memory=1000),
    "gl L=10000": dict(method="gl", memory=10000),
    "soe (default)": dict(method="soe"),
}


def chattering_sign(n: int, seed: int = 0) -> np.ndarray:
    """Random +-1 with a long constant stretch (a reaching phase) in the first tenth."""
    rng = np.random.default_rng(seed)
    x = np.where(rng.random(n) < 0.5, -1.0, 1.0)
    x[n // 50: n // 10] = 1.0
    return x


def exact_full_memory(x: np.ndarray, alpha: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Full-memory GL of order alpha and 1 + alpha (by differencing) via FFT convolution
    (agrees with the direct O(n^2) sum to rounding, ~1e-12)."""
    # The exact sum: scipy's FFT convolution and the reference's weights (codegen extra).
    fftconvolve = _extras.require("scipy.signal", "the fractional benchmark").fftconvolve
    from .reference import gl_weights

    w = gl_weights(alpha, x.size)
    y = dt ** -alpha * fftconvolve(w, x)[: x.size]
    return y, np.diff(y, prepend=0.0) / dt


def run(n_steps: int = 1_000_000, alpha: float = 0.01, dt: float = 1e-4, block: int = 2000,
        repeats: int = 5, progress: bool = True) -> dict:
    x = chattering_sign(n_steps)
    exact_a, exact_1a = exact_full_memory(x, alpha, dt)
    checkpoints = [c for c in (1_000, 10_000, 100_000, 1_000_000) if c <= n_steps]
    results = {}
    for name, kwargs in METHODS.items():
        # Warm-up (code and caches) on a throwaway engine: not measured.
        FractionalDerivative(alpha, dt, **kwargs).run(x[: block * repeats])
        eng_a = FractionalDerivative(alpha, dt, **kwargs)
        eng_1a = FractionalDerivative(1 + alpha, dt, **kwargs)
        out_a = np.empty(n_steps)
        pos = 0
        costs = {}
        for cp in checkpoints:
            start = max(pos, cp - block * repeats)
            if start > pos:  # untimed advance to the checkpoint
                out_a[pos:start] = eng_a.run(x[pos:start])[:, 0]
                pos = start
            times = []
            while pos + block <= cp or (not times and pos < cp):
                end = min(pos + block, cp)
                t0 = time.perf_counter_ns()
                out_a[pos:end] = eng_a.run(x[pos:end])[:, 0]
                times.append((time.perf_counter_ns() - t0) / (end - pos))
                pos = end
            costs[str(cp)] = statistics.median(times)
        if pos < n_steps:
            out_a[pos:] = eng_a.run(x[pos:])[:, 0]
        out_1a = eng_1a.run(x)[:, 0]
        results[name] = {
            "config": kwargs,
            "terms": eng_a.terms, "window": eng_a.window,
            "ns_per_step_per_channel_at_history": costs,
            "max_abs_error_d_alpha": float(np.max(np.abs(out_a - exact_a))),
            "max_abs_error_d_1alpha": float(np.max(np.abs(out_1a - exact_1a))),
        }
        if progress:
            at = ", ".join(f"{v:.1f} @ {int(h):,}" for h, v in costs.items())
            print(f"  {name:14s} ns/step/channel at history length: {at}; max error D^a "
                  f"{results[name]['max_abs_error_d_alpha']:.2e}")
    return {
        "benchmark": "fractional engine",
        "alpha": alpha, "dt": dt, "n_steps": n_steps, "block": block,
        "input": "random sign (chattering) with a constant stretch",
        "machine": machine_info(),
        "results": results,
    }


def machine_info() -> dict:
    cpu = "unknown"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "python": platform.python_version(), "numpy": np.__version__,
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z")}


def to_markdown(report: dict) -> str:
    cps = next(iter(report["results"].values()))["ns_per_step_per_channel_at_history"].keys()
    head = "| method | K | window | " + " | ".join(f"ns/step @ {int(c):,}" for c in cps) + \
        " | max err D^a | max err D^(1+a) |"
    lines = [f"Fractional engine, alpha = {report['alpha']}, dt = {report['dt']}, "
             f"{report['n_steps']:,} steps; {report['machine']['cpu']}, "
             f"{report['machine']['date']}", "", head,
             "|" + "---|" * (5 + len(cps))]
    for name, r in report["results"].items():
        costs = " | ".join(f"{v:.1f}" for v in r["ns_per_step_per_channel_at_history"].values())
        lines.append(f"| {name} | {r['terms']} | {r['window']} | {costs} | "
                     f"{r['max_abs_error_d_alpha']:.2e} | {r['max_abs_error_d_1alpha']:.2e} |")
    return "\n".join(lines) + "\n"


def write_report(report: dict, out_dir: pathlib.Path, stem: str, markdown
                 ) -> list[pathlib.Path]:
    """``stem``.json (the whole report) and ``stem``.md (``markdown(report)``) in out_dir."""
    out_dir.mkdir(parents=True, exist_ok=True)
    js, md = out_dir / f"{stem}.json", out_dir / f"{stem}.md"
    js.write_text(json.dumps(report, indent=2))
    md.write_text(markdown(report))
    return [js, md]


def write(report: dict, out_dir: pathlib.Path) -> list[pathlib.Path]:
    return write_report(report, out_dir, "fractional", to_markdown)
