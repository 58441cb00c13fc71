"""The run report: ONE self-contained HTML page of a finished run (``foptsmc.report.write(run,
"run.html")``, ``foptsmc run ... --report run.html``, ``foptsmc report RUN.npz``).

What the page holds: the monitor's verdict and its reasons, |e_i|(t) on a log scale with
T2 and T1 + T2 marked, tau against the torque limits, |sigma_i|(t) against its layer
(:mod:`foptsmc.report_plots`), the run's options, every field of ``run.guarantee``, and the
run's video (an MP4 embedded as base64) when one is given.  Nothing is fetched: plotly.js
is inlined (about 4.7 MB), so the page opens offline and can be mailed or archived as one
file.  Needs the ``report`` extra (plotly).

The guarantee is read generically -- its fields (``dataclasses.asdict`` or ``__dict__``),
``held`` and ``lines()`` -- so fields the monitor gains appear without a change here.
"""
from __future__ import annotations

import base64
import datetime
import html
import json
import pathlib

import numpy as np

from . import _extras
from .errors import InvalidInputError
from .saved_run import plain


def guarantee_fields(g) -> dict:
    """Every field of a guarantee (a dataclass, an object or a dict), as plain data."""
    if g is None:
        return {}
    if isinstance(g, dict):
        return plain(g)
    data = plain(g)
    return data if isinstance(data, dict) else {"value": data}


def verdict(run) -> tuple[str, str, list[str]]:
    """(css class, headline, reasons) of the run's monitor."""
    g = getattr(run, "guarantee", None)
    if g is None:
        reason = getattr(run, "guarantee_reason", None) or "this law has no monitor"
        return "none", "No predefined-time guarantee to check", [reason]
    fields = guarantee_fields(g)
    held = bool(fields.get("held"))
    lines = g.lines() if hasattr(g, "lines") else _lines_from_fields(fields)
    t_end = float(np.asarray(run.t)[-1])
    if not held and "t_band" in fields and t_end < float(fields["t_band"]):
        lines = [f"the run ended at {t_end:g} s, before T1 + T2 = "
                 f"{float(fields['t_band']):.4f} s"] + list(lines)
    return ("held" if held else "not-held",
            "Guarantee HELD" if held else "Guarantee NOT HELD", [str(x) for x in lines])


def _lines_from_fields(fields: dict) -> list[str]:
    """Reasons of a saved run's guarantee (a dict): the per-joint checks that failed."""
    names = fields.get("joint_names") or []
    out = []
    for key, bad in (("sigma_reached", False), ("band_held", False), ("diverged", True),
                     ("speed_ok", False), ("position_ok", False)):
        values = fields.get(key)
        if isinstance(values, list):
            failed = [str(names[i]) if i < len(names) else str(i)
                      for i, v in enumerate(values) if v is not None and bool(v) == bad]
            if failed:
                out.append(f"{key} {'true' if bad else 'false'}: {', '.join(failed)}")
    return out or ["every per-joint check passed"]


def _times(run) -> tuple[float | None, float | None, float | None, float | None]:
    """(T2, T1 + T2, sigma layer, band) of the run: the monitor's, else the bound of the
    run's FoPtSMC gains where there are some."""
    g = guarantee_fields(getattr(run, "guarantee", None))
    if g:
        return (g.get("t_sigma"), g.get("t_band"), g.get("sigma_layer"), g.get("band"))
    from .params import predefined_time_bound
    try:
        t1, t2 = predefined_time_bound(n=np.asarray(run.q).shape[1])
    except Exception:  # pragma: no cover - a robot the bound does not take
        return None, None, None, None
    return t2, t1 + t2, None, None


def options_table(run) -> dict:
    """The run's settings shown in the report."""
    out = {}
    for key in ("controller", "robot", "plant", "backend", "trajectory", "dt", "log_every",
                "seed"):
        if getattr(run, key, None) is not None:
            out[key] = plain(getattr(run, key))
    t = np.asarray(run.t)
    out["t_final"] = float(t[-1]) if t.size else None
    out["samples logged"] = int(t.size)
    for key, value in (getattr(run, "options", None) or {}).items():
        out[key] = plain(value)
    params = getattr(run, "params", None)
    if params is not None:
        out["params"] = plain(params)
    return out


def robot_limits(run) -> tuple[np.ndarray | None, bool]:
    """(torque limits, applied?): the run's own limits, else the shipped robot's of that
    name (drawn for reference: the run did not clip to them)."""
    limit = (getattr(run, "options", None) or {}).get("torque_limit")
    if limit is not None:
        return np.asarray(limit, dtype=float), True
    name = getattr(run, "robot", None)
    from . import robots
    if name == "puma560" or name in robots.BUILTIN:
        from .robot import Robot
        try:
            lim = Robot.builtin(name).torque_limit
        except Exception:  # pragma: no cover - a robot that cannot load here
            lim = None
        if lim is not None and len(lim) == np.asarray(run.tau).shape[1]:
            return np.asarray(lim, dtype=float), False
    return None, False


def _video_tag(video) -> str:
    if video is None:
        return ""
    path = pathlib.Path(video)
    if not path.is_file():
        raise InvalidInputError(f"video {str(path)!r} for the report does not exist")
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return ('<section><h2>Video</h2><video id="run-video" controls muted loop playsinline '
            f'width="640" src="data:video/mp4;base64,{data}"></video></section>')


def _kv_table(d: dict) -> str:
    rows = "".join(f"<tr><th>{html.escape(str(k))}</th><td><code>"
                   f"{html.escape(json.dumps(v) if not isinstance(v, str) else v)}"
                   "</code></td></tr>" for k, v in d.items())
    return f"<table>{rows}</table>"


CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:24px auto;
max-width:1100px;color:#222;padding:0 16px}
h1{font-size:1.5em;margin-bottom:4px} h2{font-size:1.15em;margin-top:28px}
.sub{color:#555;margin-top:0}
.verdict{padding:12px 16px;border-radius:6px;margin:16px 0;border:1px solid}
.verdict.held{background:#e8f6ec;border-color:#3a9a5a}
.verdict.not-held{background:#fdecea;border-color:#c0392b}
.verdict.none{background:#f2f2f2;border-color:#999}
.verdict h2{margin:0 0 6px 0} .verdict pre{margin:0;white-space:pre-wrap;font-size:.9em}
table{border-collapse:collapse;font-size:.88em;width:100%}
th,td{border-bottom:1px solid #e4e4e4;padding:4px 8px;text-align:left;vertical-align:top}
th{width:220px;color:#444;font-weight:600} code{word-break:break-all}
video{max-width:100%;border:1px solid #ccc}
"""


def html_page(run, video=None, title: str | None = None) -> str:
    """The report of ``run`` as one HTML string (see the module docstring)."""
    offline = _extras.require("plotly.offline", "the HTML run report")
    from . import report_plots as rp

    t = np.asarray(run.t, dtype=float)
    if t.size == 0:
        raise InvalidInputError("the run has no logged samples to report")
    n = np.asarray(run.q).shape[1]
    from .render_model import joint_names
    # Escaped: a name from a robot file must not close the plot's <script> ("</script>").
    names = [html.escape(str(nm)) for nm in
             (joint_names(run) or [f"joint {i + 1}" for i in range(n)])]
    t_sigma, t_band, layer, band = _times(run)
    marks = {"T2": (t_sigma, "dot"), "T1 + T2": (t_band, "dash")}
    limit, applied = robot_limits(run)
    figs = [rp.error_figure(t, np.asarray(run.e), names, marks, band),
            rp.torque_figure(t, np.asarray(run.tau), names, limit, applied),
            rp.sigma_figure(t, np.asarray(run.sigma), names, layer, marks)]
    plots = "".join(f'<section class="plot">{f.to_html(full_html=False, include_plotlyjs=False, div_id=f"plot-{i}", config={"displaylogo": False, "responsive": True})}</section>'  # noqa: E501
                    for i, f in enumerate(figs))
    css_class, headline, reasons = verdict(run)
    title = title or f"foptsmc run: {getattr(run, 'controller', 'run')} on " \
                     f"{getattr(run, 'robot', 'robot')}"
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    g = guarantee_fields(getattr(run, "guarantee", None))
    monitor = ("<section><h2>Monitor: every field</h2>" + _kv_table(g) + "</section>") if g \
        else ""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{html.escape(title)}</title><style>{CSS}</style>
<script>{offline.get_plotlyjs()}</script>
</head><body>
<h1>{html.escape(title)}</h1>
<p class="sub">{len(t)} logged samples, t = {t[0]:g} ... {t[-1]:g} s; written {stamp}</p>
<div class="verdict {css_class}" id="verdict"><h2>{html.escape(headline)}</h2>
<pre>{html.escape(chr(10).join(reasons))}</pre></div>
{_video_tag(video)}
{plots}
<section><h2>Run options</h2>{_kv_table(options_table(run))}</section>
{monitor}
</body></html>
"""


def write(run, path, *, video=None, title: str | None = None) -> pathlib.Path:
    """Write the report of ``run`` to ``path`` (.html); ``video``: an MP4 to embed (e.g.
    the one :func:`foptsmc.video.render` wrote).  Returns the path."""
    path = pathlib.Path(path)
    if path.suffix.lower() not in (".html", ".htm"):
        raise InvalidInputError(f"report {str(path)!r}: the file name must end in .html")
    if not path.parent.is_dir():
        raise InvalidInputError(f"report {str(path)!r}: folder {str(path.parent)!r} does "
                                "not exist")
    path.write_text(html_page(run, video=video, title=title), encoding="utf-8")
    return path


__all__ = ["html_page", "options_table", "plain", "verdict", "write"]
