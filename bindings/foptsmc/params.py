"""Controller parameters: the paper's Table 1 plus the values it leaves out.

Defaults come from the C library (``fop_foptsmc_params_default``) and validation is the C
library's (``fop_foptsmc_params_check``), so Python and an embedding C program accept and
reject exactly the same parameter sets.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ._ffi import ffi, lib
from .errors import InvalidInputError, check_create

try:  # installed package
    from .symbolic import foptsmc_law as _law
except ImportError:  # pragma: no cover - source tree
    from symbolic import foptsmc_law as _law


def _c_defaults():
    p = ffi.new("fop_foptsmc_params *")
    lib.fop_foptsmc_params_default(p)
    return p


_D = _c_defaults()


@dataclasses.dataclass(frozen=True)
class FoPtSMCParams:
    """Gains of the sliding surface (eq. 6) and the law (eq. 10).

    a1, a2, a3, b1, b2 > 0 and 0 < eta, mu, alpha < 1 (paper, Section 5);
    phi1, phi2, phi3 >= 0: the bound rho = phi1 + phi2 |x| + phi3 |xd|^2 on
    |M^-1 (v_u + v_d)| (not in the paper; derived in the README);
    e_min >= 0: floor on |e| in the singular term |e|^(-eta/2) (0: the paper's rule,
    the term is 0 at e = 0).
    """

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

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                                 np.integer)):
                raise InvalidInputError(
                    f"parameter {field.name} must be a real number, got {value!r}")
            object.__setattr__(self, field.name, float(value))
        check_create(lib.fop_foptsmc_params_check(self.to_c()))

    def to_c(self):
        """The parameters as a ``fop_foptsmc_params`` struct (cdata)."""
        p = ffi.new("fop_foptsmc_params *")
        for field in dataclasses.fields(self):
            setattr(p, field.name, getattr(self, field.name))
        return p

    def law_vector(self) -> np.ndarray:
        """The runtime parameter vector of the generated law, in the symbolic layout."""
        return np.array([getattr(self, name) for name in _law.PARAM_NAMES])

    def replace(self, **changes) -> "FoPtSMCParams":
        return dataclasses.replace(self, **changes)


def predefined_time_bound(params: FoPtSMCParams | None = None, n: int = 3
                          ) -> tuple[float, float]:
    """(T1, T2) of eq. (20) and (28): sliding-phase and reaching-phase time bounds."""
    p = params or FoPtSMCParams()
    if not isinstance(n, int) or n < 1:
        raise InvalidInputError(f"n = {n!r} must be a positive integer (number of joints)")
    return _law.predefined_time_bound(p.a1, p.a2, p.b1, p.b2, p.eta, p.mu, n)
