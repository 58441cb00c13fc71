"""One object for every option of a simulated loop: :class:`LoopOptions`.

:func:`foptsmc.simulate`, :class:`foptsmc.Loop`, the sweep runner
(:mod:`foptsmc.sweep.run`), ``foptsmc montecarlo`` and the CLI all build or take a
:class:`LoopOptions`; its docstring is the one place the options are documented.  It is
checked when it is made (what can be checked without a robot) and resolved once against a
robot by :meth:`LoopOptions.resolve` (``torque_limit="robot"`` -> that robot's limits,
per-joint sizes, the plant, the noise seed), which returns a
:class:`ResolvedLoopOptions`.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .arrays import integer, positive_dt, real_scalar, show
from .errors import InvalidInputError
from .loop_io import _MASK, LoopIO

#: The loop options' names, in the order of the dataclass (the keywords of simulate/Loop).
NAMES = ("dt", "t_final", "substeps", "log_every", "torque_limit", "disturbance_scale",
         "noise_std", "quantization", "seed", "fractional", "plant")


class _Unset:
    """The default of a loop keyword of :func:`foptsmc.simulate` / :class:`foptsmc.Loop`:
    "not given" (then :class:`LoopOptions`' default, or ``options=``'s value, applies)."""

    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "<LoopOptions default>"

    def __reduce__(self):
        return (_Unset, ())


UNSET = _Unset()


def _frozen(value):
    """A read-only copy of an array value (the options object is immutable)."""
    if isinstance(value, np.ndarray):
        value = np.array(value, dtype=value.dtype, copy=True)
        value.setflags(write=False)
    return value


@dataclasses.dataclass(frozen=True, eq=False)
class LoopOptions:
    """Every option of one simulated closed loop; each default is the paper's loop (Section
    4: 10 s at 10 kHz, no limits, no noise), bit for bit.

    Timing:

    * ``dt``: controller period (s, > 0; default 1e-4, the paper's 10 kHz);
    * ``t_final``: length of the run (s, >= 0; default 10, the paper's);
    * ``substeps``: RK4 substeps of the plant per period (1 ... ``FOP_MAX_SUBSTEPS``);
    * ``log_every``: log every k-th sample only, k = 0, log_every, 2 log_every, ... (long
      runs in bounded memory; the last sample is logged only if log_every divides the
      number of steps; the saturation fractions still count every sample, metrics computed
      from the log see the logged samples only).

    How the controller meets the arm (``fop_loop_io``; :class:`foptsmc.loop_io.LoopIO`):

    * ``torque_limit``: None (unlimited, the paper), ``"robot"`` (the robot's own limits:
      URDF ``effort``, AKB Table 7 for the PUMA 560; an error if it has none), or limits
      (N m; a number or n values, inf = unlimited joint): the plant receives the clipped
      torque; ``run.tau`` is what it received, ``run.tau_command`` the command,
      ``run.saturation`` the fraction of samples each joint was saturated;
    * ``noise_std``: Gaussian noise on the measured q and qd the controller sees (a number,
      n values, or a tuple (std_q, std_qd) of those; the plant's state stays exact);
    * ``quantization``: None or the encoder resolution of the measured q (rad; a number or
      n values; 0 or >= 1e-12 per joint);
    * ``seed``: noise seed (0 <= seed < 2^64; None: drawn when there is noise, kept in
      ``run.seed``); same seed, same run, bit for bit.

    The plant and the controller's engine:

    * ``disturbance_scale``: factor on the plant's uncertainty terms (the PUMA's v_u + v_d of
      Section 4; 0 switches them off) -- no regeneration; refused (it would change nothing)
      for a plant without such terms;
    * ``plant``: None (the controller's robot), a different :class:`foptsmc.Robot` (or a
      built-in name) of the same size to simulate -- model error, the controller keeps its
      robot's model, e.g. ``robot.variant(payload=...)`` -- or a
      :class:`foptsmc.MujocoPlant` (MuJoCo's ``mj_step``, C backend only);
    * ``fractional``: None or the fractional-derivative engine of the C controller, a dict
      such as ``{"method": "gl", "memory": 1000}`` (see :class:`foptsmc.Controller`; the
      Python reference always uses the full-memory sum).

    Not loop options (arguments of ``simulate`` / ``Loop`` themselves): the law and its
    parameters, the robot, the trajectory and the initial state -- what runs, not how the
    loop runs it.

    Values that need the robot (per-joint sizes, ``"robot"`` limits, the plant's size and
    terms, the drawn seed) are checked by :meth:`resolve`; the others when the object is
    made.  ``replace(**changes)`` makes a changed copy.
    """

    dt: float = 1e-4
    t_final: float = 10.0
    substeps: int = 1
    log_every: int = 1
    torque_limit: object = None
    disturbance_scale: float = 1.0
    noise_std: object = 0.0
    quantization: object = None
    seed: int | None = None
    fractional: dict | None = None
    plant: object = None

    def __post_init__(self):
        from .simulate import MAX_SUBSTEPS

        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen)
        set_("dt", positive_dt(self.dt))
        t_final = real_scalar(self.t_final, "t_final", finite=False)
        if not math.isfinite(t_final) or t_final < 0:
            raise InvalidInputError(f"t_final = {t_final!r} must be finite and >= 0")
        set_("t_final", float(t_final))
        substeps = self.substeps
        if isinstance(substeps, (bool, np.bool_)) or not isinstance(
                substeps, (int, np.integer)) or not 1 <= substeps <= MAX_SUBSTEPS:
            raise InvalidInputError(f"substeps = {show(substeps)} must be an integer in "
                                    f"[1, {MAX_SUBSTEPS}] (FOP_MAX_SUBSTEPS)")
        set_("substeps", integer(substeps, "substeps", 1, MAX_SUBSTEPS))
        set_("log_every", integer(self.log_every, "log_every", 1, 2**62))
        set_("disturbance_scale", real_scalar(self.disturbance_scale, "disturbance_scale"))
        if isinstance(self.torque_limit, str) and self.torque_limit != "robot":
            raise InvalidInputError(f"torque_limit = {self.torque_limit!r}: give 'robot', "
                                    "None or numbers (N m)")
        seed = self.seed
        if seed is not None:
            if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) \
                    or not 0 <= int(seed) <= _MASK:
                raise InvalidInputError(f"seed = {show(seed)} must be an integer in "
                                        "[0, 2^64)")
            set_("seed", int(seed))
        if self.fractional is not None:
            from .fractional import frac_config_from
            frac_config_from(self.fractional)  # unknown keys, bad values: refused here
            set_("fractional", dict(self.fractional))
        for k in ("torque_limit", "noise_std", "quantization"):
            set_(k, _frozen(getattr(self, k)))

    @classmethod
    def merge(cls, options: "LoopOptions | None" = None, where: str = "simulate()",
              **given) -> "LoopOptions":
        """``options`` (default: the defaults) with the keywords of ``given`` that are not
        :data:`UNSET`; a keyword given both ways is refused (one place per value)."""
        unknown = sorted(set(given) - set(NAMES))
        if unknown:
            raise InvalidInputError(f"{where}: {unknown[0]!r} is not a loop option; options: "
                                    f"{', '.join(NAMES)}")
        given = {k: v for k, v in given.items() if v is not UNSET}
        if options is None:
            return cls(**given)
        if not isinstance(options, LoopOptions):
            raise InvalidInputError(f"{where}: options must be a foptsmc.LoopOptions, got "
                                    f"{type(options).__name__}")
        if given:
            both = sorted(given)
            raise InvalidInputError(
                f"{where}: {', '.join(both)} given both as keyword(s) and in options=; give "
                "each loop option in one place (options.replace(...) makes a changed copy)")
        return options

    def replace(self, **changes) -> "LoopOptions":
        """A copy with ``changes`` (checked again)."""
        unknown = sorted(set(changes) - set(NAMES))
        if unknown:
            raise InvalidInputError(f"LoopOptions has no option {unknown[0]!r}; options: "
                                    f"{', '.join(NAMES)}")
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict:
        """The options as given (plant as given, not resolved)."""
        return {k: getattr(self, k) for k in NAMES}

    def torque_limit_for(self, robot) -> np.ndarray | None:
        """``torque_limit`` for ``robot``'s n joints: None, or n limits (``"robot"``: the
        robot's own, an error naming it if it has none)."""
        limit = self.torque_limit
        if isinstance(limit, str):  # "robot" (anything else was refused when made)
            if robot.torque_limit is None:
                raise InvalidInputError(f"torque_limit = 'robot': {robot.name} has no "
                                        "torque limits")
            limit = robot.torque_limit
        if limit is None:
            return None
        from .loop_io import _per_joint
        return _per_joint(limit, "torque_limit", robot.n, positive=True)

    def resolve(self, robot) -> "ResolvedLoopOptions":
        """The options bound to ``robot`` (a :class:`foptsmc.Robot` or a built-in name):
        every per-joint value checked against its size, the plant resolved, the seed drawn
        if there is noise and none was given.  Resolve once per run."""
        from .robot import resolve as resolve_robot
        from .simulate import _plant_robot, _samples

        robot = resolve_robot(robot)
        plant = _plant_robot(self.plant, robot)
        scale = self.disturbance_scale
        if scale != 1.0 and not plant.has_uncertainty:
            raise InvalidInputError(
                f"disturbance_scale = {scale:g} would change nothing: the plant {plant.name} "
                "has no uncertainty terms (URDF robots have none); give the plant a "
                "disturbance with Robot.variant(disturbance=...)")
        io = LoopIO.from_options(robot.n, self.torque_limit_for(robot), self.noise_std,
                                 self.quantization, self.seed)
        steps, samples = _samples(self.t_final, self.dt, self.log_every)
        return ResolvedLoopOptions(options=self, robot=robot, plant=plant, io=io,
                                   steps=steps, samples=samples)

    def __repr__(self) -> str:
        parts = []
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            same = v is f.default or (isinstance(v, (int, float)) and not isinstance(v, bool)
                                      and isinstance(f.default, (int, float))
                                      and v == f.default)
            if not same:
                parts.append(f"{f.name}={v!r}")
        return f"LoopOptions({', '.join(parts)})"


@dataclasses.dataclass(frozen=True, eq=False)
class ResolvedLoopOptions:
    """:class:`LoopOptions` bound to a robot (:meth:`LoopOptions.resolve`): ``robot`` (the
    controller's), ``plant`` (what is simulated: a Robot or a MujocoPlant), ``io`` (the
    checked limits, noise, quantisation and seed), ``steps`` (samples of the run) and
    ``samples`` (samples logged); the other options are read through."""

    options: LoopOptions
    robot: object
    plant: object
    io: LoopIO
    steps: int
    samples: int

    def __getattr__(self, name):
        if name in NAMES:
            return getattr(self.options, name)
        raise AttributeError(name)

    @property
    def torque_limit(self) -> np.ndarray | None:
        """The limits the plant receives (n values) or None."""
        return self.io.torque_limit

    @property
    def seed(self) -> int | None:
        """The noise seed of the run (given, or drawn), None without noise."""
        return self.io.seed
