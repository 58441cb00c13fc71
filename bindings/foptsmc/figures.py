"""The studies as pictures (matplotlib, the ``plots`` extra): per-arm / per-law errors on a
log scale against the 1e-4 rad band, and the friction x payload robustness map as a heat
map.  Used by ``foptsmc reproduce`` (its independent-engine section) and for the PNGs under
``docs/figures/`` (``scripts/docs_figures.py``).

:func:`errors_by_arm_law` takes plain rows -- ``(arm, law, max_abs_e, verdict)`` or dicts
with those keys (and an optional ``variant``: a label such as "frictionloss 1 N m") -- so
any table of that shape draws the same way (the unknown-dynamics table, a zoo of arms).
"""
from __future__ import annotations

import csv
import math
import pathlib

import numpy as np

from .errors import InvalidInputError

from . import _extras

BAND = 1e-4
VERDICT_COLORS = {"held": "#2e8b57", "not held": "#c0392b", "-": "#7f7f7f"}
MARKERS = ("o", "s", "^", "D", "v", "P", "X")


def _plt():
    mpl = _extras.require("matplotlib", "the study figures")
    mpl.use("Agg")
    return _extras.require("matplotlib.pyplot", "the study figures")


def verdict_label(value) -> str:
    """'held', 'not held' or '-' of a verdict given as bool, None, NaN, 1.0 / 0.0 or text."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if isinstance(value, str):
        text = value.strip().strip("*").lower()
        return text if text in ("held", "not held") else "-"
    return "held" if bool(value) else "not held"


def _row(row) -> dict:
    if isinstance(row, dict):
        out = {k: row.get(k) for k in ("arm", "law", "max_abs_e", "verdict", "variant")}
    else:
        arm, law, err, verdict, *rest = row
        out = {"arm": arm, "law": law, "max_abs_e": err, "verdict": verdict,
               "variant": rest[0] if rest else None}
    err = out["max_abs_e"]
    out["max_abs_e"] = float("nan") if err is None else float(err)
    out["verdict"] = verdict_label(out["verdict"])
    return out


def errors_by_arm_law(rows, path, *, band: float = BAND, title: str | None = None,
                      xlabel: str = "max |e| after T1 + T2 (rad)",
                      panels: str | None = None) -> pathlib.Path:
    """A dot plot of max |e| per (arm, law), log scale, the ``band`` line; colour: the
    monitor's verdict; marker: the row's variant.  ``panels``: "arm" (one panel per arm,
    the laws down the side) or "law" (one per law, the arms down the side); default "arm"
    up to 4 arms, else "law" (a zoo of arms).  A non-finite error (diverged) is drawn at
    the right edge as an 'x'.  Returns the PNG's path."""
    plt = _plt()
    rows = [_row(r) for r in rows]
    if not rows:
        raise InvalidInputError("errors_by_arm_law: no rows")
    if panels is None:
        panels = "arm" if len({r["arm"] for r in rows}) <= 4 else "law"
    if panels not in ("arm", "law"):
        raise InvalidInputError(f"panels = {panels!r}: 'arm' or 'law'")
    if panels == "law":  # the same drawing with the roles swapped
        rows = [dict(r, arm=r["law"], law=r["arm"]) for r in rows]
    arms = list(dict.fromkeys(r["arm"] for r in rows))
    laws = list(dict.fromkeys(r["law"] for r in rows))
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    finite = [r["max_abs_e"] for r in rows if np.isfinite(r["max_abs_e"]) and r["max_abs_e"] > 0]
    lo = min(finite + [band]) / 5
    hi = max(finite + [band]) * 5
    fig, axes = plt.subplots(1, len(arms), figsize=(4.2 * len(arms) + 2.2, 0.42 * len(laws) + 1.6),
                             sharey=True, squeeze=False)
    for ax, arm in zip(axes[0], arms):
        for r in (r for r in rows if r["arm"] == arm):
            y = laws.index(r["law"]) + 0.12 * (variants.index(r["variant"])
                                               - (len(variants) - 1) / 2)
            x, diverged = r["max_abs_e"], not np.isfinite(r["max_abs_e"])
            ax.scatter(hi / 1.5 if diverged else max(x, lo), y, s=46,
                       marker="x" if diverged else MARKERS[variants.index(r["variant"])
                                                           % len(MARKERS)],
                       color=VERDICT_COLORS[r["verdict"]], zorder=3)
        ax.axvline(band, color="#b00", ls="--", lw=1)
        ax.text(band, len(laws) - 0.45, f" {band:g} rad", color="#b00", fontsize=8,
                va="bottom")
        ax.set_xlim(lo, hi)
        ax.set_xscale("log")
        ax.set_ylim(len(laws) - 0.5, -0.5)
        ax.set_title(str(arm))
        ax.set_xlabel(xlabel, fontsize=9)
        ax.grid(axis="x", which="major", color="#ddd")
    axes[0][0].set_yticks(range(len(laws)))
    axes[0][0].set_yticklabels(laws, fontsize=8)
    handles = [plt.Line2D([], [], ls="", marker="o", color=c, label=f"monitor: {'none' if k == '-' else k}")
               for k, c in VERDICT_COLORS.items() if any(r["verdict"] == k for r in rows)]
    if len(variants) > 1:
        handles += [plt.Line2D([], [], ls="", marker=MARKERS[i % len(MARKERS)], color="#333",
                               label=str(v)) for i, v in enumerate(variants)]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 5), fontsize=8,
               frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.1, 1, 0.95 if title else 1))
    return _save(fig, path)


def read_robustness_csv(path) -> list[dict]:
    """The rows of a robustness map's CSV (studies/robustness_map_table.py's)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def robustness_heatmap(rows, path, *, title: str | None = None,
                       value: str = "max_abs_e_after_check") -> pathlib.Path:
    """The friction x payload map: one panel per controller, a shared log colour scale of
    ``value``, each cell labelled with its value and the monitor's verdict."""
    plt = _plt()
    from matplotlib.colors import LogNorm

    rows = [dict(r) for r in rows]
    laws = list(dict.fromkeys(r["controller"] for r in rows))
    fric = sorted({float(r["frictionloss"]) for r in rows})
    pay = sorted({float(r["payload"]) for r in rows})
    vals = [float(r[value]) for r in rows if r.get(value) not in (None, "")]
    pos = [v for v in vals if np.isfinite(v) and v > 0]
    norm = LogNorm(vmin=min(pos), vmax=max(pos))
    fig, axes = plt.subplots(1, len(laws), figsize=(4.3 * len(laws) + 1.2, 4.0),
                             squeeze=False, layout="constrained")
    image = None
    for ax, law in zip(axes[0], laws):
        grid = np.full((len(pay), len(fric)), np.nan)
        held = np.full(grid.shape, "", dtype=object)
        for r in (r for r in rows if r["controller"] == law):
            i, j = pay.index(float(r["payload"])), fric.index(float(r["frictionloss"]))
            grid[i, j] = float(r[value]) if r.get(value) not in (None, "") else np.nan
            held[i, j] = verdict_label(float(r["guarantee_held"])
                                       if r.get("guarantee_held") not in (None, "") else None)
        image = ax.imshow(grid, norm=norm, cmap="viridis", origin="lower", aspect="auto")
        for i in range(len(pay)):
            for j in range(len(fric)):
                v = grid[i, j]
                text = "n/a" if not np.isfinite(v) else f"{v:.1e}"
                bright = np.isfinite(v) and norm(v) > 0.6
                ax.text(j, i, f"{text}\n{held[i, j]}", ha="center", va="center",
                        fontsize=7.5, color="black" if bright else "white")
        ax.set_xticks(range(len(fric)), [f"{f:g}" for f in fric])
        ax.set_yticks(range(len(pay)), [f"{p:g}" for p in pay])
        ax.set_xlabel("frictionloss (N m)")
        ax.set_ylabel("payload (kg)")
        ax.set_title(str(law))
    fig.colorbar(image, ax=axes[0].tolist(), label="max |e| (rad)", shrink=0.9)
    if title:
        fig.suptitle(title, fontsize=10)
    return _save(fig, path)


def unknown_dynamics_rows(data: dict) -> list[dict]:
    """Rows for :func:`errors_by_arm_law` of :func:`foptsmc.unknown_dynamics.table`'s data
    (its main table: one variant per frictionloss)."""
    return [{"arm": r["arm"], "law": r["law"], "max_abs_e": r["max_abs_e_after"],
             "verdict": r["held"], "variant": f"frictionloss {r['friction']:g} N m"}
            for r in data["rows"]]


def zoo_rows(data: dict) -> list[dict]:
    """Rows for :func:`errors_by_arm_law` of :func:`foptsmc.zoo.table`'s data: the runs
    that ran (refused files and failed runs left out), one variant per controller rate."""
    return [{"arm": r["arm"], "law": r["law"], "max_abs_e": r["max_abs_e_after"],
             "verdict": r["held"], "variant": f"{r['rate_hz']} Hz"}
            for r in data["rows"] if not r.get("refused") and not r.get("error")]


def _save(fig, path) -> pathlib.Path:
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path


__all__ = ["BAND", "errors_by_arm_law", "read_robustness_csv", "robustness_heatmap",
           "unknown_dynamics_rows", "verdict_label", "zoo_rows"]
