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


def real_vector(value, name: str, n: int) -> np.ndarray:
    """``value`` as a float64 array of shape (n,), accepting only real numbers: a numpy
    array of floats or integers, or a sequence of Python / numpy real scalars.  Booleans,
    complex numbers, strings, objects and any other shape (also (n, 1)) raise
    :class:`InvalidInputError`.  Finiteness is not checked (the C step does it)."""
    if isinstance(value, (str, bytes)):
        raise InvalidInputError(f"{name} must be {n} real numbers, got a string {value!r}")
    if isinstance(value, np.ndarray):
        arr = value
    else:
        if isinstance(value, (list, tuple)):
            for x in value:
                if isinstance(x, (bool, np.bool_)):
                    raise InvalidInputError(f"{name} must be {n} real numbers, got a "
                                            f"boolean in {value!r}")
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"{name} must be {n} real numbers, got {value!r}") from exc
    if arr.dtype.kind not in "fiu":
        what = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes",
                "O": "objects"}.get(arr.dtype.kind, f"dtype {arr.dtype}")
        raise InvalidInputError(f"{name} must be {n} real numbers, got {what}: {value!r}")
    if arr.shape != (n,):
        raise InvalidInputError(f"{name} must have shape ({n},), got shape {arr.shape}")
    return np.ascontiguousarray(arr, dtype=np.float64)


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
