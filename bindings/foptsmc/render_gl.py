"""A headless OpenGL context for MuJoCo's renderer: EGL (Mesa's software or a GPU's driver)
by default, OSMesa (Debian's ``libosmesa6``) when EGL does not work, and a one-line error
when neither does.

The backend is chosen once per process.  PyOpenGL binds its platform at its first import
(``PYOPENGL_PLATFORM``), so a backend that fails cannot be swapped for another in the same
process: each candidate is first tried in a short child process (about 1 s), and only the
one that works is set up here.  ``MUJOCO_GL=egl`` or ``MUJOCO_GL=osmesa`` (or an already
set ``PYOPENGL_PLATFORM``) restricts the choice to that backend.
"""
from __future__ import annotations

import importlib
import os
import subprocess
import sys

from .errors import FoptsmcError

#: Tried in this order.
BACKENDS = ("egl", "osmesa")
_PROBE = """
import sys, importlib
GL = importlib.import_module("mujoco." + sys.argv[1]).GLContext
ctx = GL(16, 16); ctx.make_current()
import mujoco
model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='.1'/></worldbody></mujoco>")
mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100.value)
"""
_CHOSEN: str | None = None


class RenderError(FoptsmcError):
    """No headless OpenGL backend works (the message is one line naming what to install)."""


def candidates() -> tuple[str, ...]:
    """The backends to try: the one asked for by PYOPENGL_PLATFORM or MUJOCO_GL, else all."""
    for var in ("PYOPENGL_PLATFORM", "MUJOCO_GL"):
        asked = os.environ.get(var, "").strip().lower()
        if asked in BACKENDS:
            return (asked,)
        if asked:
            raise RenderError(f"{var}={asked!r}: a video renders headless with 'egl' or "
                              "'osmesa' (unset it to let foptsmc choose)")
    return BACKENDS


def _probe(backend: str) -> str | None:
    """None when ``backend`` renders in a child process, else its last error line."""
    env = dict(os.environ, PYOPENGL_PLATFORM=backend, MUJOCO_GL=backend)
    try:
        proc = subprocess.run([sys.executable, "-c", _PROBE, backend], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              timeout=60)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return str(exc)
    if proc.returncode == 0:
        return None
    lines = [ln.strip() for ln in proc.stderr.splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit status {proc.returncode}"


def backend() -> str:
    """The backend of this process ('egl' or 'osmesa'), chosen on first use."""
    global _CHOSEN
    if _CHOSEN is None:
        errors = []
        for name in candidates():
            err = _probe(name)
            if err is None:
                _CHOSEN = name
                break
            errors.append(f"{name}: {err}")
        else:
            raise RenderError(
                "rendering a video needs headless OpenGL and none works ("
                + "; ".join(errors) + "): install Debian's libegl1 and libgl1-mesa-dri "
                "(EGL) or libosmesa6 (OSMesa), or set MUJOCO_GL to one that works")
        os.environ["PYOPENGL_PLATFORM"] = _CHOSEN
    return _CHOSEN


def context(width: int, height: int):
    """A current MuJoCo GLContext of at least ``width`` x ``height`` (call ``.free()``)."""
    name = backend()
    try:
        ctx = importlib.import_module(f"mujoco.{name}").GLContext(width, height)
        ctx.make_current()
    except Exception as exc:  # e.g. PyOpenGL already bound to another platform
        raise RenderError(f"headless OpenGL ({name}) failed in this process: "
                          f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}"
                          ) from None
    return ctx


__all__ = ["BACKENDS", "RenderError", "backend", "candidates", "context"]
