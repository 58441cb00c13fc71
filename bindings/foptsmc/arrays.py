"""Input conversion with clear errors for wrong types, shapes and non-finite values.

Only real numbers are accepted: Python ``int`` / ``float``, numpy integer and floating
scalars, and numpy arrays of those dtypes.  Booleans, complex numbers, strings, bytes,
datetimes, objects and anything else raise :class:`InvalidInputError` naming the argument;
nothing is coerced silently.  Python integers too large for a float64 are refused (not an
``OverflowError``).
"""
from __future__ import annotations

import math
import os

import numpy as np

from .errors import InvalidInputError

_REAL_SCALARS = (int, float, np.integer, np.floating)
_KINDS = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes",
          "O": "objects", "M": "datetimes", "m": "timedeltas", "V": "structured values"}

#: Default cap on the memory a run may log or a trajectory may hold (bytes); the
#: environment variable FOPTSMC_MAX_LOG_BYTES overrides it.
DEFAULT_MAX_LOG_BYTES = 8 * 2**30


def show(value, limit: int = 120) -> str:
    """A short repr for error messages: never raises (an int of more than 4300 digits
    cannot be printed), long ones are cut."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        return f"{'-' if value < 0 else ''}<an integer of {value.bit_length()} bits>"
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - any failure of a user's __repr__
        return f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[:limit - 5] + " ...)"


def _is_real_scalar(x) -> bool:
    return isinstance(x, _REAL_SCALARS) and not isinstance(x, (bool, np.bool_))


def _checked_float(x, name: str) -> float:
    """A real scalar as a float; a Python int beyond the float64 range is refused."""
    try:
        return float(x)
    except OverflowError:
        raise InvalidInputError(f"{name} = {show(x)} is too large for a float64") from None


def real_scalar(value, name: str, *, finite: bool = True) -> float:
    """``value`` as a Python float; it must be a real number (not bool / str / complex)
    and, with ``finite``, finite."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        value = value[()]
    if not _is_real_scalar(value):
        raise InvalidInputError(f"{name} must be a real number, got {show(value)}")
    out = _checked_float(value, name)
    if finite and not math.isfinite(out):
        raise InvalidInputError(f"{name} = {out!r} must be finite")
    return out


def integer(value, name: str, lo: int, hi: int) -> int:
    """``value`` as a Python int in [lo, hi] (bool and floats refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InvalidInputError(f"{name} = {show(value)} must be an integer in [{lo}, {hi}]")
    out = int(value)
    if not lo <= out <= hi:
        raise InvalidInputError(f"{name} = {show(out)} must be an integer in [{lo}, {hi}]")
    return out


def real_array(value, name: str) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of any shape, real entries only (see the
    module docstring); shape and finiteness are the caller's."""
    if isinstance(value, (str, bytes)):
        raise InvalidInputError(f"{name} must be real numbers, got a string {show(value)}")
    if isinstance(value, np.ndarray):
        arr = value
    elif _is_real_scalar(value):
        return np.array(_checked_float(value, name))
    elif isinstance(value, (list, tuple)) and all(_is_real_scalar(x) for x in value):
        # Element by element: a Python int beyond float64 is refused, not OverflowError.
        return np.array([_checked_float(x, name) for x in value], dtype=np.float64)
    else:
        if isinstance(value, (list, tuple)):
            for x in value:
                if isinstance(x, (bool, np.bool_)):
                    raise InvalidInputError(f"{name} must be real numbers, got a boolean "
                                            f"in {show(value)}")
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError, OverflowError) as exc:
            raise InvalidInputError(f"{name} must be real numbers, got {show(value)}") from exc
    if arr.dtype.kind not in "fiu":
        what = _KINDS.get(arr.dtype.kind, f"dtype {arr.dtype}")
        raise InvalidInputError(f"{name} must be real numbers, got {what}: {show(value)}")
    with np.errstate(over="ignore"):  # float128 beyond float64 becomes Inf (then refused)
        return np.ascontiguousarray(arr, dtype=np.float64)


def real_vector(value, name: str, n: int, *, finite: bool = False) -> np.ndarray:
    """``value`` as a float64 array of shape (n,), accepting only real numbers: a numpy
    array of floats or integers, or a sequence of Python / numpy real scalars.  Booleans,
    complex numbers, strings, objects and any other shape (also (n, 1)) raise
    :class:`InvalidInputError`.  Finiteness is checked only with ``finite`` (the C step
    checks it itself)."""
    arr = real_array(value, name)
    if arr.shape != (n,):
        raise InvalidInputError(f"{name} must have shape ({n},), got shape {arr.shape}")
    if finite and not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} contains NaN or Inf: {arr.tolist()}")
    return arr


def vector(value, name: str, n: int, *, finite: bool = True) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of shape (n,), real and (by default)
    finite entries."""
    return real_vector(value, name, n, finite=finite)


def vec3(value, name: str, *, finite: bool = True) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of shape (3,)."""
    return vector(value, name, 3, finite=finite)


def positive_dt(dt, name: str = "dt") -> float:
    """A positive, finite real time step (bool and strings refused)."""
    if not _is_real_scalar(dt) and not (isinstance(dt, np.ndarray) and dt.ndim == 0):
        raise InvalidInputError(f"{name} must be a number, got {show(dt)}")
    value = real_scalar(dt, name, finite=False)
    if not math.isfinite(value) or value <= 0:
        raise InvalidInputError(f"{name} = {show(dt)} must be positive and finite")
    return value


def max_log_bytes() -> int:
    """The memory cap for logged runs and sampled trajectories (bytes):
    FOPTSMC_MAX_LOG_BYTES, or 8 GiB."""
    text = os.environ.get("FOPTSMC_MAX_LOG_BYTES")
    if not text:
        return DEFAULT_MAX_LOG_BYTES
    try:
        value = int(float(text))
    except (ValueError, OverflowError):
        raise InvalidInputError(f"FOPTSMC_MAX_LOG_BYTES = {text!r} must be a number of "
                                "bytes") from None
    if value <= 0:
        raise InvalidInputError(f"FOPTSMC_MAX_LOG_BYTES = {text!r} must be positive")
    return value


def human_bytes(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.1f} PiB"  # pragma: no cover


def check_memory(nbytes: float, what: str) -> None:
    """Refuse (InvalidInputError) before allocating more than :func:`max_log_bytes`."""
    cap = max_log_bytes()
    if nbytes > cap:
        raise InvalidInputError(
            f"{what} would need {human_bytes(nbytes)} of memory, more than the cap of "
            f"{human_bytes(cap)} (set FOPTSMC_MAX_LOG_BYTES to raise it)")
