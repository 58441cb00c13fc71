"""Robots: the built-in PUMA 560 of the paper, the shipped UR5 and Panda, and any URDF.

A :class:`Robot` holds the checked C robot (``fop_robot``) that controllers and plants use,
the library its generated code lives in, and the symbolic model it was generated from (for
the Python reference).  Model terms are evaluated by the generated C code.
"""
from __future__ import annotations

import functools
import os
import pathlib

import numpy as np

from . import robot_build, robots as _robots
from ._ffi import as_ptr, ffi, lib, load_function
from .arrays import vector
from .errors import FoptsmcError, InvalidInputError, check_create


def _symbolic(name: str):
    """The module ``symbolic.<name>``, imported on first use: the symbolic core loads CasADi,
    which only the Python reference, code generation and URDF robots need."""
    from . import _extras
    return _extras.symbolic(name, "a URDF robot (the symbolic core, CasADi)")


_LOADED: dict[str, "Robot"] = {}


def _tuple(ptr, n):
    return None if ptr == ffi.NULL else tuple(float(ptr[i]) for i in range(n))


class Robot:
    """One arm: ``n`` joints named ``joint_names``, M(q), h(q, qd) = C qd + G, G(q), limits.

    Make one with :meth:`puma560` (the paper's, built in), :meth:`ur5`, :meth:`panda`,
    :meth:`builtin` or :meth:`from_urdf`; pass it as ``robot=`` to :class:`Controller` and
    :func:`simulate`.
    """

    def __init__(self, model, ptr, keepalive=(), key: str = "builtin"):
        self._model = model           # the symbolic RobotModel, or None: built when asked
        self._ptr = ptr               # const fop_robot *
        self._keepalive = keepalive   # the dlopen'd library and its FFI, if any
        self.key = key
        self._origin = None           # how to rebuild it: (urdf source, options) or None
        self.mjcf_options = None      # from_mjcf: the file's timestep and integrator
        # Where each joint's torque limit came from (from_mjcf: joint or actuator), or None
        self.torque_limit_source = None
        # Whether the plant has uncertainty terms for disturbance_scale to scale: the PUMA's
        # v_u + v_d (Section 4), or a variant's disturbance; URDF arms have none.
        self.has_uncertainty = key == "builtin"
        self._paper_arm = key == "builtin"  # the PUMA 560 or a plant variant of it
        desc = lib.fop_robot_desc_of(ptr)
        self.n = int(lib.fop_robot_nq(ptr))
        self.name = ffi.string(desc.name).decode()
        self.joint_names = tuple(ffi.string(desc.joint_names[i]).decode() for i in range(self.n))
        self.torque_limit = _tuple(desc.torque_limit, self.n)
        self.position_lower = _tuple(desc.position_lower, self.n)
        self.position_upper = _tuple(desc.position_upper, self.n)
        self.velocity_limit = _tuple(desc.velocity_limit, self.n)
        self.home = _tuple(desc.home, self.n)
        self.content_hash = ffi.string(desc.content_hash).decode()

    # --- construction -------------------------------------------------------------------
    @classmethod
    def puma560(cls) -> "Robot":
        """The PUMA 560's first three joints (AKB 1986), the paper's arm: built in."""
        if "puma560" not in _LOADED:
            _LOADED["puma560"] = cls(None, lib.fop_robot_puma560())
        return _LOADED["puma560"]

    @classmethod
    def ur5(cls) -> "Robot":
        """Universal Robots UR5 (6 joints), from the shipped URDF: built into the library
        with every built-in law (no CasADi, no compiler)."""
        return cls.builtin("ur5")

    @classmethod
    def panda(cls) -> "Robot":
        """Franka Emika Panda arm (7 joints, fingers removed), from the shipped URDF: built
        into the library like :meth:`ur5`."""
        return cls.builtin("panda")

    @classmethod
    def builtin(cls, name: str) -> "Robot":
        """``"puma560"``, or a shipped URDF robot (``"ur5"``, ``"panda"``)."""
        if not isinstance(name, str):
            raise InvalidInputError(f"robot name must be a str, got {type(name).__name__}")
        if name == "puma560":
            return cls.puma560()
        if name not in _robots.BUILTIN:
            raise InvalidInputError(f"unknown robot {name!r}; built in: "
                                    f"{', '.join(('puma560',) + _robots.names())}")
        entry = _robots.BUILTIN[name]
        key = f"builtin-{name}"
        if key in _LOADED:
            return _LOADED[key]
        ptr = lib.fop_robot_builtin(name.encode())
        if ptr == ffi.NULL:  # a library configured with -DFOPTSMC_BUILTIN_ARMS=OFF
            return cls.from_urdf(_robots.path(name), name=name, home=entry["home"])
        # Compiled into the library by symbolic/codegen.py from the shipped URDF: the model
        # of Robot.from_urdf(path, name=name, home=home) (symbolic/arms.py), loaded only
        # when asked (Python reference, variants).
        robot = cls(None, ptr, key=key)
        robot._origin = (_robots.path(name).read_bytes(),
                         {"joints": None, "root": None, "tip": None, "name": name,
                          "home": tuple(entry["home"])})
        _LOADED[key] = robot
        return robot

    @classmethod
    def from_urdf(cls, path, joints=None, root=None, tip=None, name=None,
                  home=None, armature=None, damping=None, friction=None,
                  friction_velocity="auto", gravcomp=None) -> "Robot":
        """The serial chain of revolute joints of a URDF (file path, or the XML text).

        The chain: ``joints`` (names, root to tip), or the movable joints between links
        ``root`` and ``tip``, or -- if the file has one chain -- all of them; other movable
        joints are locked at 0.  The first call generates and compiles the robot's C code
        (a few seconds; one line on stderr when it starts and one when it is done,
        ``FOPTSMC_QUIET=1`` silences them); the library is cached (see
        :mod:`foptsmc.robot_build`).  The shipped UR5 and Panda need none of this through
        :meth:`ur5` / :meth:`panda` (built into the library).

        Joint terms (in M and h of the law and of the plant; see ``symbolic.robot``): the
        file's ``<dynamics damping friction>``, replaced by ``armature`` (kg m^2),
        ``damping`` (N m s/rad), ``friction`` (N m) where given -- each a number for every
        joint or one number per joint, >= 0.  ``friction_velocity``: v_s of the friction
        term f tanh(qd / v_s) (rad/s, one or one per joint); ``"auto"`` (default): per joint,
        stable at every controller period up to 1 ms (``symbolic.robot``, "Stability of the
        friction term"; checked at create against the period in use).  ``gravcomp``:
        ``{link: c}``, a passive force cancelling the share c of the link's weight (MuJoCo's
        ``gravcomp``; :meth:`from_mjcf` sets it from the file)."""
        _check_urdf_args(path, joints, root, tip, name, home)
        source = cls._source_bytes(path)
        if isinstance(joints, str):
            joints = [joints]
        options = {"joints": tuple(joints) if joints is not None else None, "root": root,
                   "tip": tip, "name": name, "home": tuple(home) if home is not None else None}
        terms = _joint_term_options(armature=armature, damping=damping, friction=friction)
        if terms:
            options["joint_terms"] = repr(sorted(terms.items()))
        extra = _model_options(friction_velocity, gravcomp)
        options.update({k: repr(v) for k, v in extra.items()})
        key = robot_build.cache_key(source, options)
        if key in _LOADED:  # loaded in this process: no parsing (issue 21)
            return _LOADED[key]
        urdf = _symbolic("urdf")
        try:
            model = urdf.load(path, joints=joints, root=root, tip=tip, name=name, home=home,
                              **terms, **extra)
        except urdf.URDFError as exc:
            raise InvalidInputError(f"URDF: {exc}") from None
        robot = cls._load(model, key)
        robot._origin = (source, options)
        robot._model_extra = extra
        return robot

    @classmethod
    def from_mjcf(cls, path, joints=None, name=None, home=None, armature=None,
                  damping=None, friction=None, friction_velocity="auto") -> "Robot":
        """The arm of an MJCF (MuJoCo's XML; path or text) as MuJoCo compiles it: body
        frames, inertias, joint axes and ranges, and the joint terms ``armature``,
        ``damping``, ``frictionloss`` (see ``symbolic.mjcf``).  Needs the ``mujoco``
        package (``pip install 'foptsmc[mujoco]'``).

        ``joints``: the chain's hinge joints, root to tip (default: every hinge joint);
        ``home``: default the file's keyframe named ``home``; ``armature``, ``damping``,
        ``friction``: replace the file's joint terms (a number or one per joint).
        Generated and compiled like :meth:`from_urdf` (cached); the MJCF's timestep and
        integrator are in :attr:`mjcf_options`, with what the model did with the file's
        other elements (``mjcf_options["arm"]``: joints welded, actuators, where each effort
        limit came from, :attr:`torque_limit_source`; ``symbolic.mjcf_file``).
        ``friction_velocity``: as in :meth:`from_urdf`."""
        mjcf = _symbolic("mjcf")
        if not isinstance(path, (bytes, str, pathlib.Path)):
            raise InvalidInputError(f"MJCF must be a path or MJCF XML text, got "
                                    f"{type(path).__name__}")
        try:
            spec = mjcf.to_urdf(path, joints)
        except mjcf.MJCFError as exc:
            raise InvalidInputError(f"MJCF: {exc}") from None
        terms = _joint_term_options(len(spec["joints"]), armature=armature, damping=damping,
                                    friction=friction)
        for key in ("armature", "damping", "friction"):
            terms.setdefault(key, spec[key])
        urdf = _symbolic("urdf")
        robot = cls.from_urdf(spec["urdf"].encode(), joints=spec["joints"],
                              name=name or urdf._sanitise(spec["name"] or "mjcf"),
                              home=spec["home"] if home is None else home,
                              friction_velocity=friction_velocity,
                              gravcomp=spec["gravcomp"] or None, **terms)
        arm = spec["arm"]
        robot.mjcf_options = {"timestep": spec["timestep"], "integrator": spec["integrator"],
                              "arm": arm}
        robot.torque_limit_source = arm.limit_source
        return robot

    @classmethod
    def _load(cls, model, key: str) -> "Robot":
        """Generate, compile (or find in the cache) and load the library of ``model``."""
        robot_ffi, handle, desc = robot_build.load(model, key)
        out = ffi.new("fop_robot **")
        check_create(lib.fop_robot_create(desc, out))
        ptr = ffi.gc(out[0], lib.fop_robot_destroy)
        robot = cls(model, ptr, keepalive=(robot_ffi, handle), key=key)
        # The library (its path) also holds the laws generated with it (foptsmc.laws.Law).
        robot._library = robot_build.library_for(model, key)
        _LOADED[key] = robot
        return robot

    def variant(self, *, disturbance=None, mass_scale: float = 1.0, payload=None,
                name: str | None = None, armature=None, damping=None,
                friction=None) -> "Robot":
        """The same arm with a different plant, for ``simulate(robot=self, plant=...)``:
        the controller keeps this robot's model, the loop simulates the variant.

        ``disturbance``: a function ``(t, q, qd) -> n values`` of CasADi symbols (e.g.
        ``lambda t, q, qd: 5 * ca.sin(2 * t) * ca.DM.ones(n)``), generated into the plant in
        place of the robot's own uncertainty terms (the PUMA's v_u + v_d), still scaled by
        ``simulate(disturbance_scale=...)``; ``mass_scale``: every link's mass and inertia
        times this factor (M, C qd + G, G scale exactly); ``payload``: ``(mass, (x, y, z))``,
        a point mass (kg) on the last link at that offset (m) -- URDF robots only (the
        PUMA's closed-form model has no link frames); ``armature``, ``damping``,
        ``friction``: the plant's joint terms (a number for every joint or one per joint),
        in place of this robot's own (:attr:`armature`, ...) -- a plant whose joints the
        controller does not know.  Generated and compiled like :meth:`from_urdf`
        (cached)."""
        variants = _symbolic("variants")
        if name is not None:
            if not isinstance(name, str):
                raise InvalidInputError(f"name must be a string, got {type(name).__name__}")
            taken = {"puma560", self.name, *_robots.names()}
            if name in taken:
                raise InvalidInputError(f"name {name!r} is taken (a built-in robot or this "
                                        "robot's own); choose another")
        if payload is not None and self._origin is None:
            raise InvalidInputError(f"payload needs a URDF robot; {self.name} is a closed-form "
                                    "model (use mass_scale or a disturbance)")
        scale = _real_number(mass_scale, "mass_scale")
        spec = {"mass_scale": scale, "payload": None}
        terms = _joint_term_options(self.n, armature=armature, damping=damping,
                                    friction=friction)
        if terms:
            spec["joint_terms"] = tuple(sorted(terms.items()))
        if payload is not None:
            try:
                mass, offset = payload
                offset = tuple(offset)
            except (TypeError, ValueError):
                raise InvalidInputError(f"payload must be (mass, (x, y, z)), got "
                                        f"{payload!r}") from None
            spec["payload"] = (_real_number(mass, "payload mass"),
                               tuple(_real_number(v, "payload offset") for v in offset))
        try:
            spec["disturbance"] = (None if disturbance is None else
                                   variants.disturbance_text(disturbance, self.n))
        except ValueError as exc:
            raise InvalidInputError(str(exc)) from None
        if self._origin is None:  # the built-in PUMA 560
            source, options = b"builtin:puma560", {}
        else:
            source, options = self._origin
        options = dict(options, variant=repr(sorted(spec.items())))
        key = robot_build.cache_key(source, options)
        if name is None:
            name = f"{self.name[:28]}_v{key[:8]}"
        options["variant_name"] = name
        key = robot_build.cache_key(source, options)
        if key in _LOADED:
            return _LOADED[key]
        if spec["payload"] is not None:
            urdf = _symbolic("urdf")
            o = self._origin[1]
            try:
                base = urdf.load(self._origin[0], joints=o["joints"], root=o["root"],
                                 tip=o["tip"], name=o["name"], home=o["home"],
                                 payload=spec["payload"],
                                 **getattr(self, "_model_extra", {}))
            except urdf.URDFError as exc:
                raise InvalidInputError(f"URDF: {exc}") from None
        else:
            base = self.model
        try:
            model = variants.plant_variant(base, name, disturbance, scale,
                                           source=f"{base.source} (plant variant {spec})",
                                           **terms)
        except ValueError as exc:
            raise InvalidInputError(str(exc)) from None
        robot = self._load(model, key)
        robot._origin = self._origin
        robot.has_uncertainty = disturbance is not None or self.has_uncertainty
        robot._paper_arm = self._paper_arm
        return robot

    @staticmethod
    def _is_xml(path) -> bool:
        return isinstance(path, str) and path.lstrip().startswith("<")

    @classmethod
    def _source_bytes(cls, path) -> bytes:
        if isinstance(path, bytes):
            return path
        if cls._is_xml(path):
            return path.encode("utf-8", "surrogatepass")
        p = pathlib.Path(path)
        try:
            if not p.is_file():
                raise InvalidInputError(f"URDF file {str(p)!r} does not exist")
            return p.read_bytes()
        except (OSError, ValueError) as exc:  # unreadable, or a NUL in the path
            raise InvalidInputError(f"cannot read URDF file {str(p)!r}: "
                                    f"{getattr(exc, 'strerror', None) or exc}") from None

    # --- joint terms (of the model the C code was generated from) -------------------------
    @property
    def armature(self) -> tuple:
        """Per-joint armature (kg m^2) on M's diagonal (zeros: none)."""
        return self.model.armature or (0.0,) * self.n

    @property
    def damping(self) -> tuple:
        """Per-joint viscous damping (N m s/rad) in h (zeros: none)."""
        return self.model.damping or (0.0,) * self.n

    @property
    def friction(self) -> tuple:
        """Per-joint Coulomb friction magnitude f (N m), in h as f tanh(qd / v_s)."""
        return self.model.friction or (0.0,) * self.n

    # --- model terms (generated C) -------------------------------------------------------
    def _vec(self, value, name):
        return vector(value, name, self.n)

    def mass_matrix(self, q) -> np.ndarray:
        """M(q), n x n, symmetric positive definite."""
        q = self._vec(q, "q")
        out = np.empty(self.n * self.n)
        check_create(lib.fop_robot_mass(self._ptr, as_ptr(q), as_ptr(out)))
        return out.reshape(self.n, self.n, order="F")

    def bias(self, q, qd) -> np.ndarray:
        """h(q, qd) = C(q, qd) qd + G(q)."""
        q, qd = self._vec(q, "q"), self._vec(qd, "qd")
        out = np.empty(self.n)
        check_create(lib.fop_robot_bias(self._ptr, as_ptr(q), as_ptr(qd), as_ptr(out)))
        return out

    def gravity(self, q) -> np.ndarray:
        """G(q)."""
        q = self._vec(q, "q")
        out = np.empty(self.n)
        check_create(lib.fop_robot_gravity(self._ptr, as_ptr(q), as_ptr(out)))
        return out

    def coriolis_matrix(self, q, qd) -> np.ndarray:
        """C(q, qd), where the model has it (the PUMA 560); URDF robots give h only."""
        q, qd = self._vec(q, "q"), self._vec(qd, "qd")
        out = np.empty(self.n * self.n)
        check_create(lib.fop_robot_coriolis(self._ptr, as_ptr(q), as_ptr(qd), as_ptr(out)))
        return out.reshape(self.n, self.n, order="F")

    # --- for the Python reference (CasADi, loaded here) -----------------------------------
    @property
    def model(self):
        """The symbolic :class:`RobotModel` the robot's C code was generated from."""
        if self._model is None and self.key == "builtin":  # the built-in PUMA 560
            self._model = _symbolic("puma560").model()
        elif self._model is None:  # a built-in URDF arm: what it was generated from
            self._model = _symbolic("arms").model(self.name, _robots.path(self.name),
                                                  _robots.BUILTIN[self.name]["home"])
        return self._model

    @functools.cached_property
    def functions(self) -> dict:
        """The robot's CasADi functions (the ones its C code was generated from)."""
        functions = _symbolic("functions")
        if self.name == "puma560" and self.key == "builtin":
            return functions.puma560_functions()
        return functions.robot_functions(self.model, f"fopgen_{self.name}_")

    def default_trajectory(self):
        """The paper's trajectory for the PUMA 560; else per-joint sinusoids around
        :attr:`home` (see :meth:`Trajectory.around`)."""
        from .trajectory import Trajectory
        if self._paper_arm:  # the PUMA 560 and its plant variants
            return Trajectory.paper()
        return Trajectory.around(self)

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, n={self.n})"


def _real_number(value, name: str) -> float:
    """A real number (bool, str, bytes refused) as float."""
    if isinstance(value, (bool, np.bool_, str, bytes)) or not isinstance(
            value, (int, float, np.integer, np.floating)):
        raise InvalidInputError(f"{name} = {value!r} must be a number")
    from .arrays import _checked_float
    return _checked_float(value, name)


def _check_urdf_args(path, joints, root, tip, name, home) -> None:
    """Types of :meth:`Robot.from_urdf`'s arguments (InvalidInputError naming the one)."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise InvalidInputError(f"urdf must be a path or the URDF XML text (str or bytes), "
                                f"got {type(path).__name__}")
    if joints is not None and not isinstance(joints, str):
        if not isinstance(joints, (list, tuple)) or \
                not all(isinstance(j, str) for j in joints):
            raise InvalidInputError(f"joints must be a list of joint names (str), got "
                                    f"{joints!r}"[:300])
    for label, value in (("root", root), ("tip", tip), ("name", name)):
        if value is not None and not isinstance(value, str):
            raise InvalidInputError(f"{label} must be a str, got {type(value).__name__}")
    if home is not None:
        if not isinstance(home, (list, tuple, np.ndarray)):
            raise InvalidInputError(f"home must be a sequence of numbers, got "
                                    f"{type(home).__name__}")
        for v in home:
            _real_number(v, "home")


def _joint_term_options(n=None, **terms) -> dict:
    """The given joint terms, checked (a number, or n numbers when ``n`` is known, each
    finite and >= 0) and made hashable; InvalidInputError naming the bad one."""
    robot_module = _symbolic("robot")
    out = {}
    for key, value in terms.items():
        if value is None:
            continue
        if isinstance(value, np.ndarray):
            value = value.tolist()
        count = n
        if count is None:
            count = 1 if np.ndim(value) == 0 else len(value)
        try:
            values = robot_module.joint_term_values(value, count, key)
        except (ValueError, TypeError) as exc:
            raise InvalidInputError(str(exc)) from None
        out[key] = values[0] if np.ndim(value) == 0 else values
    return out


def _model_options(friction_velocity, gravcomp) -> dict:
    """``friction_velocity`` ("auto", a positive number or one per joint) and ``gravcomp``
    ({link: finite fraction} or None) checked, as urdf.load's keywords; InvalidInputError
    naming the bad one."""
    out = {}
    if isinstance(friction_velocity, str):
        if friction_velocity != "auto":
            raise InvalidInputError(f"friction_velocity = {friction_velocity!r} must be "
                                    "'auto' or a positive number (rad/s) per joint")
    else:
        values = np.atleast_1d(np.asarray(friction_velocity, dtype=object))
        try:
            floats = [float(v) for v in values if not isinstance(v, (bool, str, bytes))]
        except (TypeError, ValueError, OverflowError):
            floats = []
        if len(floats) != values.size or not all(np.isfinite(v) and v > 0 for v in floats):
            raise InvalidInputError(f"friction_velocity = {friction_velocity!r} must be "
                                    "'auto' or a positive finite number (rad/s) per joint")
        friction_velocity = floats[0] if np.ndim(friction_velocity) == 0 else tuple(floats)
    out["friction_velocity"] = friction_velocity
    if gravcomp is not None:
        if not isinstance(gravcomp, dict) or not all(
                isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool)
                and np.isfinite(v) for k, v in gravcomp.items()):
            raise InvalidInputError(f"gravcomp must map link names to finite fractions, got "
                                    f"{gravcomp!r}")
        out["gravcomp"] = {k: float(v) for k, v in sorted(gravcomp.items())}
    return out


def resolve(robot) -> Robot:
    """``robot`` as a :class:`Robot`: None is the PUMA 560, a str a built-in name."""
    if robot is None:
        return Robot.puma560()
    if isinstance(robot, str):
        return Robot.builtin(robot)
    if not isinstance(robot, Robot):
        raise InvalidInputError(f"robot must be a foptsmc.Robot or a built-in name, "
                                f"got {type(robot).__name__}")
    return robot


__all__ = ["Robot", "resolve", "FoptsmcError"]
