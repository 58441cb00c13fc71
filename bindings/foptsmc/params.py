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
from .errors import InvalidInputError, check_create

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
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                                 np.integer)):
                raise InvalidInputError(
                    f"parameter {field.name} must be a real number, got {value!r}")
            object.__setattr__(self, field.name, float(value))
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


PARAMS_FOR = {"foptsmc": FoPtSMCParams, "baseline": BaselineParams}


def predefined_time_bound(params: FoPtSMCParams | None = None, n: int = 3
                          ) -> tuple[float, float]:
    """(T1, T2) of eq. (20) and (28) for n joints: sliding-phase and reaching-phase time
    bounds (the generated C function, ``fop_foptsmc_predefined_time_bound``)."""
    p = params or FoPtSMCParams()
    if not isinstance(p, FoPtSMCParams):
        raise InvalidInputError("predefined_time_bound needs FoPtSMCParams")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidInputError(f"n = {n!r} must be a positive integer (number of joints)")
    t1, t2 = ffi.new("double *"), ffi.new("double *")
    check_create(lib.fop_foptsmc_predefined_time_bound(p.to_c(), int(n), t1, t2))
    return float(t1[0]), float(t2[0])


def gains_for_settling_time(T1: float, T2: float, eta: float = _D.eta, mu: float = _D.mu,
                            n: int = 3, **others) -> FoPtSMCParams:
    """FoPtSMC gains whose predefined-time bounds are (T1, T2): eq. (20) and (28) inverted
    with a1 = a2 and b1 = b2.  ``others`` sets the remaining parameters (a3, alpha, phi...)."""
    for name, value in (("T1", T1), ("T2", T2)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value <= 0:
            raise InvalidInputError(f"{name} = {value!r} must be a positive time (s)")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise InvalidInputError(f"n = {n!r} must be a positive integer (number of joints)")
    # Validate eta and mu through the parameter check before using them.
    FoPtSMCParams(eta=eta, mu=mu)
    a, b = _bounds.gains_for_settling_time(float(T1), float(T2), eta, mu, n)
    return FoPtSMCParams(a1=a, a2=a, b1=b, b2=b, eta=eta, mu=mu, **others)
