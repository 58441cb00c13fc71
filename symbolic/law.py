"""The law interface: what a control law declares, and its generated CasADi functions.

A law is one :class:`Law` value (a file in ``symbolic/laws/`` for the built-in ones, any
Python file for a user's, see :func:`load_file`).  It declares

* a **parameter table** (:class:`Param` rows: name, default, valid range with open or
  closed ends, unit, one-line meaning, one value or one per joint, and an optional
  cross-parameter constraint ``greater_than``), which is the runtime parameter vector ``p``
  of its generated functions, row after row (a per-joint row takes n entries);
* its **fractional channels**: ``order`` names the row that is the order alpha of the
  fractional-derivative engine, which then differentiates the law's ``signal`` (n channels);
  ``order=None``: no channels;
* its **state** x (``state`` entries per joint, initial value ``state_init``), whose next
  value x_next the law computes (generated code, so e.g. x + dt xdot is the same double
  operations as a hand-written update);
* ``applied_torque=True``: the first n values of x (and of x_next) are the law's previous
  torque, and the loops overwrite them with the torque actually applied after their torque
  limits (``fop_controller_set_applied_torque``), so that a law that estimates from its
  last torque (time-delay estimation) is told what the actuators did, not what it asked;
* its functions over any :class:`~symbolic.robot.RobotModel`, called with a
  :class:`LawInputs` of CasADi symbols:

  - ``signal(inp) -> u`` (n-vector; only with channels): the engine's input;
  - ``surface(inp) -> (sigma, aux)`` (optional first stage, ``aux``: ``aux`` x n values);
  - ``torque(inp, sigma, aux) -> (tau, sigma, x_next)``: with a surface stage its sigma
    and aux are inputs (and the returned sigma is ignored), else they are zeros.

The generated C functions (:func:`functions`) all take the same inputs, in this order::

    signal   (q, qd, q_des, qd_des, qdd_des, x, p)                         -> u
    surface  (q, qd, q_des, qd_des, qdd_des, d_alpha, d_1alpha, x, p, dt)  -> sigma, aux
    torque   (q, qd, q_des, qd_des, qdd_des, d_alpha, d_1alpha, x, p, dt, sigma, aux)
                                                                            -> tau, sigma, x_next

with d_alpha = D^alpha u and d_1alpha = D^(1+alpha) u from the engine (empty without
channels).  The C controller (``csrc/controller.cpp``) calls them in that order, checks
that tau, sigma and x_next are finite and only then commits the engine's sample and the
state: a failed step changes nothing.
"""
from __future__ import annotations

import dataclasses
import hashlib
import importlib.util
import inspect
import math
import pathlib
from typing import Callable, Optional

import casadi as ca

from .robot import IDENTIFIER_RULE, RobotModel, is_identifier


#: Order of the inputs of the generated law functions (see the module docstring).
SIGNAL_INPUTS = ("q", "qd", "q_des", "qd_des", "qdd_des", "x", "p")
STAGE_INPUTS = ("q", "qd", "q_des", "qd_des", "qdd_des", "d_alpha", "d_1alpha", "x", "p", "dt")
TORQUE_INPUTS = STAGE_INPUTS + ("sigma_in", "aux")


@dataclasses.dataclass(frozen=True)
class Param:
    """One row of a law's parameter table.

    ``lo``/``hi``: the valid range, open ends unless ``lo_closed``/``hi_closed`` (infinite
    ends are always open); ``per_joint``: one value per joint (a scalar is broadcast);
    ``greater_than``: the name of a row this one must exceed, elementwise (e.g. the
    baseline's g1 > g2).
    """

    name: str
    default: float
    lo: float = -math.inf
    hi: float = math.inf
    lo_closed: bool = False
    hi_closed: bool = False
    unit: str = ""
    doc: str = ""
    per_joint: bool = False
    greater_than: Optional[str] = None

    def __post_init__(self):
        if not is_identifier(self.name, 32):
            raise ValueError(f"parameter name {self.name!r} must be a lower-case C identifier: "
                             f"{IDENTIFIER_RULE}, at most 32 characters")
        for what, value in (("default", self.default), ("lo", self.lo), ("hi", self.hi)):
            if not isinstance(value, (int, float)) or isinstance(value, bool) or math.isnan(value):
                raise ValueError(f"parameter {self.name}: {what} = {value!r} must be a number")
        if not self.contains(self.default):
            raise ValueError(f"parameter {self.name}: default {self.default!r} is outside "
                             f"{self.range_text()}")
        for text in (self.unit, self.doc):
            if not isinstance(text, str) or any(not 32 <= ord(ch) < 127 for ch in text):
                raise ValueError(f"parameter {self.name}: unit and doc must be printable ASCII")

    def contains(self, v: float) -> bool:
        """v lies in the row's range (not checking ``greater_than``)."""
        if not math.isfinite(v):
            return False
        above = v >= self.lo if self.lo_closed else v > self.lo
        below = v <= self.hi if self.hi_closed else v < self.hi
        return above and below

    def range_text(self) -> str:
        lo = "[" if self.lo_closed and math.isfinite(self.lo) else "("
        hi = "]" if self.hi_closed and math.isfinite(self.hi) else ")"
        return f"{lo}{self.lo:g}, {self.hi:g}{hi}"

    def size(self, n: int) -> int:
        return n if self.per_joint else 1


@dataclasses.dataclass(frozen=True)
class LawInputs:
    """The symbols a law's functions receive: the robot, the measured and desired state,
    the engine's outputs (empty without channels), the state x, the time step dt and the
    parameters ``k`` by name (a scalar SX, or an n-vector for a per-joint row)."""

    robot: RobotModel
    n: int
    q: ca.SX
    qd: ca.SX
    q_des: ca.SX
    qd_des: ca.SX
    qdd_des: ca.SX
    d_alpha: ca.SX
    d_1alpha: ca.SX
    x: ca.SX
    dt: ca.SX
    k: dict

    @property
    def e(self) -> ca.SX:
        return self.q - self.q_des

    @property
    def edot(self) -> ca.SX:
        return self.qd - self.qd_des


@dataclasses.dataclass(frozen=True)
class Law:
    """A control law (see the module docstring)."""

    name: str
    title: str
    params: tuple
    torque: Callable
    signal: Optional[Callable] = None
    surface: Optional[Callable] = None
    order: Optional[str] = None
    state: int = 0
    state_init: float = 0.0
    state_doc: str = "the law state"
    aux: int = 0
    applied_torque: bool = False
    #: Optional: the same torque stage without the options of the ``plain_when_zero`` rows,
    #: which the controller runs instead of ``torque`` while every value of those rows is 0
    #: (chosen at create and at each accepted parameter change, not per step).  It must give
    #: the torque stage's outputs bit for bit there (tests/test_law_plain.py checks the
    #: built-in laws): it saves the options' branch-free arithmetic when they are off.
    plain_torque: Optional[Callable] = None
    plain_when_zero: tuple = ()
    source: str = ""

    def __post_init__(self):
        if not is_identifier(self.name, 32):
            raise ValueError(f"law name {self.name!r} must be a lower-case C identifier: "
                             f"{IDENTIFIER_RULE}, at most 32 characters")
        names = [p.name for p in self.params]
        if len(set(names)) != len(names):
            raise ValueError(f"law {self.name}: parameter names repeat: {names}")
        for p in self.params:
            if not isinstance(p, Param):
                raise ValueError(f"law {self.name}: params must be Param rows, got {p!r}")
            if p.greater_than is not None and p.greater_than not in names:
                raise ValueError(f"law {self.name}: {p.name} > {p.greater_than}: no such row")
        if (self.order is None) != (self.signal is None):
            raise ValueError(f"law {self.name}: a law with fractional channels names its "
                             "order row and gives a signal; a law without gives neither")
        if self.order is not None:
            row = self.row(self.order)
            if row.per_joint or not (row.lo >= 0 and row.hi <= 1):
                raise ValueError(f"law {self.name}: the order {self.order} must be one value "
                                 "in (0, 1)")
        if self.surface is None and self.aux:
            raise ValueError(f"law {self.name}: aux values need a surface stage")
        for what in ("state", "aux"):
            v = getattr(self, what)
            if not isinstance(v, int) or isinstance(v, bool) or not 0 <= v <= 8:
                raise ValueError(f"law {self.name}: {what} = {v!r} must be an int in [0, 8]")
        if self.applied_torque and self.state < 1:
            raise ValueError(f"law {self.name}: applied_torque needs the previous torque as "
                             "the first n state values (state >= 1)")
        if not math.isfinite(self.state_init):
            raise ValueError(f"law {self.name}: state_init must be finite")
        if (self.plain_torque is None) != (not self.plain_when_zero):
            raise ValueError(f"law {self.name}: plain_torque and plain_when_zero go together "
                             "(the rows whose zeros select the plain torque stage)")
        for name in self.plain_when_zero:
            if name not in names:
                raise ValueError(f"law {self.name}: plain_when_zero names {name!r}: no such row")

    # -- the table -------------------------------------------------------------------------
    def row(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(f"law {self.name} has no parameter {name!r}; it has "
                       f"{', '.join(p.name for p in self.params)}")

    def layout(self, n: int) -> list[tuple[Param, int, int]]:
        """(row, offset, size) of each row in the parameter vector for n joints."""
        out, off = [], 0
        for p in self.params:
            out.append((p, off, p.size(n)))
            off += p.size(n)
        return out

    def n_values(self, n: int) -> int:
        return sum(p.size(n) for p in self.params)

    def defaults(self, n: int) -> list[float]:
        return [float(p.default) for p in self.params for _ in range(p.size(n))]

    def channels(self, n: int) -> int:
        return n if self.order is not None else 0

    def param_symbols(self, n: int) -> tuple[ca.SX, dict]:
        """The parameter vector p and a name -> element (scalar) or slice (per joint)."""
        p = ca.SX.sym("p", self.n_values(n))
        k = {}
        for row, off, size in self.layout(n):
            k[row.name] = p[off] if not row.per_joint else p[off:off + size]
        return p, k

    def content(self) -> str:
        """Text that determines the generated code besides the robot (for cache keys)."""
        return self.source or repr(self)


def _densify(v) -> ca.SX:
    return ca.densify(ca.SX(v))


def functions(law: Law, robot: RobotModel, prefix: str) -> dict[str, ca.Function]:
    """The law's generated functions for ``robot``: ``signal`` (if channels), ``surface``
    (if a first stage) and ``torque``, named ``prefix + law.name + "_" + role``."""
    n = robot.n
    names = ("q", "qd", "q_des", "qd_des", "qdd_des")
    q, qd, q_des, qd_des, qdd_des = (ca.SX.sym(s, n) for s in names)
    nc = law.channels(n)
    da, d1a = ca.SX.sym("d_alpha", nc), ca.SX.sym("d_1alpha", nc)
    x = ca.SX.sym("x", law.state * n)
    dt = ca.SX.sym("dt")
    sigma_in = ca.SX.sym("sigma", n)
    aux_in = ca.SX.sym("aux", law.aux * n)
    p, k = law.param_symbols(n)
    inp = LawInputs(robot, n, q, qd, q_des, qd_des, qdd_des, da, d1a, x, dt, k)
    base = [q, qd, q_des, qd_des, qdd_des]
    stage_args = base + [da, d1a, x, p, dt]
    out: dict[str, ca.Function] = {}

    def make(role, args, arg_names, res, res_names, sizes):
        res = [_densify(v) for v in res]
        for r, name, size in zip(res, res_names, sizes):
            if r.shape != (size, 1):
                raise ValueError(f"law {law.name}: {role} output {name} has shape {r.shape}, "
                                 f"expected ({size}, 1)")
        # Shared subexpressions are evaluated once: the same operations, fewer of them.
        res = ca.cse(res)
        out[role] = ca.Function(f"{prefix}{law.name}_{role}", args, res, list(arg_names),
                                list(res_names))

    if law.signal is not None:
        make("signal", base + [x, p], SIGNAL_INPUTS, [law.signal(inp)], ("u",), (nc,))
    if law.surface is not None:
        sigma, aux = law.surface(inp)
        make("surface", stage_args, STAGE_INPUTS, [sigma, aux], ("sigma", "aux"),
             (n, law.aux * n))
    roles = [("torque", law.torque)]
    if law.plain_torque is not None:
        roles.append(("torque_plain", law.plain_torque))
    for role, torque in roles:
        if law.surface is not None:
            tau, _, x_next = torque(inp, sigma_in, aux_in)
            sigma_out = sigma_in  # not used by the controller (it has the surface's)
        else:
            tau, sigma_out, x_next = torque(inp, ca.DM.zeros(n), ca.DM.zeros(law.aux * n))
        if x_next is None:
            x_next = ca.SX(0, 1)
        make(role, stage_args + [sigma_in, aux_in], TORQUE_INPUTS, [tau, sigma_out, x_next],
             ("tau", "sigma", "x_next"), (n, n, law.state * n))
    return out


def load_file(path) -> Law:
    """A user's law: the Python file at ``path`` must define ``LAW`` (a :class:`Law`).  Its
    source text is the law's content (cache key of its generated code)."""
    path = pathlib.Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"law file {path} does not exist")
    text = path.read_text()
    digest = hashlib.sha256(text.encode()).hexdigest()[:12]
    spec = importlib.util.spec_from_file_location(f"_foptsmc_user_law_{digest}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    law = getattr(module, "LAW", None)
    if not isinstance(law, Law):
        raise ValueError(f"law file {path} must define LAW = symbolic.law.Law(...), "
                         f"got {type(law).__name__}")
    return dataclasses.replace(law, source=text)


def module_source(module) -> str:
    """The source of a built-in law's module (its content for hashing)."""
    return inspect.getsource(module)
