"""Controller parameters.

Defaults come from the C library (``fop_*_params_default``) and validation is the C
library's (``fop_*_params_check``), so Python and an embedding C program accept and reject
exactly the same parameter sets.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import _layout
from ._ffi import ffi, lib
from .arrays import integer, real_scalar, show
from .errors import FoptsmcError, InvalidInputError, check_create

try:  # installed package; symbolic.bounds is the casadi-free part of foptsmc_law
    from .symbolic import bounds as _bounds
except ImportError:  # pragma: no cover - source tree
    from symbolic import bounds as _bounds


def _c_defaults(c_type: str, fill):
    p = ffi.new(c_type + " *")
    fill(p)
    return p


class _CParams:
    """Shared behaviour: real-number fields, C validation, C struct and law vector."""

    _c_type: str
    _c_check = None
    _law_names: tuple[str, ...]

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, (bool, np.bool_)) or not isinstance(
                    value, (int, float, np.floating, np.integer)):
                raise InvalidInputError(
                    f"parameter {field.name} must be a real number, got {show(value)}")
            # Python ints beyond float64 are refused here; NaN / Inf by the C check.
            value = real_scalar(value, f"parameter {field.name}", finite=False)
            object.__setattr__(self, field.name, value)
        check_create(type(self)._c_check(self.to_c()))

    def to_c(self):
        """The parameters as the C struct (cdata)."""
        p = ffi.new(self._c_type + " *")
        for field in dataclasses.fields(self):
            setattr(p, field.name, getattr(self, field.name))
        return p

    def law_vector(self) -> np.ndarray:
        """The runtime parameter vector of the generated law, in the symbolic layout."""
        return np.array([getattr(self, name) for name in self._law_names])

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)


_D = _c_defaults("fop_foptsmc_params", lib.fop_foptsmc_params_default)
_B = _c_defaults("fop_baseline_params", lib.fop_baseline_params_default)


@dataclasses.dataclass(frozen=True)
class FoPtSMCParams(_CParams):
    """Gains of the sliding surface (eq. 6) and the law (eq. 10); defaults: Table 1.

    a1, a2, a3, b1, b2 > 0 and 0 < eta, mu, alpha < 1 (paper, Section 5);
    phi1, phi2, phi3 >= 0: the bound rho = phi1 + phi2 |x| + phi3 |xd|^2 on
    |M^-1 (v_u + v_d)| (not in the paper; derived in the README);
    e_min >= 0: floor on |e| in the singular term |e|^(-eta/2) (0: the paper's rule,
    the term is 0 at e = 0).

    Boundary layers, beyond the paper (0, the default: the paper's law, bit for bit):
    boundary_layer = phi > 0 replaces sign(sigma) in rho sign(sigma) by sat(sigma / phi);
    error_layer = eps > 0 replaces sign(e), the input of the fractional terms D^alpha and
    D^(1+alpha), by sat(e / eps).  They trade the predefined-time convergence to 0 for
    convergence to a band of the layer's order (the proof needs sign()), against far less
    chattering; measured in the README ("Boundary layers").
    """

    _c_type = "fop_foptsmc_params"
    _c_check = staticmethod(lib.fop_foptsmc_params_check)
    _law_names = _layout.FOPTSMC_PARAM_NAMES

    a1: float = _D.a1
    a2: float = _D.a2
    a3: float = _D.a3
    b1: float = _D.b1
    b2: float = _D.b2
    eta: float = _D.eta
    mu: float = _D.mu
    alpha: float = _D.alpha
    phi1: float = _D.phi1
    phi2: float = _D.phi2
    phi3: float = _D.phi3
    e_min: float = _D.e_min
    boundary_layer: float = _D.boundary_layer
    error_layer: float = _D.error_layer


@dataclasses.dataclass(frozen=True)
class BaselineParams(_CParams):
    """The comparison controller, a restatement of the paper's ref. 31 (see
    ``symbolic/baseline_law.py``; not the original).

    k1, k2, kappa1 > 0; 1 < g2 < 2; g1 > g2; kappa0, rho_a >= 0; 0 < alpha < 1.
    """

    _c_type = "fop_baseline_params"
    _c_check = staticmethod(lib.fop_baseline_params_check)
    _law_names = _layout.BASELINE_PARAM_NAMES

    k1: float = _B.k1
    k2: float = _B.k2
    g1: float = _B.g1
    g2: float = _B.g2
    kappa0: float = _B.kappa0
    kappa1: float = _B.kappa1
    rho_a: float = _B.rho_a
    alpha: float = _B.alpha


#: Built-in law -> its typed parameter class: the two with C structs here, the others made
#: from their law tables at import (:mod:`foptsmc.law_params`).
PARAMS_FOR = {"foptsmc": FoPtSMCParams, "baseline": BaselineParams}
from .law_params import CLASSES as _TABLE_CLASSES  # noqa: E402  (needs nothing from here)
PARAMS_FOR.update(_TABLE_CLASSES)


def predefined_time_bound(params: FoPtSMCParams | None = None, n: int = 3
                          ) -> tuple[float, float]:
    """(T1, T2) of eq. (20) and (28) for n joints: sliding-phase and reaching-phase time
    bounds (the generated C function, ``fop_foptsmc_predefined_time_bound``)."""
    # None is "the defaults"; any other falsy value (0, "", []) is a wrong argument.
    p = FoPtSMCParams() if params is None else params
    if not isinstance(p, FoPtSMCParams):
        raise InvalidInputError(f"predefined_time_bound needs FoPtSMCParams or None, got "
                                f"{type(p).__name__}")
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidInputError(f"n = {show(n)} must be a positive integer "
                                "(number of joints)")
    n = integer(n, "n", 1, 2**31 - 1)
    t1, t2 = ffi.new("double *"), ffi.new("double *")
    check_create(lib.fop_foptsmc_predefined_time_bound(p.to_c(), int(n), t1, t2))
    return float(t1[0]), float(t2[0])


def gains_for_settling_time(T1: float, T2: float, eta: float = _D.eta, mu: float = _D.mu,
                            n: int = 3, **others) -> FoPtSMCParams:
    """FoPtSMC gains whose predefined-time bounds are (T1, T2): eq. (20) and (28) inverted
    with a1 = a2 and b1 = b2.  ``others`` sets the remaining parameters (a3, alpha, phi...)."""
    times = []
    for name, value in (("T1", T1), ("T2", T2)):
        ok = not isinstance(value, (bool, np.bool_)) and isinstance(
            value, (int, float, np.integer, np.floating))
        value = real_scalar(value, name, finite=False) if ok else None
        if value is None or not math.isfinite(value) or value <= 0:
            shown = show(T1 if name == "T1" else T2)
            raise InvalidInputError(f"{name} = {shown} must be a positive time (s)")
        times.append(value)
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidInputError(f"n = {show(n)} must be a positive integer "
                                "(number of joints)")
    n = integer(n, "n", 1, 2**31 - 1)
    fixed = {"a1", "a2", "b1", "b2", "eta", "mu"}
    names = {f.name for f in dataclasses.fields(FoPtSMCParams)}
    for key in others:
        if key in fixed:
            raise InvalidInputError(f"{key} is set by gains_for_settling_time (from T1, T2, "
                                    "eta and mu); it cannot be passed")
        if key not in names:
            raise InvalidInputError(f"unknown parameter {key!r}; FoPtSMCParams has "
                                    f"{', '.join(sorted(names - fixed))}")
    # Validate eta and mu through the parameter check before using them.
    checked = FoPtSMCParams(eta=eta, mu=mu)
    try:
        a, b = _bounds.gains_for_settling_time(times[0], times[1], checked.eta, checked.mu, n)
        a, b = float(a), float(b)
    except (ZeroDivisionError, OverflowError, ValueError):
        a = b = math.inf
    if not (math.isfinite(a) and math.isfinite(b) and a > 0 and b > 0):
        raise InvalidInputError(
            f"T1 = {show(T1)}, T2 = {show(T2)}: the gains for these settling times are not "
            f"finite positive numbers (a = {a!r}, b = {b!r}); choose times nearer to 1 s")
    p = FoPtSMCParams(a1=a, a2=a, b1=b, b2=b, eta=eta, mu=mu, **others)
    # Extreme times give gains the bound's own check refuses (found by fuzzing, issue 21):
    # the design is only returned if its bound can be evaluated, finite and positive.
    try:
        bounds = predefined_time_bound(p, n)
    except FoptsmcError as exc:  # InvalidInputError, or a bound not representable
        bounds, why = None, str(exc)
    else:
        why = f"bounds {bounds!r}"
    if bounds is None or not all(math.isfinite(v) and v > 0 for v in bounds):
        raise InvalidInputError(
            f"T1 = {show(T1)}, T2 = {show(T2)}: the gains for these settling times "
            f"(a = {a!r}, b = {b!r}) give no usable predefined-time bound ({why}); choose "
            "times nearer to 1 s")
    return p
