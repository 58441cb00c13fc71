"""The run report's interactive plots (plotly): |e_i|(t) on a log scale with T2 and
T1 + T2 marked, tau against the torque limits, |sigma_i|(t) against its layer.

A 10 s run at 10 kHz has 10^5 samples per joint: each trace is reduced to the envelope of
:data:`BUCKETS` buckets (each bucket's minimum and maximum, in time order), which keeps
every peak and spike a plot of all samples would show, at about 1 / 25 of the size.
"""
from __future__ import annotations

import numpy as np

from . import _extras

#: Buckets of a trace's envelope (two points each).
BUCKETS = 2000
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
          "#7f7f7f", "#bcbd22", "#17becf")


def envelope(t: np.ndarray, y: np.ndarray, buckets: int = BUCKETS):
    """(t, y) reduced to each bucket's min and max, in time order (all samples when there
    are at most 2 x buckets)."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    if t.size <= 2 * buckets:
        return t, y
    edges = np.linspace(0, t.size, buckets + 1).astype(int)
    keep = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        seg = y[lo:hi]
        finite = np.where(np.isfinite(seg), seg, 0.0)
        a, b = lo + int(np.argmin(finite)), lo + int(np.argmax(finite))
        keep += sorted({a, b})
    idx = np.array(keep)
    return t[idx], y[idx]


def _go():
    return _extras.require("plotly.graph_objects", "the HTML run report")


def _layout(fig, title: str, ytitle: str, log: bool) -> None:
    fig.update_layout(title=title, height=420, margin=dict(l=70, r=20, t=50, b=50),
                      template="plotly_white", legend=dict(orientation="h", y=-0.18),
                      hovermode="x")
    fig.update_xaxes(title_text="t (s)")
    fig.update_yaxes(title_text=ytitle, type="log" if log else "linear",
                     exponentformat="power" if log else "none")


def _mark_times(fig, marks: dict) -> None:
    for label, (value, dash) in marks.items():
        if value is not None and np.isfinite(value):
            fig.add_vline(x=value, line_dash=dash, line_color="#444",
                          annotation_text=label, annotation_position="top right")


def error_figure(t, e, names, marks: dict, band: float | None):
    """|e_i|(t), log scale; ``marks``: {label: (time, dash)}; ``band``: a horizontal line."""
    go = _go()
    fig = go.Figure()
    floor = 1e-16  # log scale: an exact zero is drawn at the floor
    for i, name in enumerate(names):
        tt, yy = envelope(t, np.maximum(np.abs(e[:, i]), floor))
        fig.add_trace(go.Scatter(x=tt, y=yy, mode="lines", name=name,
                                   line=dict(width=1.2, color=COLORS[i % len(COLORS)])))
    _mark_times(fig, marks)
    if band:
        fig.add_hline(y=band, line_dash="dot", line_color="#b00",
                      annotation_text=f"band {band:g} rad", annotation_position="bottom left")
    _layout(fig, "tracking error |e_i|(t)", "|e_i| (rad)", log=True)
    return fig


def torque_figure(t, tau, names, limit, applied: bool = True):
    """tau_i(t) with +-limit_i dashed in the joint's colour (``limit``: None or n values;
    ``applied``: the run clipped to them, else they are the robot's, for reference)."""
    go = _go()
    fig = go.Figure()
    for i, name in enumerate(names):
        color = COLORS[i % len(COLORS)]
        tt, yy = envelope(t, tau[:, i])
        fig.add_trace(go.Scatter(x=tt, y=yy, mode="lines", name=name, legendgroup=name,
                                   line=dict(width=1.2, color=color)))
        if limit is not None and np.isfinite(limit[i]):
            for sign in (1, -1):
                fig.add_trace(go.Scatter(
                    x=[t[0], t[-1]], y=[sign * limit[i]] * 2, mode="lines",
                    name=f"{name} limit", legendgroup=name, showlegend=sign == 1,
                    line=dict(width=1, dash="dash", color=color)))
    title = "applied torque tau_i(t)" + (
        " (no torque limits)" if limit is None else
        "" if applied else " and the robot's limits (not applied in this run)")
    _layout(fig, title, "tau (N m)", log=False)
    return fig


def sigma_figure(t, sigma, names, layer: float | None, marks: dict):
    """|sigma_i|(t), log scale, with the layer the monitor checks."""
    go = _go()
    fig = go.Figure()
    for i, name in enumerate(names):
        tt, yy = envelope(t, np.maximum(np.abs(sigma[:, i]), 1e-16))
        fig.add_trace(go.Scatter(x=tt, y=yy, mode="lines", name=name,
                                   line=dict(width=1.2, color=COLORS[i % len(COLORS)])))
    if layer:
        fig.add_hline(y=layer, line_dash="dot", line_color="#b00",
                      annotation_text=f"layer {layer:.3g}", annotation_position="bottom left")
    _mark_times(fig, marks)
    _layout(fig, "sliding variable |sigma_i|(t)", "|sigma_i|", log=True)
    return fig


__all__ = ["BUCKETS", "envelope", "error_figure", "sigma_figure", "torque_figure"]
