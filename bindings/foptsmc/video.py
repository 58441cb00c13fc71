"""Videos of finished runs: ``foptsmc.video.render(run, "run.mp4")``, ``foptsmc run ...
--video run.mp4``.

The arm is drawn at the logged q, the desired pose q_des beside it as a translucent green
ghost, with the time, the phase of the predefined-time argument (reaching until T2, sliding
until T1 + T2, then the error band) and the monitor's state as an overlay.  Frames are
sampled at the video's frame rate from the log (q interpolated between logged samples, so
a run logged every k-th sample still plays at its real speed); the overlay reads the last
logged sample at or before each frame's time.

Drawing: MuJoCo's renderer, headless (:mod:`foptsmc.render_gl`: EGL, else OSMesa); the
model: :mod:`foptsmc.render_model`.  Encoding: h264 in an MP4 through ``imageio-ffmpeg``
(its wheel carries an ffmpeg binary: nothing to install from the system).  Needs the
``video`` extra (``pip install 'foptsmc[video]'``).
"""
from __future__ import annotations

import math
import pathlib

import numpy as np

from . import _extras
from .errors import InvalidInputError

FPS = 30
WIDTH, HEIGHT = 640, 480
#: The ghost's colour (desired pose q_des).
GHOST_RGBA = (0.1, 0.75, 0.25, 0.35)


def frame_times(t: np.ndarray, fps: float, t_start: float | None = None,
                t_end: float | None = None) -> np.ndarray:
    """The frames' times: t_start, t_start + 1/fps, ... up to t_end (default the log's)."""
    t = np.asarray(t, dtype=float)
    if t.size == 0:
        raise InvalidInputError("the run has no logged samples to draw")
    lo = float(t[0]) if t_start is None else max(float(t_start), float(t[0]))
    hi = float(t[-1]) if t_end is None else min(float(t_end), float(t[-1]))
    if not hi >= lo:
        raise InvalidInputError(f"no samples between t = {lo:g} and {hi:g} s")
    count = int(math.floor((hi - lo) * fps + 1e-9)) + 1
    return lo + np.arange(count) / fps


def sample(t: np.ndarray, values: np.ndarray, times: np.ndarray) -> np.ndarray:
    """(frames, n): ``values`` (samples, n) linearly interpolated at ``times``."""
    values = np.asarray(values, dtype=float)
    return np.column_stack([np.interp(times, t, values[:, i]) for i in range(values.shape[1])])


class MonitorView:
    """The monitor's state over time, from the log and ``run.guarantee`` (read through
    its attributes, so fields the monitor gains need no change here)."""

    def __init__(self, run):
        g = getattr(run, "guarantee", None)
        if isinstance(g, dict):
            from types import SimpleNamespace
            g = SimpleNamespace(**g)
        # The phase needs these four; a verdict without them shows the verdict only.
        self.settings = None if g is None else tuple(
            getattr(g, k, None) for k in ("t_sigma", "t_band", "band", "sigma_layer"))
        if self.settings is not None and None in self.settings:
            self.settings = None
        self.g = g
        self.reason = getattr(run, "guarantee_reason", None)
        self.t = np.asarray(run.t, dtype=float)
        self.abs_e = np.abs(np.asarray(run.e, dtype=float)).max(axis=1)
        sigma = np.abs(np.asarray(run.sigma, dtype=float))
        if self.settings is not None:
            layer = float(g.sigma_layer)
            inside = sigma <= layer
            first = np.where(inside.any(axis=0), inside.argmax(axis=0), len(self.t))
            self.reached_by = np.sort(first)  # the k-th joint reached at sample reached_by[k]
            late = self.t >= float(g.t_band)
            running = np.where(late, self.abs_e, 0.0)
            self.max_after = np.maximum.accumulate(running)

    def verdict(self) -> str:
        if self.g is None:
            return "monitor: none" + (f" ({self.reason})" if self.reason else "")
        held = getattr(self.g, "held", None)
        short = self.settings is not None and self.t[-1] < float(self.g.t_band)
        return "run's verdict: " + ("HELD" if held else "NOT HELD") + (
            " (ended before T1 + T2)" if short else "")

    def lines(self, time: float) -> tuple[str, str]:
        """(labels, values) for the overlay at ``time``."""
        k = max(int(np.searchsorted(self.t, time, side="right")) - 1, 0)
        left, right = ["time", "max |e|"], [f"{time:.2f} s", f"{self.abs_e[k]:.2e} rad"]
        g = self.g
        if self.settings is None:
            return "\n".join(left), "\n".join(right)
        t_sigma, t_band, band = float(g.t_sigma), float(g.t_band), float(g.band)
        if time < t_sigma:
            phase = f"reaching (T2 = {t_sigma:.2f} s)"
        elif time < t_band:
            phase = f"sliding (T1 + T2 = {t_band:.2f} s)"
        else:
            phase = f"after T1 + T2: band {band:g} rad"
        reached = int(np.sum(self.reached_by <= k))
        left += ["phase", "|sigma| in layer"]
        right += [phase, f"{reached}/{len(self.reached_by)} joints"]
        if time >= t_band:
            ok = self.max_after[k] < band
            left.append("band so far")
            right.append(("held" if ok else "MISSED") + f" (max {self.max_after[k]:.2e})")
        return "\n".join(left), "\n".join(right)


def _font_scale(height: int) -> int:
    """MuJoCo's font scale (50 ... 200 %) for a frame height: the overlay's share of the
    frame stays about the same."""
    for limit, scale in ((300, 50), (420, 100), (800, 150)):
        if height < limit:
            return scale
    return 200


class _Scene:
    """MuJoCo's offscreen renderer for one model: the arm, the ghost, the overlay."""

    def __init__(self, view, width: int, height: int, bounds: np.ndarray):
        from . import render_gl
        mujoco = _extras.require("mujoco", "a video of a run")
        self.mj = mujoco
        self.view, self.width, self.height = view, width, height
        model = view.model
        model.vis.global_.offwidth = max(int(model.vis.global_.offwidth), width)
        model.vis.global_.offheight = max(int(model.vis.global_.offheight), height)
        self.gl = render_gl.context(width, height)
        self.ctx = mujoco.MjrContext(model, _font_scale(height))
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self.ctx)
        self.scene = mujoco.MjvScene(model, maxgeom=2 * model.ngeom + 100)
        # Shadows and reflections multiply the cost of a frame by 5 on Mesa's software
        # renderer (0.17 -> 0.034 s at 640x480 on a loaded 2-core VM): off.
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        self.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        self.data, self.ghost = mujoco.MjData(model), mujoco.MjData(model)
        self.opt, self.pert = mujoco.MjvOption(), mujoco.MjvPerturb()
        self.cam = mujoco.MjvCamera()
        lo, hi = bounds
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE.value
        self.cam.lookat[:] = (lo + hi) / 2
        self.cam.lookat[2] += 0.08 * float(np.max(hi - lo))  # room for the overlay
        self.cam.distance = 1.9 * float(np.max(hi - lo)) + 0.25
        self.cam.azimuth, self.cam.elevation = 135.0, -18.0
        self.rect = mujoco.MjrRect(0, 0, width, height)
        self.pixels = np.zeros((height, width, 3), dtype=np.uint8)

    def _pose(self, data, q) -> None:
        data.qpos[self.view.qpos] = q
        self.mj.mj_kinematics(self.view.model, data)

    def render(self, q, q_des, text: tuple[str, str], verdict: str, legend: str) -> np.ndarray:
        mj, model, scn = self.mj, self.view.model, self.scene
        self._pose(self.data, q)
        mj.mjv_updateScene(model, self.data, self.opt, self.pert, self.cam,
                           mj.mjtCatBit.mjCAT_ALL.value, scn)
        if q_des is not None:
            self._pose(self.ghost, q_des)
            start = scn.ngeom
            mj.mjv_addGeoms(model, self.ghost, self.opt, self.pert,
                            mj.mjtCatBit.mjCAT_DYNAMIC.value, scn)
            for i in range(start, scn.ngeom):
                scn.geoms[i].rgba[:] = GHOST_RGBA
        mj.mjr_render(self.rect, scn, self.ctx)
        mj.mjr_overlay(mj.mjtFont.mjFONT_NORMAL.value, mj.mjtGridPos.mjGRID_TOPLEFT.value,
                       self.rect, text[0], text[1], self.ctx)
        narrow = self.width < 560  # no room beside the state: the legend goes below
        mj.mjr_overlay(mj.mjtFont.mjFONT_NORMAL.value,
                       mj.mjtGridPos.mjGRID_BOTTOMLEFT.value, self.rect,
                       legend.replace("\n", "; ") + "\n" + verdict if narrow else verdict,
                       "", self.ctx)
        if not narrow:
            mj.mjr_overlay(mj.mjtFont.mjFONT_NORMAL.value,
                           mj.mjtGridPos.mjGRID_TOPRIGHT.value, self.rect, legend, "",
                           self.ctx)
        mj.mjr_readPixels(self.pixels, None, self.rect, self.ctx)
        return np.flipud(self.pixels)

    def close(self) -> None:
        self.ctx.free()
        self.gl.free()


def _bounds(view, poses) -> np.ndarray:
    """(lo, hi) of every moving body's position over ``poses`` (a few of them)."""
    mujoco = _extras.require("mujoco", "a video of a run")
    data = mujoco.MjData(view.model)
    pts = []
    for q in poses:
        data.qpos[view.qpos] = q
        mujoco.mj_kinematics(view.model, data)
        pts.append(np.array(data.xpos[1:]))
    pts = np.concatenate(pts)
    return np.array([pts.min(axis=0), pts.max(axis=0)])


def _even(v: int, name: str) -> int:
    v = int(v)
    if v < 16 or v > 4096:
        raise InvalidInputError(f"{name} = {v} must be within 16 ... 4096 pixels")
    return v + (v % 2)  # h264 with yuv420p needs even sizes


def frames(run, *, model=None, fps: float = FPS, width: int = WIDTH, height: int = HEIGHT,
           ghost: bool = True, t_start: float | None = None, t_end: float | None = None):
    """Yield the video's frames, (height, width, 3) uint8 arrays (see :func:`render`)."""
    from . import render_model

    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 0 < fps <= 240):
        raise InvalidInputError(f"fps = {fps!r} must be within (0, 240]")
    width, height = _even(width, "width"), _even(height, "height")
    view = render_model.for_run(run, model)
    times = frame_times(run.t, fps, t_start, t_end)
    q = sample(run.t, run.q, times)
    q_des = sample(run.t, run.q_des, times) if ghost and run.q_des is not None else None
    picks = q[:: max(1, len(q) // 20)]
    bounds = _bounds(view, picks if q_des is None else np.vstack([picks, q_des[::10]]))
    monitor = MonitorView(run)
    legend = "arm: logged q" + ("\nghost: desired q_des" if q_des is not None else "")
    scene = _Scene(view, width, height, bounds)
    verdict = monitor.verdict()
    try:
        for i, time in enumerate(times):
            yield scene.render(q[i], None if q_des is None else q_des[i],
                               monitor.lines(float(time)), verdict, legend)
    finally:
        scene.close()


def count(run, fps: float = FPS, t_start=None, t_end=None) -> int:
    """How many frames :func:`frames` yields."""
    return len(frame_times(run.t, fps, t_start, t_end))


def render(run, path, *, model=None, fps: float = FPS, width: int = WIDTH,
           height: int = HEIGHT, ghost: bool = True, t_start: float | None = None,
           t_end: float | None = None, progress: bool | None = None,
           quality: float = 7.0) -> pathlib.Path:
    """Write an MP4 (h264) of a finished run to ``path``; return the path.

    ``run``: a :class:`foptsmc.SimulationResult` (or anything with ``t``, ``q``,
    ``q_des``, ``e``, ``sigma`` and optionally ``guarantee``, ``options``, ``robot``).
    ``model``: the MJCF / URDF file to draw with (default: the run's MuJoCo plant, or the
    shipped robot of that name; :mod:`foptsmc.render_model`).  ``fps``, ``width``,
    ``height``: the video's; ``t_start``, ``t_end``: a part of the run; ``ghost``: draw
    q_des; ``progress``: a tqdm bar (default: when stderr is a terminal); ``quality``:
    imageio-ffmpeg's 0-10."""
    ffmpeg = _extras.require("imageio_ffmpeg", "a video of a run")
    path = pathlib.Path(path)
    if path.suffix.lower() != ".mp4":
        raise InvalidInputError(f"video {str(path)!r}: the file name must end in .mp4")
    if path.parent and not path.parent.is_dir():
        raise InvalidInputError(f"video {str(path)!r}: folder {str(path.parent)!r} does not "
                                "exist")
    gen = frames(run, model=model, fps=fps, width=width, height=height, ghost=ghost,
                 t_start=t_start, t_end=t_end)
    total = count(run, fps, t_start, t_end)
    if progress is None:
        import sys
        progress = sys.stderr.isatty()
    from tqdm import tqdm
    bar = tqdm(total=total, desc=f"video {path.name}", unit="frame", disable=not progress)
    first = next(gen)
    h, w = first.shape[:2]
    writer = ffmpeg.write_frames(str(path), (w, h), fps=fps, codec="libx264",
                                 pix_fmt_out="yuv420p", quality=quality, macro_block_size=1,
                                 ffmpeg_log_level="error")
    writer.send(None)
    done = False
    try:
        writer.send(np.ascontiguousarray(first))
        bar.update()
        for frame in gen:
            writer.send(np.ascontiguousarray(frame))
            bar.update()
        done = True
    finally:
        gen.close()
        writer.close()
        bar.close()
        if not done:  # no half-written video left behind (Ctrl-C, a failed frame)
            path.unlink(missing_ok=True)
    return path


__all__ = ["FPS", "HEIGHT", "MonitorView", "WIDTH", "count", "frame_times", "frames",
           "render", "sample"]
