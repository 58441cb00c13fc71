"""Checks of an untrusted URDF's size, element counts and numbers, before anything uses them.

:func:`symbolic.urdf.load` calls these (issue 21): a file or text larger than
:data:`MAX_BYTES` is refused before parsing; more than :data:`MAX_ELEMENTS` links or joints
before the tree is built; every ``<origin xyz rpy>`` (joints and inertials) must be three
finite numbers within :data:`MAX_OFFSET` m / :data:`MAX_ANGLE` rad, and the axis of every
movable joint three finite numbers of length within [:data:`MIN_AXIS`, :data:`MAX_AXIS`]
(a NaN origin used to load and fail every step, or be reported as "moves no mass"; an axis
of 1e-320 raised ZeroDivisionError).  Each check raises the loader's ``URDFError`` naming
the element.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Callable

#: Largest URDF accepted (bytes).  Real arm descriptions are a few hundred kB; a 35 MB
#: file of 300 000 links took more than 300 s and 2 GB to load.
MAX_BYTES = 16 * 1024 * 1024
#: Most <link> and most <joint> elements accepted.
MAX_ELEMENTS = 10_000
#: Largest |x|, |y|, |z| of an origin (m): far beyond any arm, far below overflow.
MAX_OFFSET = 1e4
#: Largest |roll|, |pitch|, |yaw| (rad): a few hundred turns; beyond it the angle has lost
#: its fractional digits (cos(1e308) is noise).
MAX_ANGLE = 1e3
#: Range of an axis' length (it is normalised; outside, the normalisation loses the
#: direction or overflows).
MIN_AXIS, MAX_AXIS = 1e-12, 1e12


def check_size(data: bytes | str, source: str, error: Callable[[str], Exception]) -> None:
    """Refuse text longer than :data:`MAX_BYTES`, before parsing."""
    size = len(data) if isinstance(data, bytes) else len(data.encode("utf-8", "surrogatepass"))
    if size > MAX_BYTES:
        raise error(f"URDF ({source}) has {size} bytes; at most {MAX_BYTES} are accepted")


def check_counts(tree: ET.Element, error: Callable[[str], Exception]) -> None:
    """Refuse more than :data:`MAX_ELEMENTS` links or joints."""
    for tag in ("link", "joint"):
        count = sum(1 for _ in tree.iterfind(tag))
        if count > MAX_ELEMENTS:
            raise error(f"the URDF has {count} <{tag}> elements; at most {MAX_ELEMENTS} are "
                        "accepted")


def _triple(text: str, where: str, key: str, error) -> list[float]:
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        values = []
    if len(values) != 3:
        raise error(f"{where}: {key}={text!r} must be three numbers")
    if not all(math.isfinite(v) for v in values):
        raise error(f"{where}: {key}={text!r} must be three finite numbers")
    return values


def check_origin(element: ET.Element, where: str, error) -> None:
    """The element's ``<origin>`` (if any): finite xyz within MAX_OFFSET, rpy within
    MAX_ANGLE."""
    origin = element.find("origin")
    if origin is None:
        return
    for key, cap, unit in (("xyz", MAX_OFFSET, "m"), ("rpy", MAX_ANGLE, "rad")):
        text = origin.get(key)
        if text is None:
            continue
        values = _triple(text, f"{where} <origin>", key, error)
        if max(abs(v) for v in values) > cap:
            raise error(f"{where} <origin>: {key}={text!r} is out of range (|value| <= "
                        f"{cap:g} {unit})")


def check_axis(joint: ET.Element, where: str, error) -> None:
    """A movable joint's ``<axis xyz>`` (if any): three finite numbers, length in
    [MIN_AXIS, MAX_AXIS]."""
    axis = joint.find("axis")
    if axis is None or axis.get("xyz") is None:
        return
    text = axis.get("xyz")
    values = _triple(text, f"{where} <axis>", "xyz", error)
    scale = max(abs(v) for v in values)
    # the length without under/overflow: scale * |values / scale|
    length = 0.0 if scale == 0 else scale * math.sqrt(sum((v / scale) ** 2 for v in values))
    if not MIN_AXIS <= length <= MAX_AXIS:
        raise error(f"{where} has an invalid axis {text!r}: need three numbers, not all "
                    f"zero, of length between {MIN_AXIS:g} and {MAX_AXIS:g}")


def check_numbers(tree: ET.Element, error: Callable[[str], Exception]) -> None:
    """Every joint's and inertial's origin, every movable joint's axis."""
    for joint in tree.iterfind("joint"):
        where = f"joint {joint.get('name')!r}"
        check_origin(joint, where, error)
        if joint.get("type") != "fixed":
            check_axis(joint, where, error)
    for link in tree.iterfind("link"):
        inertial = link.find("inertial")
        if inertial is not None:
            check_origin(inertial, f"link {link.get('name')!r} <inertial>", error)


__all__ = ["MAX_BYTES", "MAX_ELEMENTS", "MAX_OFFSET", "MAX_ANGLE", "MIN_AXIS", "MAX_AXIS",
           "check_size", "check_counts", "check_origin", "check_axis", "check_numbers"]
