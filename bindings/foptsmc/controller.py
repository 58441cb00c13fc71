"""The controller running in C: one ``step`` per sample period ``dt``."""
from __future__ import annotations

import numpy as np

from ._ffi import as_ptr, ffi, lib
from .arrays import positive_dt, vector
from .errors import InvalidInputError, check_create, raise_for_status
from .fractional import frac_config
from .params import PARAMS_FOR
from .robot import resolve as resolve_robot

CONTROLLERS = tuple(PARAMS_FOR)
_CREATE = {"foptsmc": lib.fop_controller_create_foptsmc_for,
           "baseline": lib.fop_controller_create_baseline_for}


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


def create_c_controller(controller: str, params, dt: float, fractional: dict | None,
                        robot=None):
    """(cdata fop_controller*, params) for the named controller and robot (a
    :class:`Robot`), owned by the GC."""
    params = checked_params(controller, params)
    robot = resolve_robot(robot)
    cfg = frac_config(**(fractional or {}))
    out = ffi.new("fop_controller **")
    check_create(_CREATE[controller](robot._ptr, params.to_c(), dt, cfg, out))
    return ffi.gc(out[0], lib.fop_controller_destroy), params


class Controller:
    """A controller running in C: ``"foptsmc"`` (paper eq. 6 and 10, :class:`FoPtSMCParams`)
    or ``"baseline"`` (the restated comparison controller, :class:`BaselineParams`).
    ``sigma`` holds the last sliding variable (sigma of eq. 6, or s of the baseline).

    ``fractional`` selects the fractional-derivative engine, e.g.
    ``{"method": "gl", "memory": 1000}``; default: full memory (SOE).  ``robot``: a
    :class:`Robot` (default: the PUMA 560); ``trajectory``: the :class:`Trajectory` that
    supplies desired values not passed to :meth:`step` (default: the robot's,
    :meth:`Robot.default_trajectory`).
    """

    def __init__(self, params=None, dt: float = 1e-4,
                 controller: str = "foptsmc", fractional: dict | None = None,
                 robot=None, trajectory=None):
        self.dt = positive_dt(dt)
        self.name = controller
        self.robot = resolve_robot(robot)
        n = self.robot.n
        self._ptr, self.params = create_c_controller(controller, params, self.dt, fractional,
                                                     self.robot)
        self.trajectory = trajectory
        if trajectory is not None and trajectory.n != n:
            raise InvalidInputError(f"the trajectory has {trajectory.n} joints, the robot "
                                    f"{self.robot.name} {n}")
        self._bufs = [np.zeros(n) for _ in range(5)]
        self._tau = np.zeros(n)
        self.sigma = np.zeros(n)

    def step(self, t: float, q, qd, q_des=None, qd_des=None, qdd_des=None) -> np.ndarray:
        """Torque (N m) for the state (q, qd) at time t; the controller's trajectory
        supplies any desired value not given.  Call once per ``dt``: the fractional memory
        assumes it."""
        given = (q_des, qd_des, qdd_des)
        n = self.robot.n
        if any(v is None for v in given):
            if self.trajectory is None:
                self.trajectory = self.robot.default_trajectory()
            traj = self.trajectory.evaluate(t)
            given = tuple(traj[i] if v is None else v for i, v in enumerate(given))
        names = ("q", "qd", "q_des", "qd_des", "qdd_des")
        for buf, value, name in zip(self._bufs, (q, qd) + given, names, strict=True):
            buf[:] = vector(value, name, n, finite=False)
        status = lib.fop_controller_step(self._ptr, *(as_ptr(b) for b in self._bufs),
                                         as_ptr(self._tau), as_ptr(self.sigma))
        raise_for_status(status, lib.fop_controller_error(self._ptr))
        return self._tau.copy()

    def reset(self) -> None:
        """Forget the fractional memory (a fresh run from t = 0)."""
        lib.fop_controller_reset(self._ptr)

    def __repr__(self) -> str:
        return (f"Controller({self.name!r}, robot={self.robot.name!r}, dt={self.dt}, "
                f"params={self.params})")
