"""Robot description files shipped with foptsmc, and their defaults.

``BUILTIN`` maps a short name to the file (beside this module) and per-robot defaults:

* ``file`` -- the URDF file name in this package;
* ``n`` -- number of joints of the arm's chain;
* ``home`` -- a pose inside the URDF's position limits (rad), the centre of the default
  trajectory;
* ``torque_limit`` -- the URDF's ``<limit effort=...>`` per joint (N m), for reference;
  :func:`foptsmc.symbolic.urdf.load` reads the same values from the file.

``path(name)`` gives the file's location through :mod:`importlib.resources`, so it works
from a source tree and from an installed wheel alike.  The files are dynamics-only
versions of those in ``example-robot-data`` 6.0.0 (UR5, Panda, xArm7); see ``README.md`` here for origin,
changes and licences.
"""
from __future__ import annotations

import pathlib
from importlib import resources

BUILTIN: dict[str, dict] = {
    "ur5": {
        "file": "ur5.urdf",
        "n": 6,
        "home": (0.0, -1.57, 1.57, -1.57, -1.57, 0.0),
        "torque_limit": (150.0, 150.0, 150.0, 28.0, 28.0, 28.0),
    },
    "panda": {
        "file": "panda.urdf",
        "n": 7,
        "home": (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785),
        "torque_limit": (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0),
    },
    "xarm7": {  # home: the middle of each joint's range (0 for the +-2 pi joints)
        "file": "xarm7.urdf",
        "n": 7,
        "home": (0.0, 0.0177, 0.0, 1.86751, 0.0, 0.72431, 0.0),
        "torque_limit": (50.0, 50.0, 30.0, 30.0, 30.0, 20.0, 20.0),
    },
}


#: Dynamics-only MJCF copies of MuJoCo Menagerie arms (``mjcf/``; see its README.md).
MJCF = {"panda": "panda.xml", "ur5e": "ur5e.xml"}


def mjcf_path(name: str) -> pathlib.Path:
    """Path of a shipped MJCF (``"panda"``, ``"ur5e"``: Menagerie's, dynamics only)."""
    if name not in MJCF:
        raise KeyError(f"no shipped MJCF {name!r}; shipped: {', '.join(sorted(MJCF))}")
    return pathlib.Path(str(resources.files(__name__) / "mjcf" / MJCF[name]))


def names() -> tuple[str, ...]:
    """The names of the shipped robots, sorted."""
    return tuple(sorted(BUILTIN))


def path(name: str) -> pathlib.Path:
    """Filesystem path of the shipped URDF of robot ``name`` (a key of :data:`BUILTIN`).

    Raises KeyError naming the known robots for an unknown name.
    """
    try:
        entry = BUILTIN[name]
    except KeyError:
        raise KeyError(f"unknown built-in robot {name!r}; known: {', '.join(names())}") from None
    # The package is always installed unpacked (it loads a shared library next to it),
    # so the resource is a real file.
    return pathlib.Path(str(resources.files(__name__).joinpath(entry["file"])))


__all__ = ["BUILTIN", "names", "path"]
