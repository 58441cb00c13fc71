"""Optional dependencies (the package's extras) and the one-line error naming the extra.

The base install (numpy, cffi, tqdm) is what ``import foptsmc``, the built-in PUMA 560 and
the C path need.  Everything else is an extra of ``pyproject.toml``:

* ``codegen`` -- CasADi (pinned: ``generated/`` is drift-checked against it), adam-robotics
  and scipy: the symbolic core (``foptsmc.symbolic``), the Python reference simulation,
  URDF robots, ``foptsmc codegen``, the fractional benchmark, sampled trajectories;
* ``plots`` -- matplotlib: the figures of ``reproduce``, ``montecarlo`` and ``sweep``;
* ``sweep`` -- dask.distributed and pyarrow: ``foptsmc sweep``;
* ``mujoco`` -- the MuJoCo plant;
* ``video`` -- MuJoCo and imageio-ffmpeg: videos of runs (``foptsmc.video``);
* ``report`` -- plotly: the HTML run report (``foptsmc.report``).

A missing one raises :class:`MissingExtraError` whose message is a single line naming the
extra to install; the command line prints that line without a traceback.
"""
from __future__ import annotations

import importlib
from types import ModuleType

from .errors import FoptsmcError

#: The import name of each optional dependency -> the extra that installs it.
EXTRA_OF = {
    "casadi": "codegen",
    "adam": "codegen",
    "scipy": "codegen",
    "matplotlib": "plots",
    "dask": "sweep",
    "distributed": "sweep",
    "pyarrow": "sweep",
    "mujoco": "mujoco",
    "imageio_ffmpeg": "video",
    "plotly": "report",
}


class MissingExtraError(FoptsmcError, ImportError):
    """An optional dependency is not installed; the message names the extra to install."""

    def __init__(self, module: str, extra: str, feature: str):
        FoptsmcError.__init__(
            self, f"{feature} needs {module}, which is not installed: "
                  f"pip install 'foptsmc[{extra}]'")
        self.module = module
        self.extra = extra
        self.name = module  # ImportError's attribute: the module that was not found


def require(module: str, feature: str) -> ModuleType:
    """Import ``module`` (an optional dependency listed in :data:`EXTRA_OF`, or a submodule
    of one), or raise :class:`MissingExtraError` saying which extra installs it."""
    top = module.partition(".")[0]
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        missing = (exc.name or "").partition(".")[0]
        if missing in EXTRA_OF:
            raise MissingExtraError(missing, EXTRA_OF[missing], feature) from None
        if missing == top:  # pragma: no cover - a module missing from EXTRA_OF
            raise MissingExtraError(top, "all", feature) from None
        raise


def symbolic(name: str, feature: str = "the symbolic core (CasADi)") -> ModuleType:
    """``foptsmc.symbolic.<name>`` of the installed package, or ``symbolic.<name>`` from a
    source tree; :class:`MissingExtraError` (the ``codegen`` extra) when CasADi is missing."""
    require("casadi", feature)
    try:
        return importlib.import_module(f"foptsmc.symbolic.{name}")
    except ModuleNotFoundError as exc:
        if exc.name not in ("foptsmc.symbolic", f"foptsmc.symbolic.{name}"):
            missing = (exc.name or "").partition(".")[0]
            if missing in EXTRA_OF:
                raise MissingExtraError(missing, EXTRA_OF[missing], feature) from None
            raise
    try:  # a source tree: symbolic/ beside bindings/
        return importlib.import_module(f"symbolic.{name}")
    except ModuleNotFoundError as exc:
        missing = (exc.name or "").partition(".")[0]
        if missing in EXTRA_OF:
            raise MissingExtraError(missing, EXTRA_OF[missing], feature) from None
        raise
