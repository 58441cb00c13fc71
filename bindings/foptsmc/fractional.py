"""Fractional derivatives of sampled signals, computed by the C engine.

Riemann-Liouville derivative with lower terminal 0 (paper Definition 1 with b = 0),
discretised by Gruenwald-Letnikov (see ``docs/background.md``):

* ``method="soe"`` (default): full memory at a fixed cost per sample -- an exact window of
  the last ``memory`` samples (default 8) plus a sum of exponentials designed at creation
  for runs up to ``horizon`` seconds (default 3600 s) and kernel accuracy ``tolerance``
  (default 1e-10);
* ``method="gl"``: a ring buffer of ``memory`` taps (default 1000); older samples are
  forgotten.

Orders q in (0, 1) are computed directly; q in (1, 2) as the first difference of order
q - 1 over the same history.
"""
from __future__ import annotations

import math

import numpy as np

from ._ffi import NULL, as_ptr, ffi, lib
from .arrays import integer, positive_dt, real_array, real_scalar, show
from .errors import InvalidInputError, check_create, raise_for_status

METHODS = {"soe": 0, "gl": 1}


#: Options that only one method uses (refused for the other rather than ignored).
_SOE_ONLY = ("horizon", "tolerance")
_OPTIONS = ("method", "memory", "horizon", "tolerance")


def frac_config(method: str = "soe", memory: int | None = None, horizon: float | None = None,
                tolerance: float | None = None):
    """A ``fop_frac_config`` struct; ``None`` selects the engine's default.  ``horizon``
    and ``tolerance`` belong to the SOE design: given with ``method="gl"`` they raise
    :class:`InvalidInputError` instead of being ignored."""
    if not isinstance(method, str) or method not in METHODS:
        raise InvalidInputError(f"method = {show(method)} must be one of "
                                f"{sorted(METHODS)}")
    cfg = ffi.new("fop_frac_config *")
    lib.fop_frac_config_default(cfg)
    cfg.method = METHODS[method]
    if memory is not None:
        if isinstance(memory, (bool, np.bool_)) or not isinstance(memory, (int, np.integer)) \
                or memory < 1:
            raise InvalidInputError(f"memory = {show(memory)} must be a positive integer "
                                    "(taps)")
        if memory > 2**31 - 1:
            raise InvalidInputError(f"memory = {show(memory)} taps is too large")
        cfg.memory = int(memory)
    for name, value in (("horizon", horizon), ("tolerance", tolerance)):
        if value is not None:
            if method != "soe":
                raise InvalidInputError(f"{name} is an option of method 'soe' (the sum of "
                                        f"exponentials), not of method {method!r}")
            value = real_scalar(value, name, finite=False)
            if not math.isfinite(value) or value <= 0:
                raise InvalidInputError(f"{name} = {value!r} must be positive and finite")
            setattr(cfg, name, value)
    return cfg


def frac_config_from(fractional):
    """The ``fractional={...}`` argument of :class:`Controller` and :func:`simulate` as a
    ``fop_frac_config`` (None: the defaults); unknown keys raise InvalidInputError."""
    if fractional is None:
        return frac_config()
    if not isinstance(fractional, dict):
        raise InvalidInputError(f"fractional must be a dict such as {{'method': 'gl', "
                                f"'memory': 1000}}, got {type(fractional).__name__}")
    unknown = [k for k in fractional if k not in _OPTIONS]
    if unknown:
        raise InvalidInputError(f"fractional: unknown option(s) {unknown!r}; options: "
                                f"{', '.join(_OPTIONS)}")
    return frac_config(**fractional)


class FractionalDerivative:
    """D^order of a multichannel signal sampled every ``dt`` seconds.

    ``step(x)`` feeds the next sample (shape ``(channels,)``, or a scalar for one channel)
    and returns D^order of the sequence so far, at that sample.
    """

    def __init__(self, order: float, dt: float, channels: int = 1, method: str = "soe",
                 memory: int | None = None, horizon: float | None = None,
                 tolerance: float | None = None):
        order = real_scalar(order, "order", finite=False)
        if not math.isfinite(order) or not (0 < order < 2) or order == 1.0:
            raise InvalidInputError(
                f"order = {order!r} must lie in (0, 2) and not be an integer")
        integer(channels, "channels", 1, 64)
        self.order = order
        self.dt = positive_dt(dt)
        self.channels = int(channels)
        self.method = method
        self._high = order > 1
        base = order - 1 if self._high else order
        cfg = frac_config(method, memory, horizon, tolerance)
        out = ffi.new("fop_frac **")
        check_create(lib.fop_frac_create(base, self.dt, self.channels, cfg, out))
        self._ptr = ffi.gc(out[0], lib.fop_frac_destroy)
        self._x = np.zeros(self.channels)
        self._y = np.zeros(self.channels)

    @property
    def terms(self) -> int:
        """Exponential terms K of the SOE design (0 for GL)."""
        return lib.fop_frac_terms(self._ptr)

    @property
    def window(self) -> int:
        """Exact-window taps (GL: the memory length)."""
        return lib.fop_frac_window(self._ptr)

    @property
    def past_horizon(self) -> bool:
        """True once the SOE engine has run past the horizon it was designed for (its
        kernel accuracy is no longer guaranteed); always False for GL."""
        return bool(lib.fop_frac_past_horizon(self._ptr))

    @property
    def samples(self) -> int:
        return lib.fop_frac_samples(self._ptr)

    def step(self, x) -> np.ndarray:
        arr = real_array(x, "x")
        if arr.ndim == 0 and self.channels == 1:
            arr = arr.reshape(1)
        if arr.shape != (self.channels,):
            raise InvalidInputError(
                f"x must have shape ({self.channels},), got shape {arr.shape}")
        self._x[:] = arr
        y = as_ptr(self._y)
        status = lib.fop_frac_step(self._ptr, as_ptr(self._x), NULL if self._high else y,
                                   y if self._high else NULL)
        raise_for_status(status, lib.fop_frac_error(self._ptr))
        return self._y.copy()

    def run(self, x) -> np.ndarray:
        """Feed a whole sequence (shape (n,) or (n, channels)) in one call into C and return
        D^order at every sample, shape (n, channels)."""
        arr = real_array(x, "x")
        if arr.ndim == 1 and self.channels == 1:
            arr = arr.reshape(-1, 1)
        if arr.ndim != 2 or arr.shape[1] != self.channels:
            raise InvalidInputError(
                f"x must have shape (n, {self.channels}), got shape {arr.shape}")
        out = np.zeros_like(arr)
        done = ffi.new("long long *")
        y = as_ptr(out)
        status = lib.fop_frac_run(self._ptr, as_ptr(arr), arr.shape[0],
                                  NULL if self._high else y, y if self._high else NULL, done)
        raise_for_status(status, lib.fop_frac_error(self._ptr))
        return out

    def reset(self) -> None:
        lib.fop_frac_reset(self._ptr)
