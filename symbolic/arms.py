"""The shipped URDF arms that are built into the library: the UR5 and the Panda.

The PUMA 560 of the paper is a closed-form model (:mod:`.puma560`); the UR5 and the Panda
are URDFs shipped with the package (``foptsmc/robots/``).  Both kinds are generated into
``generated/`` by :mod:`.codegen` and compiled into ``libfoptsmc``, so that
``Robot.ur5()`` / ``Robot.panda()`` and ``fop_robot_ur5()`` / ``fop_robot_panda()`` need no
CasADi, adam or compiler at run time.

One source of truth: the model of a built-in arm is :func:`model` -- exactly what
``Robot.from_urdf(<shipped URDF>, name=<name>, home=<its home>)`` builds (same file, same
options, no extra joint terms) -- and both the generator and ``Robot.ur5().model`` (the
Python reference) call it.  The built-in descriptor's content hash (:func:`content_hash`)
covers everything the descriptor holds: the generated C of the arm's functions, the URDF's
bytes (limits, joint names) and the home pose.
"""
from __future__ import annotations

import hashlib
import importlib.util
import pathlib

from . import descriptor, urdf
from .robot import RobotModel

#: The built-in URDF arms, in the order of the library's table (fopgen_arms.c).
NAMES = ("ur5", "panda")


def shipped_folder() -> pathlib.Path:
    """The folder of the shipped robot files: ``bindings/foptsmc/robots`` in a source tree,
    ``foptsmc/robots`` beside ``foptsmc/symbolic`` in an installed package."""
    here = pathlib.Path(__file__).resolve().parent
    for folder in (here.parent / "bindings" / "foptsmc" / "robots", here.parent / "robots"):
        if (folder / "__init__.py").is_file():
            return folder
    raise FileNotFoundError(f"the shipped robot files are neither in {here.parent}/bindings/"
                            f"foptsmc/robots nor in {here.parent}/robots")


def shipped_table(folder: pathlib.Path | None = None) -> dict[str, dict]:
    """``BUILTIN`` of ``foptsmc/robots/__init__.py`` (file names and home poses), read by
    path: the generator runs before the package's C library exists, so it cannot import
    ``foptsmc``."""
    folder = shipped_folder() if folder is None else folder
    spec = importlib.util.spec_from_file_location("_foptsmc_shipped_robots",
                                                  folder / "__init__.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.BUILTIN


def model(name: str, path: pathlib.Path | str, home) -> RobotModel:
    """The built-in arm ``name`` from its shipped URDF at ``path`` with pose ``home``: what
    ``Robot.from_urdf(path, name=name, home=home)`` builds."""
    if name not in NAMES:
        raise ValueError(f"{name!r} is not a built-in URDF arm ({', '.join(NAMES)})")
    return urdf.load(path, name=name, home=tuple(home))


def content_hash(functions_c: bytes, urdf_bytes: bytes, home) -> str:
    """Content hash of a built-in arm's descriptor: its functions' generated C, the URDF's
    bytes and the home pose (``repr`` of the floats: exact)."""
    return descriptor.content_hash(b"builtin-arm", functions_c,
                                   hashlib.sha256(urdf_bytes).hexdigest(),
                                   repr(tuple(float(v) for v in home)))
