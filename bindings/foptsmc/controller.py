"""The controller running in C: one ``step`` per sample period ``dt``."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._ffi import ffi, lib
from .arrays import positive_dt, real_scalar, real_vector, show, vector
from . import friction
from .errors import InvalidInputError, check_create, raise_for_status
from .fractional import frac_config_from
from .laws import Law, laws as laws_table
from .law_params import TableParams
from .params import PARAMS_FOR
from .robot import resolve as resolve_robot
from .trajectory import Trajectory

_NAMES = ("q", "qd", "q_des", "qd_des", "qdd_des")
_NDARRAY = np.ndarray
_F64 = np.dtype(np.float64)
_SEQUENCES = (list, tuple)
_SCALARS = (float, int)  # exact types: bool (a subclass of int) is not one of them
_ISFINITE = math.isfinite
_STEP = lib.fop_controller_step
_BUILTIN_LAWS: dict[str, Law] = {}
_STEP_TRAJ = lib.fop_controller_step_traj


def controllers() -> tuple[str, ...]:
    """The built-in laws' names (the C library's, in registry order)."""
    return tuple(laws_table())


CONTROLLERS = controllers()


class LawParams:
    """Parameters of a law without a typed class (e.g. ``computed_torque``): ``values`` maps
    row names to a number or one number per joint; rows not given take the table's default.
    Checked against the law's table (in C) when a controller is made or changed."""

    def __init__(self, law: Law, values: dict | None = None):
        self.law = law
        self.values = dict(values or {})
        rows = {r.name for r in law.table()} if law.is_builtin else None
        if rows is not None:
            for key in self.values:
                if key not in rows:
                    raise InvalidInputError(f"law {law.name} has no parameter {key!r}; it has "
                                            f"{', '.join(sorted(rows))}")

    def vector(self, robot) -> list[float]:
        return self.law.vector(robot, self.values)

    def replace(self, **changes) -> "LawParams":
        return LawParams(self.law, {**self.values, **changes})

    def __getitem__(self, name):
        return self.values[name]

    def __repr__(self) -> str:
        return f"LawParams({self.law.name!r}, {self.values!r})"


def resolve_law(controller) -> Law:
    """A built-in law by name (one Law object per name, kept for the program's life: it
    holds the compiled descriptors), or a :class:`Law`."""
    if isinstance(controller, Law):
        return controller
    if not isinstance(controller, str) or controller not in CONTROLLERS:
        raise InvalidInputError(f"controller = {show(controller)} must be one of "
                                f"{CONTROLLERS} (or a foptsmc.Law)")
    if controller not in _BUILTIN_LAWS:
        _BUILTIN_LAWS[controller] = Law.builtin(controller)
    return _BUILTIN_LAWS[controller]


def checked_params(controller, params):
    """The parameter object for ``controller`` (defaults if None; a dict is converted),
    type-checked: the built-in law's typed class (:data:`foptsmc.params.PARAMS_FOR`),
    :class:`LawParams` for a user's law."""
    law = resolve_law(controller)
    cls = PARAMS_FOR.get(law.name) if law.is_builtin else None
    if cls is not None:
        if params is None:
            return cls()
        if isinstance(params, dict):
            names = {f.name for f in dataclasses.fields(cls)}
            for key in params:
                if key not in names:
                    raise InvalidInputError(f"law {law.name} has no parameter {key!r}; it has "
                                            f"{', '.join(sorted(names))}")
            return cls(**params)
        if not isinstance(params, cls):
            raise InvalidInputError(f"params must be {cls.__name__} for controller "
                                    f"{law.name!r}, got {type(params).__name__}")
        return params
    if params is None or isinstance(params, dict):
        return LawParams(law, params)
    if isinstance(params, LawParams) and params.law.name == law.name:
        return params
    raise InvalidInputError(f"params for law {law.name!r} must be a dict of its parameters, "
                            f"got {type(params).__name__}")


def param_vector(params, robot) -> list[float]:
    """The law's parameter vector of a parameter object for ``robot``; for a TDE law given
    no M_bar (``m_bar`` and ``m_bar_scale`` 0), with the per-joint default of
    :func:`foptsmc.mbar.default_mbar` in its ``m_bar`` row."""
    return param_vector_and_mbar(params, robot)[0]


def param_vector_and_mbar(params, robot):
    """(vector, :class:`foptsmc.mbar.MbarDefault` or None): :func:`param_vector` and the
    default M_bar it filled in, if any."""
    if isinstance(params, (LawParams, TableParams)):
        from . import mbar
        return mbar.fill_default(params.law, params.vector(robot), robot)
    return [float(v) for v in params.law_vector()], None


def create_c_controller(controller, params, dt: float, fractional: dict | None,
                        robot=None):
    """(cdata fop_controller*, params) for the law ``controller`` (a built-in name or a
    :class:`Law`) and robot (a :class:`Robot`), owned by the GC."""
    law = resolve_law(controller)
    params = checked_params(law, params)
    robot = resolve_robot(robot)
    friction.check(robot, dt)
    cfg = frac_config_from(fractional)
    desc = law.descriptor(robot)
    vec = param_vector(params, robot)
    out = ffi.new("fop_controller **")
    check_create(lib.fop_controller_create(robot._ptr, desc, ffi.new("double[]", vec),
                                           len(vec), dt, cfg, out))
    # The destructor holds the Law (and so its compiled descriptor) while the controller lives.
    return ffi.gc(out[0], lambda p, _law=law: lib.fop_controller_destroy(p)), params


def default_mbar_used(params, robot):
    """The :class:`foptsmc.mbar.MbarDefault` that a controller of ``params`` (a checked
    parameter object) on ``robot`` uses, or None (no TDE law, or M_bar given)."""
    return param_vector_and_mbar(params, robot)[1]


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
                 robot=None, trajectory=None, law=None):
        self.dt = positive_dt(dt)
        if law is not None:
            controller = law
        self.law = resolve_law(controller)
        self.name = self.law.name
        self.robot = resolve_robot(robot)
        n = self.robot.n
        self._ptr, self.params = create_c_controller(self.law, params, self.dt, fractional,
                                                     self.robot)
        #: The default M_bar of a TDE law given none (foptsmc.mbar.MbarDefault), else None.
        self.m_bar_default = default_mbar_used(self.params, self.robot)
        if trajectory is not None and not isinstance(trajectory, Trajectory):
            raise InvalidInputError(f"trajectory must be a foptsmc.Trajectory, got "
                                    f"{type(trajectory).__name__}")
        self.trajectory = trajectory
        if trajectory is not None and trajectory.n != n:
            raise InvalidInputError(f"the trajectory has {trajectory.n} joints, the robot "
                                    f"{self.robot.name} {n}")
        # The C step's buffers, allocated once; their double* are cast once and kept (the
        # arrays live as long as the controller).  Inputs are copied in after a type and
        # shape check; finiteness is checked by C, which then leaves the state unchanged.
        self._shape = (n,)
        self._bufs = tuple(np.zeros(n) for _ in range(5))
        self._tau = np.zeros(n)
        self.sigma = np.zeros(n)
        self._args = (self._ptr, *(ffi.from_buffer("double[]", b) for b in
                                   (*self._bufs, self._tau, self.sigma)))
        # The own-trajectory step (fop_controller_step_traj): the trajectory's cdata pointer
        # is bound on first use and again whenever self.trajectory is replaced.
        self._traj_bound = None
        self._traj_args = None

    def step(self, t: float, q, qd, q_des=None, qd_des=None, qdd_des=None) -> np.ndarray:
        """Torque (N m) for the state (q, qd) at time t; the controller's trajectory
        supplies any desired value not given.  Call once per ``dt``: the fractional memory
        assumes it.

        Each of q, qd, q_des, qd_des, qdd_des must have shape (n,) and real entries (a numpy
        array of floats or integers, or a list / tuple of numbers); anything else -- another
        shape such as (n, 1), booleans, complex numbers, strings -- raises
        :class:`InvalidInputError`, as does NaN or Inf (checked in C).  ``t`` must be a
        finite real number even when all desired values are given."""
        if type(t) is not float or not _ISFINITE(t):
            t = real_scalar(t, "t")
        if q_des is None and qd_des is None and qdd_des is None:
            return self._step_own_trajectory(t, q, qd)
        if q_des is None or qd_des is None or qdd_des is None:
            q_des, qd_des, qdd_des = self._desired(t, q_des, qd_des, qdd_des)
        shape = self._shape
        for buf, value, name in zip(self._bufs, (q, qd, q_des, qd_des, qdd_des), _NAMES):
            # Fast path: a float64 numpy array of shape (n,); anything else is checked fully.
            if type(value) is _NDARRAY and value.dtype is _F64 and value.shape == shape:
                buf[...] = value
            else:
                self._put_checked(buf, value, name)
        status = _STEP(*self._args)
        if status:
            self._raise_step_error(status)
        return self._tau.copy()

    def _step_own_trajectory(self, t: float, q, qd) -> np.ndarray:
        """One C call: the trajectory is evaluated inside fop_controller_step_traj."""
        if self.trajectory is not self._traj_bound or self._traj_bound is None:
            self._bind_trajectory()
        shape, bufs = self._shape, self._bufs
        # Fast path as in step(): float64 arrays of shape (n,) are copied in directly.
        if type(q) is _NDARRAY and q.dtype is _F64 and q.shape == shape:
            bufs[0][...] = q
        else:
            self._put_checked(bufs[0], q, "q")
        if type(qd) is _NDARRAY and qd.dtype is _F64 and qd.shape == shape:
            bufs[1][...] = qd
        else:
            self._put_checked(bufs[1], qd, "qd")
        ptr, traj, qp, qdp, taup, sigmap = self._traj_args
        status = _STEP_TRAJ(ptr, traj, t, qp, qdp, taup, sigmap)
        if status:
            self._raise_step_error(status, names=2)
        return self._tau.copy()

    def _bind_trajectory(self) -> None:
        """Check the controller's trajectory and keep its C pointer for the step."""
        traj = self.trajectory
        if traj is None:
            traj = self.trajectory = self.robot.default_trajectory()
        if not isinstance(traj, Trajectory) or traj.n != self.robot.n:
            raise InvalidInputError("the controller's trajectory must be a "
                                    f"foptsmc.Trajectory of {self.robot.n} joints")
        a = self._args
        self._traj_args = (a[0], traj._ptr, a[1], a[2], a[6], a[7])
        self._traj_bound = traj

    def _desired(self, t, q_des, qd_des, qdd_des):
        if self.trajectory is None:
            self.trajectory = self.robot.default_trajectory()
        traj = self.trajectory.evaluate(t)
        given = (q_des, qd_des, qdd_des)
        return tuple(traj[i] if v is None else v for i, v in enumerate(given))

    def _put_checked(self, buf, value, name: str) -> None:
        """Copy ``value`` into ``buf`` with complete checks (the slower path)."""
        if type(value) in _SEQUENCES and len(value) == buf.size \
                and all(type(x) in _SCALARS for x in value):
            try:
                buf[...] = value  # Python floats and ints
                return
            except OverflowError:  # an int beyond float64: real_vector names it
                pass
        buf[...] = real_vector(value, name, buf.size)

    def _raise_step_error(self, status, names: int = 5) -> None:
        message = ffi.string(lib.fop_controller_error(self._ptr)).decode()
        if status == lib.FOP_ERR_NONFINITE:
            # Name the first input that is not finite, as the Python checks used to.
            for name, buf in zip(_NAMES[:names], self._bufs[:names]):
                if not np.all(np.isfinite(buf)):
                    raise InvalidInputError(f"{name} contains NaN or Inf: {buf.tolist()}",
                                            status)
        raise_for_status(status, message)

    def reset(self) -> None:
        """Forget the fractional memory and the law state (a fresh run from t = 0)."""
        lib.fop_controller_reset(self._ptr)

    def set_params(self, params=None, **values) -> None:
        """Change parameters between steps (``params``: a dict or a parameter object, and/or
        keyword values), without re-creating the controller: all changes are checked
        together against the law's table (in C) and applied at once, or none is (a refused
        change raises and leaves the controller as it was).  The fractional memory and the
        law state are kept; the fractional order cannot change."""
        if params is not None and not isinstance(params, dict):
            new = checked_params(self.law, params)
            if values:
                new = new.replace(**values)
        else:
            changes = dict(params or {}, **values)
            if isinstance(self.params, LawParams):
                new = self.params.replace(**changes)
            else:  # a typed class: unknown names are refused by checked_params
                new = checked_params(self.law, {**dataclasses.asdict(self.params), **changes})
        vec, default = param_vector_and_mbar(new, self.robot)
        check_create(lib.fop_controller_set_params(self._ptr, ffi.new("double[]", vec),
                                                   len(vec)))
        self.params = new
        self.m_bar_default = default

    @property
    def state(self) -> np.ndarray:
        """The law state (e.g. the baseline's adaptive gain khat); empty if none."""
        n = int(self.law.descriptor(self.robot).n_state)
        out = np.zeros(n)
        if n:
            check_create(lib.fop_controller_state(self._ptr, ffi.from_buffer("double[]", out), n))
        return out

    def set_applied_torque(self, tau) -> None:
        """Tell the controller the torque the actuators applied for its last step (e.g.
        its command after your torque limits).  Laws that estimate from their last torque
        (``foptsmc_tde``, ``foptsmc_tde_hybrid``) keep it in their state; other laws ignore
        it.  NaN or Inf raises :class:`InvalidInputError` and changes nothing."""
        buf = np.ascontiguousarray(vector(tau, "tau", self.robot.n), dtype=float)
        status = lib.fop_controller_set_applied_torque(self._ptr, ffi.from_buffer("double[]", buf))
        if status != lib.FOP_OK:
            raise InvalidInputError(ffi.string(lib.fop_controller_error(self._ptr)).decode())

    def __repr__(self) -> str:
        return (f"Controller({self.name!r}, robot={self.robot.name!r}, dt={self.dt}, "
                f"params={self.params})")
