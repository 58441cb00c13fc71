"""Typed parameter classes of the built-in laws that have no hand-written C struct, made at
import from the laws' parameter tables (``symbolic/laws/<name>.py``, read from the C law
descriptors: no CasADi, nothing restated here).

:class:`ComputedTorqueParams`, :class:`SuperTwistingParams`, :class:`FoPtSMCTDEParams` and
:class:`FoPtSMCTDEHybridParams` are frozen dataclasses with one field per table row, its
default the table's; their docstrings list each row's unit, valid range and meaning from the
same table.  ``foptsmc`` and ``baseline`` keep their classes of :mod:`foptsmc.params`
(their C structs are the compatible API).

Checks: on construction, the types (a real number; a per-joint row also takes one number per
joint) and, in C against the law's table, every row given as one number (the PUMA 560's
descriptor: a per-joint row's number is broadcast); a per-joint row given as a sequence is
checked when the parameters meet a robot (``Controller``, ``simulate``, :meth:`vector`),
where the number of joints is known -- the same C check, the same messages.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .arrays import _checked_float
from .errors import InvalidInputError

#: The built-in laws with hand-written classes (and C structs) in :mod:`foptsmc.params`.
HAND_WRITTEN = ("foptsmc", "baseline")
#: Class names of the built-in laws' parameter classes made here; a built-in law added
#: later gets one too, named from its law name (``my_law`` -> ``MyLawParams``).
CLASS_NAMES = {
    "computed_torque": "ComputedTorqueParams",
    "super_twisting": "SuperTwistingParams",
    "foptsmc_tde": "FoPtSMCTDEParams",
    "foptsmc_tde_hybrid": "FoPtSMCTDEHybridParams",
}


def _is_real(v) -> bool:
    return not isinstance(v, (bool, np.bool_)) and isinstance(
        v, (int, float, np.integer, np.floating))


class TableParams:
    """Behaviour shared by the classes made from a law table: ``law`` (the built-in
    :class:`foptsmc.Law`), ``values`` (row name -> value), :meth:`vector` for a robot,
    :meth:`replace`, and ``params["row"]`` like :class:`foptsmc.controller.LawParams`."""

    _law_name: str = ""
    _rows: tuple = ()

    def __post_init__(self):
        scalar_only = {}
        for row in self._rows:
            value = getattr(self, row.name)
            if _is_real(value):
                value = _checked_float(value, f"parameter {row.name}")
                scalar_only[row.name] = value
            elif row.per_joint and isinstance(value, (list, tuple, np.ndarray)):
                items = list(np.asarray(value, dtype=object).ravel()) \
                    if isinstance(value, np.ndarray) else list(value)
                if not items or not all(_is_real(v) for v in items):
                    raise InvalidInputError(f"parameter {row.name} must be a real number or "
                                            f"one real number per joint, got {value!r}")
                value = [_checked_float(v, f"parameter {row.name}") for v in items]
            else:
                what = "a real number or one per joint" if row.per_joint else "a real number"
                raise InvalidInputError(f"parameter {row.name} must be {what}, got {value!r}")
            object.__setattr__(self, row.name, value)
        # Every row given as a number: the C check of the law's table, now (per-joint rows
        # given as sequences keep their default here; they are checked with the robot).
        from .robot import Robot
        defaults = {r.name: r.default for r in self._rows}
        self.law.vector(Robot.puma560(), {**defaults, **scalar_only})

    @property
    def law(self):
        from .controller import resolve_law
        return resolve_law(self._law_name)

    @property
    def values(self) -> dict:
        """Row name -> value (a number, or a list with one per joint)."""
        return {r.name: getattr(self, r.name) for r in self._rows}

    def vector(self, robot) -> list[float]:
        """The law's parameter vector for ``robot`` (checked in C against its table)."""
        return self.law.vector(robot, self.values)

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)

    def __getitem__(self, name):
        return self.values[name]


def _field_doc(row) -> str:
    unit = f" ({row.unit})" if row.unit else ""
    joint = ", per joint" if row.per_joint else ""
    order = " (the fractional order: fixed once a controller exists)" if row.order else ""
    above = f", > {row.greater_than}" if row.greater_than else ""
    return (f"    {row.name}{unit}: {row.doc}{order}.  Range {row.range_text()}{above}"
            f"{joint}; default {row.default:g}.")


def make_class(law_name: str, class_name: str, title: str, rows: tuple):
    """A frozen dataclass of the table ``rows`` (see the module docstring)."""
    fields = [(r.name, object, dataclasses.field(default=r.default)) for r in rows]
    doc = "\n".join([f"Parameters of the law ``{law_name}``: {title}.", "",
                     "Fields (from the law's table, ``symbolic/laws/"
                     f"{law_name}.py``):", ""] + [_field_doc(r) for r in rows])
    cls = dataclasses.make_dataclass(class_name, fields, bases=(TableParams,), frozen=True,
                                     namespace={"_law_name": law_name, "_rows": tuple(rows),
                                                "__doc__": doc,
                                                "__module__": __name__})
    return cls


def class_name(law_name: str) -> str:
    """The class name of a built-in law's parameters (:data:`CLASS_NAMES`, or CamelCase)."""
    return CLASS_NAMES.get(law_name) or \
        "".join(part.capitalize() for part in law_name.split("_")) + "Params"


def _build() -> dict:
    from .laws import laws
    table = laws()
    return {name: make_class(name, class_name(name), info["title"], info["params"])
            for name, info in table.items() if name not in HAND_WRITTEN}


#: law name -> its class (made at import from the C descriptors' tables).
CLASSES = _build()
globals().update({cls.__name__: cls for cls in CLASSES.values()})

__all__ = ["CLASSES", "TableParams", "class_name", "make_class", *(c.__name__ for c in CLASSES.values())]
