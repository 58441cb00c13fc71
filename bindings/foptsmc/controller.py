"""The controller running in C: one ``step`` per sample period ``dt``."""
from __future__ import annotations

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import positive_dt, vec3
from .errors import InvalidInputError, check_create, raise_for_status
from .fractional import frac_config
from .params import PARAMS_FOR

CONTROLLERS = tuple(PARAMS_FOR)
_CREATE = {"foptsmc": lib.fop_controller_create_foptsmc,
           "baseline": lib.fop_controller_create_baseline}


def checked_params(controller: str, params):
    """The parameter object for ``controller`` (defaults if None), type-checked."""
    if controller not in CONTROLLERS:
        raise InvalidInputError(f"controller = {controller!r} must be one of {CONTROLLERS}")
    cls = PARAMS_FOR[controller]
    params = cls() if params is None else params
    if not isinstance(params, cls):
        raise InvalidInputError(f"params must be {cls.__name__} for controller "
                                f"{controller!r}, got {type(params).__name__}")
    return params


def create_c_controller(controller: str, params, dt: float, fractional: dict | None):
    """(cdata fop_controller*, params) for the named controller, owned by the GC."""
    params = checked_params(controller, params)
    cfg = frac_config(**(fractional or {}))
    out = ffi.new("fop_controller **")
    check_create(_CREATE[controller](params.to_c(), dt, cfg, out))
    return ffi.gc(out[0], lib.fop_controller_destroy), params


class Controller:
    """A controller running in C: ``"foptsmc"`` (paper eq. 6 and 10, :class:`FoPtSMCParams`)
    or ``"baseline"`` (the restated comparison controller, :class:`BaselineParams`).
    ``sigma`` holds the last sliding variable (sigma of eq. 6, or s of the baseline).

    ``fractional`` selects the fractional-derivative engine, e.g.
    ``{"method": "gl", "memory": 1000}``; default: full memory (SOE).
    """

    def __init__(self, params=None, dt: float = 1e-4,
                 controller: str = "foptsmc", fractional: dict | None = None):
        self.dt = positive_dt(dt)
        self.name = controller
        self._ptr, self.params = create_c_controller(controller, params, self.dt, fractional)
        self._bufs = [np.zeros(3) for _ in range(5)]
        self._tau = np.zeros(3)
        self.sigma = np.zeros(3)

    def step(self, t: float, q, qd, q_des=None, qd_des=None, qdd_des=None) -> np.ndarray:
        """Torque (N m) for the state (q, qd) at time t; the paper's trajectory supplies any
        desired value not given.  Call once per ``dt``: the fractional memory assumes it."""
        given = (q_des, qd_des, qdd_des)
        if any(v is None for v in given):
            t = float(t)
            if not np.isfinite(t):
                raise InvalidInputError(f"t = {t!r} must be finite")
            traj = [np.empty(3) for _ in range(3)]
            status = lib.fop_paper_trajectory(t, *(as_ptr(v) for v in traj))
            check_create(status)
            given = tuple(traj[i] if v is None else v for i, v in enumerate(given))
        names = ("q", "qd", "q_des", "qd_des", "qdd_des")
        for buf, value, name in zip(self._bufs, (q, qd) + given, names, strict=True):
            buf[:] = vec3(value, name, finite=False)
        status = lib.fop_controller_step(self._ptr, *(as_ptr(b) for b in self._bufs),
                                         as_ptr(self._tau), as_ptr(self.sigma))
        raise_for_status(status, lib.fop_controller_error(self._ptr))
        return self._tau.copy()

    def reset(self) -> None:
        """Forget the fractional memory (a fresh run from t = 0)."""
        lib.fop_controller_reset(self._ptr)

    def __repr__(self) -> str:
        return f"Controller({self.name!r}, dt={self.dt}, params={self.params})"
