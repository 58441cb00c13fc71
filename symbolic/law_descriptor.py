"""C source of a law descriptor (``fop_law_desc`` of ``foptsmc.h``), one per (robot, law).

The descriptor is what the runtime knows of a law for one arm: its name, the number of
joints and the content hash of the robot it was generated for (the controller refuses a
law made for another arm), its parameter table (:class:`symbolic.law.Param` rows: names,
sizes, offsets, defaults, bounds, flags, units, docs), its fractional channels, its state
and the entry points of its generated functions (:func:`symbolic.law.functions`).  It is
generated beside the functions, for the PUMA 560's built-in laws (``generated/``) and for
law packages (:mod:`.package`), from one template.
"""
from __future__ import annotations

import math

import casadi as ca

from .descriptor import c_double, c_string
from .law import Law
from .robot import RobotModel

#: Law descriptor layout version (FOP_LAW_ABI_VERSION in foptsmc.h, checked at compile time
#: through the generated fopgen_abi.h).  2: the optional torque_plain stage.
ABI_VERSION = 2

#: Row flags (FOP_PARAM_* in foptsmc.h).
FLAG_LO_CLOSED, FLAG_HI_CLOSED, FLAG_PER_JOINT, FLAG_ORDER = 1, 2, 4, 8
#: The row is one of ``Law.plain_when_zero`` (FOP_PARAM_PLAIN_ZERO).
FLAG_PLAIN_ZERO = 16
#: Law flags (FOP_LAW_* in foptsmc.h): the law reads D^(1+alpha) (else the engine skips it).
LAW_USES_D1ALPHA = 1
#: The first n state values are the previous torque, set to the applied one by the loops.
LAW_APPLIED_TORQUE = 2

ROLES = ("signal", "surface", "torque", "torque_plain")


def row_flags(law: Law, row) -> int:
    flags = 0
    if row.lo_closed and math.isfinite(row.lo):
        flags |= FLAG_LO_CLOSED
    if row.hi_closed and math.isfinite(row.hi):
        flags |= FLAG_HI_CLOSED
    if row.per_joint:
        flags |= FLAG_PER_JOINT
    if law.order == row.name:
        flags |= FLAG_ORDER
    if row.name in law.plain_when_zero:
        flags |= FLAG_PLAIN_ZERO
    return flags


def law_flags(fns: dict[str, ca.Function], law: Law | None = None) -> int:
    """LAW_USES_D1ALPHA if a stage depends on its d_1alpha input; LAW_APPLIED_TORQUE if the
    law declares ``applied_torque``."""
    flags = LAW_APPLIED_TORQUE if law is not None and law.applied_torque else 0
    for role in ("surface", "torque", "torque_plain"):
        f = fns.get(role)
        if f is None:
            continue
        ins = f.sx_in()
        if ins[6].numel() and any(ca.depends_on(out, ins[6]) for out in f.call(ins)):
            return flags | LAW_USES_D1ALPHA
    return flags


def source(law: Law, robot: RobotModel, fns: dict[str, ca.Function], getter: str,
           gen_header: str, robot_hash: str, digest: str, export: bool, banner: str) -> str:
    """The descriptor's C file: static tables and ``const fop_law_desc *getter(void)``."""
    n = robot.n
    names = [p.name for p in law.params]
    lines = [f"/* {banner} Do not edit. */",
             f"/* Law descriptor of {law.name} for robot {robot.name} ({n} joints). */",
             "#include <math.h>", "", '#include "foptsmc.h"', f'#include "{gen_header}"', ""]
    if export:
        lines += ['#define FOPGEN_EXPORT __attribute__((visibility("default")))', ""]
    else:
        lines += ["#define FOPGEN_EXPORT", ""]
    rows = []
    for row, off, size in law.layout(n):
        gt = names.index(row.greater_than) if row.greater_than is not None else -1
        rows.append("    {" + ", ".join([
            c_string(row.name), str(size), str(off), c_double(row.default), c_double(row.lo),
            c_double(row.hi), str(row_flags(law, row)), str(gt), c_string(row.unit),
            c_string(row.doc)]) + "},")
    lines += [f"static const fop_law_param rows[{len(rows)}] = {{", *rows, "};", ""]
    entries = []
    for role in ROLES:
        entries.append(f"FOP_FUNCTION({fns[role].name()})" if role in fns
                       else "FOP_FUNCTION_NONE")
    order_row = names.index(law.order) if law.order is not None else -1
    lines += ["static const fop_law_desc desc = {",
              f"    {ABI_VERSION}, {n}, {c_string(law.name)}, {c_string(law.title)},",
              f"    {c_string(robot_hash)}, {c_string(digest)}, {c_string(ca.__version__)},",
              f"    {len(rows)}, rows, {law.n_values(n)},",
              f"    {law.channels(n)}, {order_row}, {law_flags(fns, law)},",
              f"    {law.state * n}, {c_double(law.state_init)}, {c_string(law.state_doc)},"
              f" {law.aux * n},",
              "    " + ",\n    ".join(entries), "};", "",
              f"FOPGEN_EXPORT const fop_law_desc *{getter}(void) {{ return &desc; }}", ""]
    return "\n".join(lines)
