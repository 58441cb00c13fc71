"""Control laws: the built-in ones (``symbolic/laws/``) and a user's own (:meth:`Law.from_file`).

A law reaches C as a law descriptor generated for one robot (``fop_law_desc``): the built-in
laws of the built-in robots (PUMA 560, UR5, Panda) are in the library (``fop_law_builtin_for``);
for another robot the law is generated and compiled once
into the per-user cache (:func:`foptsmc.robot_build.law_library_for`, :mod:`foptsmc.cache`:
keyed by the generated C sources, verified before ``dlopen``), the same way as a URDF robot.
A law file (:meth:`Law.from_file`) is Python code and is executed when it is loaded: load
only files you would run.  :func:`laws` lists the built-in laws with their parameter tables (read from the C
descriptors, no CasADi needed).
"""
from __future__ import annotations

import dataclasses
import math
import pathlib


from . import robot_build
from ._ffi import ffi, lib
from .errors import InvalidInputError, check_create


@dataclasses.dataclass(frozen=True)
class ParamRow:
    """One row of a law's parameter table (see ``symbolic/law.py``, :class:`Param`)."""

    name: str
    size: int
    offset: int
    default: float
    lower: float
    upper: float
    lower_closed: bool
    upper_closed: bool
    per_joint: bool
    order: bool
    greater_than: str | None
    unit: str
    doc: str

    def range_text(self) -> str:
        lo = "[" if self.lower_closed else "("
        hi = "]" if self.upper_closed else ")"
        return f"{lo}{self.lower:g}, {self.upper:g}{hi}"


def table_of(desc) -> tuple[ParamRow, ...]:
    """The parameter table of a C law descriptor."""
    rows = []
    names = [ffi.string(desc.rows[j].name).decode() for j in range(desc.n_rows)]
    for j in range(desc.n_rows):
        r = desc.rows[j]
        rows.append(ParamRow(
            name=names[j], size=int(r.size), offset=int(r.offset),
            default=float(r.default_value), lower=float(r.lower), upper=float(r.upper),
            lower_closed=bool(r.flags & lib.FOP_PARAM_LO_CLOSED),
            upper_closed=bool(r.flags & lib.FOP_PARAM_HI_CLOSED),
            per_joint=bool(r.flags & lib.FOP_PARAM_PER_JOINT),
            order=bool(r.flags & lib.FOP_PARAM_ORDER),
            greater_than=names[r.greater_than] if r.greater_than >= 0 else None,
            unit=ffi.string(r.unit).decode(), doc=ffi.string(r.doc).decode()))
    return tuple(rows)


def _builtin_names() -> tuple[str, ...]:
    return tuple(ffi.string(lib.fop_law_builtin_at(i).name).decode()
                 for i in range(lib.fop_law_builtin_count()))


def laws() -> dict[str, dict]:
    """The built-in laws: ``{name: {"title", "channels", "state", "params": (ParamRow,
    ...)}}`` (tables of the PUMA 560's descriptors; per-joint rows have size 3 there)."""
    out = {}
    for i in range(lib.fop_law_builtin_count()):
        d = lib.fop_law_builtin_at(i)
        name = ffi.string(d.name).decode()
        out[name] = {"title": ffi.string(d.title).decode(), "channels": int(d.channels),
                     "state": int(d.n_state), "params": table_of(d)}
    return out


class Law:
    """A control law by name (built in) or from a user's file (:meth:`from_file`).

    ``descriptor(robot)`` gives its C descriptor for a :class:`Robot` (compiled and cached
    on first use for robots other than the built-in PUMA 560, UR5 and Panda)."""

    def __init__(self, name: str, spec=None):
        if spec is None and name not in _builtin_names():
            raise InvalidInputError(f"unknown law {name!r}; built in: "
                                    f"{', '.join(_builtin_names())} (or Law.from_file)")
        self.name = name
        self._spec = spec        # the symbolic Law (user laws); built-in ones load on demand
        self._descs = {}         # robot key -> (desc, keepalive)

    @classmethod
    def builtin(cls, name: str) -> "Law":
        return cls(name)

    @classmethod
    def from_file(cls, path) -> "Law":
        """A user's law: a Python file defining ``LAW = symbolic.law.Law(...)`` (see
        ``docs/contributing-laws.md`` and ``examples/pd_gravity_law.py``).

        The file is Python code and is executed (``docs/security.md``): load only files you
        would run.  Whatever the file raises (a missing file, a path the system refuses, a
        name outside the identifier rule, an error in its code) is an
        :class:`~foptsmc.InvalidInputError` naming the file."""
        law_mod = _symbolic("law")
        if not isinstance(path, (str, pathlib.Path)):
            raise InvalidInputError(f"law file must be a path, got {type(path).__name__}")
        try:
            spec = law_mod.load_file(pathlib.Path(path))
        except (FileNotFoundError, ValueError) as exc:
            raise InvalidInputError(str(exc)) from None
        except OSError as exc:
            raise InvalidInputError(f"law file {str(path)[:200]!r} cannot be read: "
                                    f"{exc.strerror or exc}") from None
        except Exception as exc:  # the file's own code failed
            raise InvalidInputError(f"law file {str(path)[:200]!r} failed to load: "
                                    f"{type(exc).__name__}: {exc}") from exc
        if spec.name in _builtin_names():
            raise InvalidInputError(f"law name {spec.name!r} is a built-in law's; choose another")
        return cls(spec.name, spec)

    @property
    def is_builtin(self) -> bool:
        return self._spec is None

    @property
    def spec(self):
        """The symbolic :class:`~symbolic.law.Law` (loads CasADi)."""
        if self._spec is None:
            return _symbolic("laws").get(self.name)
        return self._spec

    def descriptor(self, robot):
        """``const fop_law_desc *`` of this law for ``robot``."""
        if robot.key in self._descs:
            return self._descs[robot.key][0]
        desc, keep = None, ()
        if self.is_builtin:  # in the library for the PUMA 560, the UR5 and the Panda
            d = lib.fop_law_builtin_for(robot._ptr, self.name.encode())
            if d != ffi.NULL:
                desc = d
        if desc is None:
            desc, keep = self._compiled(robot)
        self._descs[robot.key] = (desc, keep)
        return desc

    def _compiled(self, robot):
        # Every law of a generated robot, foptsmc included, is its own cached package
        # (the robot's library is the arm only), keyed by its generated C sources (which
        # record the robot's content hash), verified before dlopen (foptsmc.cache).
        return robot_build.law_load(self.spec, robot.model, robot.content_hash)

    def table(self, robot=None) -> tuple[ParamRow, ...]:
        """The parameter table (for ``robot``, default the PUMA 560 for built-in laws)."""
        from .robot import resolve
        return table_of(self.descriptor(resolve(robot)))

    def vector(self, robot, params: dict | None) -> list[float]:
        """The parameter vector for ``robot`` from a ``{name: value or values}`` mapping
        (rows not given: their defaults; a scalar is broadcast to a per-joint row).  Checked
        by C against the table."""
        desc = self.descriptor(robot)
        rows = table_of(desc)
        values = [0.0] * int(desc.n_values)
        given = dict(params or {})
        known = {r.name for r in rows}
        for key in given:
            if key not in known:
                raise InvalidInputError(f"law {self.name} has no parameter {key!r}; it has "
                                        f"{', '.join(r.name for r in rows)}")
        for r in rows:
            value = given.get(r.name, r.default)
            items = _values(value, r)
            values[r.offset:r.offset + r.size] = items
        buf = ffi.new("double[]", values)
        check_create(lib.fop_law_params_check(desc, buf, len(values)))
        return values

    def __repr__(self) -> str:
        return f"Law({self.name!r}{'' if self.is_builtin else ', user'})"


def _values(value, row: ParamRow) -> list[float]:
    import numpy as np
    if isinstance(value, (bool, np.bool_, str, bytes)):
        raise InvalidInputError(f"parameter {row.name} must be a real number, got {value!r}")
    arr = np.asarray(value, dtype=object)
    if arr.ndim == 0:
        items = [value] * row.size
    elif arr.ndim == 1 and len(arr) in (1, row.size):
        items = list(value) * (row.size if len(arr) == 1 else 1)
    else:
        raise InvalidInputError(f"parameter {row.name} takes 1 or {row.size} values, got "
                                f"shape {arr.shape}")
    out = []
    for v in items:
        if isinstance(v, (bool, np.bool_)) or not isinstance(
                v, (int, float, np.integer, np.floating)):
            raise InvalidInputError(f"parameter {row.name} must be a real number, got {v!r}")
        try:
            out.append(float(v))
        except OverflowError:
            raise InvalidInputError(f"parameter {row.name} = {v!r} is too large") from None
    return out


def resolve(law) -> Law:
    """``law`` as a :class:`Law`: a str is a built-in name."""
    if isinstance(law, Law):
        return law
    if isinstance(law, str):
        return Law.builtin(law)
    raise InvalidInputError(f"law must be a foptsmc.Law or a built-in name, got "
                            f"{type(law).__name__}")


def _symbolic(name: str):
    import importlib
    try:
        return importlib.import_module(f"{__package__}.symbolic.{name}")
    except ImportError:  # pragma: no cover - source tree
        return importlib.import_module(f"symbolic.{name}")


__all__ = ["Law", "ParamRow", "laws", "resolve", "math"]
