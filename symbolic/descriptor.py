"""C source of a robot descriptor (``fop_robot_desc`` of ``foptsmc.h``).

The descriptor is what the hand-written runtime knows of an arm: its size, names and limits
and the entry points of its generated functions (:data:`.functions.ROBOT_SIGNATURES`).  It
is generated beside the functions, for the built-in PUMA 560 (``generated/``) and for every
robot package (:mod:`.package`), from one template.
"""
from __future__ import annotations

import hashlib
import math

import casadi as ca

from . import textsafe
from .functions import ROBOT_SIGNATURES
from .robot import RobotModel

#: Descriptor layout version (FOP_ROBOT_ABI_VERSION in foptsmc.h, checked at compile time
#: through the generated fopgen_abi.h).  4: the arm only (the laws have their own
#: descriptors, symbolic/law_descriptor.py), with inverse_dynamics.
ABI_VERSION = 4


def c_double(x: float) -> str:
    """A C literal that reads back as exactly ``x`` (shortest round-trip repr)."""
    if math.isinf(x):
        return "HUGE_VAL" if x > 0 else "-HUGE_VAL"
    if math.isnan(x):
        raise ValueError("NaN in a robot descriptor")
    text = repr(float(x))
    return text if any(c in text for c in ".eE") else text + ".0"


def c_string(text: str) -> str:
    """A C string literal of ``text`` (UTF-8, octal escapes): :func:`.textsafe.c_string`."""
    return textsafe.c_string(text)


def content_hash(*parts: str | bytes) -> str:
    """Short SHA-256 of the given texts (what determined a generated robot)."""
    h = hashlib.sha256()
    for part in parts:
        h.update(part.encode() if isinstance(part, str) else part)
        h.update(b"\0")
    return h.hexdigest()[:16]


def source(robot: RobotModel, prefix: str, getter: str, gen_header: str, digest: str,
           export: bool, banner: str) -> str:
    """The descriptor's C file: static tables and ``const fop_robot_desc *getter(void)``."""
    n = robot.n
    # No user text in comments: the robot's name is a checked identifier, its joint names
    # and source are written only as escaped string literals (or not at all).
    lines = [f"/* {textsafe.c_comment(banner)} Do not edit. */",
             f"/* Robot descriptor of {textsafe.c_comment(robot.name)} ({n} joints). */",
             "#include <math.h>", "", '#include "foptsmc.h"', f'#include "{gen_header}"', ""]
    if export:
        lines += ['#define FOPGEN_EXPORT __attribute__((visibility("default")))', ""]
    else:
        lines += ["#define FOPGEN_EXPORT", ""]
    lines.append(f"static const char *const joint_names[{n}] = {{"
                 + ", ".join(c_string(j) for j in robot.joint_names) + "};")
    arrays = {}
    for field in ("torque_limit", "position_lower", "position_upper", "velocity_limit"):
        values = getattr(robot, field)
        if values is not None:
            lines.append(f"static const double {field}[{n}] = {{"
                         + ", ".join(c_double(v) for v in values) + "};")
            arrays[field] = field
        else:
            arrays[field] = "0"
    lines.append(f"static const double home[{n}] = {{"
                 + ", ".join(c_double(v) for v in robot.home_pose()) + "};")
    lines += ["", "static const fop_robot_desc desc = {",
              f"    {ABI_VERSION}, {n}, {c_string(robot.name)}, joint_names,",
              f"    {arrays['torque_limit']}, {arrays['position_lower']}, "
              f"{arrays['position_upper']}, {arrays['velocity_limit']}, home,",
              f"    {c_string(digest)}, {c_string(ca.__version__)},"]
    entries = []
    for short in ROBOT_SIGNATURES:
        if short == "coriolis" and robot.coriolis is None:
            entries.append("FOP_FUNCTION_NONE")
        else:
            entries.append(f"FOP_FUNCTION({prefix}{short})")
    lines += ["    " + ",\n    ".join(entries), "};", "",
              f"FOPGEN_EXPORT const fop_robot_desc *{getter}(void) {{ return &desc; }}", ""]
    return "\n".join(lines)
