"""PUMA 560 model terms evaluated by the compiled generated code (AKB 1986).

M(q) and C(q, qd) are 3x3 (column-major in C, returned as ordinary numpy matrices),
G(q) is (3,).
"""
from __future__ import annotations

import numpy as np

from ._ffi import as_ptr, lib
from .arrays import real_scalar, vec3
from .errors import check_create


def mass_matrix(q) -> np.ndarray:
    """Inertia matrix M(q), symmetric positive definite (kg m^2)."""
    q = vec3(q, "q")
    out = np.empty(9)
    check_create(lib.fop_model_mass(as_ptr(q), as_ptr(out)))
    return out.reshape(3, 3, order="F")


def coriolis_matrix(q, qd) -> np.ndarray:
    """Coriolis/centripetal matrix C(q, qd) (Christoffel form: Mdot - 2C is skew)."""
    q, qd = vec3(q, "q"), vec3(qd, "qd")
    out = np.empty(9)
    check_create(lib.fop_model_coriolis(as_ptr(q), as_ptr(qd), as_ptr(out)))
    return out.reshape(3, 3, order="F")


def gravity(q) -> np.ndarray:
    """Gravity torque G(q) (N m)."""
    q = vec3(q, "q")
    out = np.empty(3)
    check_create(lib.fop_model_gravity(as_ptr(q), as_ptr(out)))
    return out


def paper_trajectory(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x_d, xdot_d, xddot_d) of the paper's Section 4 at time t."""
    outs = [np.empty(3) for _ in range(3)]
    check_create(lib.fop_paper_trajectory(real_scalar(t, "t"), *(as_ptr(o) for o in outs)))
    return outs[0], outs[1], outs[2]
