"""Summary table and maps of a finished sweep.

* ``summary.json`` / ``summary.md``: per controller -- runs, diverged or failed runs, the
  fraction that settled to the band within T1 + T2 (FoPtSMC), settling-time quantiles, max
  |e| after T1 + T2, peak / RMS torque, saturation; and how the sweep ran (workers,
  elapsed, runs/s).
* one PNG per map (``[[maps]]`` of the spec, or by default error_size x speed when both are
  axes): one panel per controller (and per combination of the other grid axes), the value
  (default: settling time) coloured, never-settled runs grey; on FoPtSMC panels a dot marks
  each run that settled within its T1 + T2 and a black line is the T1 + T2 contour; on the
  baseline's the FoPtSMC designs' T1 + T2 contours are drawn for comparison.
"""
from __future__ import annotations

import itertools
import json
import math
import pathlib

import numpy as np

MAX_PANELS = 24
UNITS = {"error_size": "rad", "speed": "rad/s", "dt": "s", "t_final": "s",
         "torque_limit_scale": "x the torque limit", "quantization": "rad",
         "disturbance_scale": "x v_u, v_d"}


def _label(name: str) -> str:
    return f"{name} ({UNITS[name]})" if name in UNITS else name


def _q(x: np.ndarray, p: float):
    return float(np.quantile(x, p)) if x.size else None


def _none(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def summary(table, spec) -> dict:
    """Per-controller summary of the rows ``table`` (pyarrow) of ``spec``."""
    cols = table.to_pydict()
    ctrl = np.array(cols["controller"], dtype=object)
    designs = sorted({float(b) for b in cols["bound"] if math.isfinite(b)})
    out = {}
    for c in spec.data["controllers"]:
        m = ctrl == c["label"]
        if not m.any():
            continue

        def col(name):
            return np.asarray(cols[name], dtype=float)[m]
        ts = col("settling_time")
        settled = np.isfinite(ts)
        bounds = np.unique(col("bound")[np.isfinite(col("bound"))])
        after = col("max_abs_e_after_bound")
        sat = col("saturation")
        out[c["label"]] = {
            "kind": c["kind"],
            "runs": int(m.sum()),
            "failed": int(sum(1 for e, k in zip(cols["error"], m) if k and e)),
            "diverged": int(np.asarray(cols["diverged"])[m].sum()),
            "bound_s": [float(b) for b in bounds],
            "fraction_settled": float(settled.mean()),
            "fraction_settled_within_bound": float(np.asarray(
                cols["settled_within_bound"])[m].mean()) if c["kind"] == "foptsmc" else None,
            # against every FoPtSMC design's bound (the baseline has none of its own)
            "fraction_settled_by": {f"{b:.4g}": float(np.mean(settled & (ts <= b)))
                                    for b in designs},
            "settling_time_median": _q(ts[settled], 0.5),
            "settling_time_p95": _q(ts[settled], 0.95),
            "settling_time_max": _q(ts[settled], 1.0),
            "max_abs_e_after_bound_max": _none(float(np.nanmax(after)))
            if np.isfinite(after).any() else None,
            "peak_abs_tau_median": _q(col("peak_abs_tau")[np.isfinite(col("peak_abs_tau"))],
                                      0.5),
            "peak_abs_tau_max": _q(col("peak_abs_tau")[np.isfinite(col("peak_abs_tau"))], 1.0),
            "rms_tau_median": _q(col("rms_tau")[np.isfinite(col("rms_tau"))], 0.5),
            "saturation_mean": float(np.mean(sat)) if np.isfinite(sat).all() else None,
        }
    return out


def _fmt(v, spec=".4g"):
    if v is None:
        return "n/a"
    if isinstance(v, list):
        return " / ".join(_fmt(x, spec) for x in v) or "none"
    return format(v, spec)


def markdown(summ: dict, stats: dict, band: float) -> str:
    head = ("| controller | runs | failed / diverged | T1 + T2 (s) | settled | settled within "
            f"T1 + T2 | settling time to {band:g} rad: median / p95 / max (s) | max \\|e\\| after "
            "T1 + T2 (rad) | peak \\|tau\\| median / max (N m) | saturation (mean) |")
    lines = [head, "|" + "---|" * 10]
    for label, s in summ.items():
        within = "n/a" if s["fraction_settled_within_bound"] is None else \
            f"{100 * s['fraction_settled_within_bound']:.1f}%"
        if s["fraction_settled_within_bound"] is None and s["fraction_settled_by"]:
            within = ", ".join(f"{100 * f:.1f}% by {b} s"
                               for b, f in s["fraction_settled_by"].items())
        lines.append(
            f"| {label} | {s['runs']} | {s['failed']} / {s['diverged']} | "
            f"{_fmt(s['bound_s'])} | {100 * s['fraction_settled']:.1f}% | {within} | "
            f"{_fmt(s['settling_time_median'])} / {_fmt(s['settling_time_p95'])} / "
            f"{_fmt(s['settling_time_max'])} | {_fmt(s['max_abs_e_after_bound_max'], '.3e')} | "
            f"{_fmt(s['peak_abs_tau_median'])} / {_fmt(s['peak_abs_tau_max'])} | "
            f"{_fmt(s['saturation_mean'], '.3f')} |")
    run = (f"\n{stats['runs']} runs in {stats['batches']} batches of {stats['batch_size']}; "
           f"this invocation ran {stats['runs_run']} runs in {stats['elapsed_s']:.1f} s")
    if stats.get("runs_per_s"):
        run += f" ({stats['runs_per_s']:.2f} runs/s"
        run += f", {stats['workers']} workers)" if stats.get("workers") else ", in-process)"
    return "\n".join(lines) + run + "\n"


def default_maps(spec) -> list[dict]:
    names = [a["name"] for a in spec.data["axes"] if a["kind"] == "scalar"]
    if spec.data["maps"]:
        return spec.data["maps"]
    if "error_size" in names and "speed" in names:
        return [{"name": "map_settling_time_error_size_speed", "x": "error_size",
                 "y": "speed", "value": "settling_time"}]
    return []


def draw_map(table, spec, m: dict, path: pathlib.Path) -> pathlib.Path | None:
    """One map (see the module doc); None when there is nothing to draw."""
    from .. import _extras
    matplotlib = _extras.require("matplotlib", "the maps of foptsmc sweep")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = table.to_pydict()
    ctrl = np.array(cols["controller"], dtype=object)
    grid_others = [a["name"] for a in spec.data["axes"]
                   if a["how"] == "values" and a["name"] not in (m["x"], m["y"])
                   and a["kind"] in ("scalar", "param")]
    panels = []
    for c in spec.data["controllers"]:
        mc = ctrl == c["label"]
        values = [sorted({v for v, k in zip(cols[o], mc) if k and not math.isnan(v)})
                  or [math.nan] for o in grid_others]
        for combo in itertools.product(*values):
            sel = mc.copy()
            for o, v in zip(grid_others, combo):
                if not math.isnan(v):
                    sel &= np.asarray(cols[o], float) == v
            if sel.any():
                title = c["label"] + "".join(f", {o} = {v:g}" for o, v in
                                             zip(grid_others, combo) if not math.isnan(v))
                panels.append((c, sel, title))
    if not panels:
        return None
    panels = panels[:MAX_PANELS]
    designs = sorted({float(b) for b, k in zip(cols["bound"], ctrl) if math.isfinite(b)})
    ncol = min(len(panels), 3)
    nrow = -(-len(panels) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.8 * nrow), squeeze=False)
    val = np.asarray(cols[m["value"]], float)
    finite = val[np.isfinite(val)]
    vmax = float(finite.max()) if finite.size else 1.0
    vmin = float(finite.min()) if finite.size else 0.0
    x_all, y_all = np.asarray(cols[m["x"]], float), np.asarray(cols[m["y"]], float)
    random = spec.data["sweep"]["mode"] == "random"
    for ax, (c, sel, title) in zip(axes.flat, panels):
        x, y, v = x_all[sel], y_all[sel], val[sel]
        xs, ys = np.unique(x), np.unique(y)
        bound = np.asarray(cols["bound"], float)[sel]
        within = np.asarray(cols["settled_within_bound"])[sel]
        cmap = plt.get_cmap("viridis").with_extremes(bad="0.8")
        if random or xs.size * ys.size != x.size:
            im = ax.scatter(x, y, c=np.where(np.isfinite(v), v, np.nan), cmap=cmap, vmin=vmin,
                            vmax=vmax, s=18, plotnonfinite=True)
        else:
            Z = np.full((ys.size, xs.size), np.nan)
            Z[np.searchsorted(ys, y), np.searchsorted(xs, x)] = v
            im = ax.pcolormesh(xs, ys, np.ma.masked_invalid(Z), cmap=cmap, vmin=vmin,
                               vmax=vmax, shading="nearest")
            if m["value"] == "settling_time" and xs.size > 1 and ys.size > 1:
                levels = sorted({float(b) for b in bound if math.isfinite(b)}) or designs
                if levels:
                    Zc = np.where(np.isfinite(Z), Z, 10 * max(vmax, max(levels)))
                    styles = "-" if c["kind"] == "foptsmc" else "--"
                    cs = ax.contour(xs, ys, Zc, levels=levels, colors="k", linestyles=styles,
                                    linewidths=1.2)
                    ax.clabel(cs, fmt=lambda b: f"T1+T2={b:.2f}", fontsize=7)
        if c["kind"] == "foptsmc" and within.any():
            ax.plot(x[within], y[within], "k.", ms=3, label="settled within T1 + T2")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_title(title + (f" (T1+T2 = {bound[0]:.2f} s)" if c["kind"] == "foptsmc"
                              and math.isfinite(bound[0]) else ""), fontsize=9)
        ax.set_xlabel(_label(m["x"]))
        ax.set_ylabel(_label(m["y"]))
        if m["y"] == "torque_limit_scale" or m["x"] == "torque_limit_scale":
            (ax.set_yscale if m["y"] == "torque_limit_scale" else ax.set_xscale)("log")
        cb = fig.colorbar(im, ax=ax)
        cb.set_label(m["value"] + (" (s; grey: never)" if m["value"] == "settling_time"
                                   else ""), fontsize=8)
        if m["value"] == "settling_time":
            for b in (bound[:1] if c["kind"] == "foptsmc" else designs):
                if math.isfinite(b) and vmin <= b <= vmax:
                    cb.ax.axhline(b, color="r", lw=1.5)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.suptitle(f"{spec.data['sweep']['name'] or 'sweep'}: {m['value']} over "
                 f"{m['x']} x {m['y']} (band {spec.data['sweep']['band']:g} rad)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write(table, spec, stats: dict, out) -> list[pathlib.Path]:
    """summary.json, summary.md and the maps, into ``out``."""
    out = pathlib.Path(out)
    summ = summary(table, spec)
    paths = []
    js = out / "summary.json"
    js.write_text(json.dumps({"digest": spec.digest, "name": spec.data["sweep"]["name"],
                              "runs": table.num_rows, "controllers": summ,
                              "execution": stats}, indent=2))
    md = out / "summary.md"
    md.write_text(markdown(summ, stats, spec.data["sweep"]["band"]))
    paths += [js, md]
    for m in default_maps(spec):
        p = draw_map(table, spec, m, out / f"{m['name']}.png")
        if p is not None:
            paths.append(p)
    return paths
