"""Input conversion with clear errors for wrong shapes and non-finite values."""
from __future__ import annotations

import numpy as np

from .errors import InvalidInputError


def vector(value, name: str, n: int, *, finite: bool = True) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of shape (n,)."""
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be {n} numbers, got {value!r}") from exc
    if arr.shape != (n,):
        raise InvalidInputError(f"{name} must have shape ({n},), got shape {arr.shape}")
    if finite and not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} contains NaN or Inf: {arr.tolist()}")
    return arr


def vec3(value, name: str, *, finite: bool = True) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of shape (3,)."""
    return vector(value, name, 3, finite=finite)


def positive_dt(dt) -> float:
    try:
        value = float(dt)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"dt must be a number, got {dt!r}") from exc
    if not np.isfinite(value) or value <= 0:
        raise InvalidInputError(f"dt = {dt!r} must be positive and finite")
    return value
