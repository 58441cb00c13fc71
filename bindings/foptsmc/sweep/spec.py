"""Sweep specifications: a TOML file (stdlib ``tomllib``) or the same as a Python dict.

A spec names a robot, a trajectory, fixed run options, one or more controllers and the
*axes* to vary.  :func:`load` checks it and returns a :class:`Spec` whose ``data`` is the
normalised spec (plain JSON types) and whose ``digest`` identifies it (sha256 of its
canonical JSON); :func:`expand` turns it into a :class:`Plan`: one row per run, every input
of every run computed up front from the spec alone (random samples with
``numpy.random.default_rng(seed)``, never in a worker).

Layout (every section but ``[[controllers]]`` optional)::

    [sweep]
    name = "puma_map"        # a label
    mode = "product"         # "product": the grid of all axes; "random": `samples` draws
    samples = 100            # random mode: draws of the random axes (crossed with grid axes)
    seed = 1                 # random mode draws, and the per-run seeds of noisy runs
    batch_size = 16          # runs per task
    band = 1e-3              # error band of the settling time (rad)
    check_after = 4.0        # optional (s): rows get max_abs_e_after_check, max |e| from
                             #   then on, the same time for every controller (default with
                             #   [trajectory] smooth_start: smooth_start + the run's T1 + T2)

    [robot]                  # name = "puma560" | "ur5" | "panda", or urdf = "arm.urdf"
    name = "puma560"         #   (with joints / root / tip / urdf_name; relative to the spec),
                             #   or mjcf = "panda" | "ur5e" | "arm.xml" (Robot.from_mjcf)

    [plant]                  # optional: MuJoCo as the plant (needs the mujoco extra), a
    mujoco = "panda"         #   variant of a shipped MJCF arm or a file, unknown to the
    frictionloss = 0.5       #   controller: frictionloss (N m, every joint), a point
    payload = 1.0            #   payload (kg) at payload_pos (m) in payload_body (default
    payload_pos = [0, 0, 0.1]#   the last body); timestep (s, default the file's).  The
                             #   axes frictionloss and payload vary it.

    [trajectory]             # kind = "default" (the robot's) | "paper" | "around"
    kind = "default"         #   (amplitude) | "sinusoid" (center, amplitude, omega, phase)
    smooth_start = 1.0       # optional (s): each run's reference starts at its q(0), qd(0)
                             #   and blends into the trajectory (Trajectory.smooth_start)

    [initial]                # directions of the scalar axes error_size and speed
    error_direction = -1.0   #   e(0) = error_size * error_direction (number or n numbers)
    speed_direction = 1.0    #   qd(0) = speed * speed_direction

    [run]                    # fixed options of every run; each one can also be an axis
    t_final = 6.0
    dt = 1e-4

    [[controllers]]
    label = "fop_1_2"        # unique
    kind = "foptsmc"         # "foptsmc" | "baseline"
    T1 = 1.0                 # optional, foptsmc: gains_for_settling_time(T1, T2, ...)
    T2 = 2.0
    params = { a3 = 10.0 }   # other parameters (with T1/T2: not a1, a2, b1, b2); a law's
                             #   per-joint row may be a list (e.g. m_bar = [...])

    [axes.error_size]        # one of: values = [...], linspace = [a, b, n],
    linspace = [0.1, 1.5, 8] #   geomspace = [a, b, n]  (grid);  uniform = [lo, hi],
                             #   loguniform = [lo, hi], choice = [...]  (random mode)

Axes (:data:`AXES`): ``error_size``, ``speed`` (scalars along the directions above),
``q0_offset`` (q(0) - q_d(0), n numbers) and ``qd0`` (n numbers) -- the initial state;
``frictionloss`` and ``payload`` (the [plant]'s MuJoCo variant, N m and kg);
``dt``, ``t_final``, ``disturbance_scale``, ``noise_std``, ``quantization``,
``torque_limit`` (n numbers, or "robot": the robot's own limits) and ``torque_limit_scale``
(a factor on ``torque_limit``, default the robot's) -- keywords of :func:`foptsmc.simulate`;
``T1_T2`` ([T1, T2] pairs: FoPtSMC gains by ``gains_for_settling_time``) and
``params.<field>`` (``boundary_layer``, ``error_layer`` are short for
``params.boundary_layer``, ``params.error_layer``) -- controller parameters.  An axis of
controller parameters applies only to the controllers whose parameters have that field;
it is not crossed with the others (their rows hold NaN in its column).

The ``[run]`` options and the option axes are loop options (:class:`foptsmc.LoopOptions`,
where they are documented); each run's options are one ``LoopOptions`` passed to
:func:`foptsmc.simulate` as ``options=``.
"""
from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import json
import math
import pathlib
try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: the same parser as the tomli package
    import tomli as tomllib

import numpy as np

from ..errors import InvalidInputError
from ..params import PARAMS_FOR

FORMAT = 1  # bump when the meaning of a spec changes

TOP = {"sweep", "robot", "trajectory", "initial", "run", "controllers", "axes", "maps",
       "plant"}
SWEEP_KEYS = {"name": "", "mode": "product", "samples": 0, "seed": 0, "batch_size": 16,
              "band": 1e-3}
ROBOT_KEYS = {"name", "urdf", "mjcf", "joints", "root", "tip", "urdf_name"}
#: [plant]: MuJoCo as every run's plant (foptsmc.MujocoPlant of a variant written by
#: foptsmc.mujoco_variant.write_variant); frictionloss and payload can be axes instead.
PLANT_KEYS = {"mujoco", "frictionloss", "payload", "payload_pos", "payload_body", "timestep"}
TRAJECTORY_KEYS = {"kind", "amplitude", "center", "omega", "phase", "smooth_start"}
INITIAL_KEYS = {"error_direction", "speed_direction"}
CONTROLLER_KEYS = {"label", "kind", "T1", "T2", "params"}
MAP_KEYS = {"x", "y", "value", "name"}
GRID = ("values", "linspace", "geomspace")
RANDOM = ("uniform", "loguniform", "choice")

#: Loop options (foptsmc.LoopOptions fields) a spec may set, and what they are: "scalar",
#: "vector" (n numbers), "noise" (a number or [std_q, std_qd]) or "int".
SIMULATE_OPTIONS = {"dt": "scalar", "t_final": "scalar", "disturbance_scale": "scalar",
                    "noise_std": "noise", "quantization": "scalar", "torque_limit": "vector",
                    "log_every": "int", "substeps": "int"}
#: Axes that are not simulate() keywords, and their kinds.
OWN_AXES = {"error_size": "scalar", "speed": "scalar", "q0_offset": "vector",
            "qd0": "vector", "torque_limit_scale": "scalar", "T1_T2": "pair",
            "frictionloss": "scalar", "payload": "scalar"}
#: Axes that need a [plant] table (they change the MuJoCo plant).
PLANT_AXES = ("frictionloss", "payload")
ALIASES = {"boundary_layer": "params.boundary_layer", "error_layer": "params.error_layer"}
AXES = tuple(OWN_AXES) + tuple(k for k in SIMULATE_OPTIONS if k not in ("log_every", "substeps")) \
    + ("params.<field>",) + tuple(ALIASES)
#: Metric a map may show.
MAP_VALUES = ("settling_time", "max_abs_e_after_bound", "peak_abs_tau", "rms_tau",
              "saturation", "total_variation_tau", "final_abs_e",
              "max_abs_e_after_check")  # the last: with check_after or smooth_start only
#: Caps, checked before anything is allocated (issue 21: one TOML line with a 10^9-point
#: axis made ``load`` allocate 7.45 GiB).  A sweep of more runs is several sweeps.
MAX_AXIS_POINTS = 100_000   # values of one grid axis (values, linspace, geomspace, choice)
MAX_SAMPLES = 1_000_000     # random draws ([sweep] samples)
MAX_RUNS = 10_000_000       # runs of the whole sweep (controllers x grid x samples)
MAX_BATCH = 1_000_000       # [sweep] batch_size
MAX_SEED = 2**63 - 1


class SpecError(InvalidInputError):
    """An invalid sweep spec; the message starts with the offending key.  An
    :class:`~foptsmc.InvalidInputError` (so a :class:`~foptsmc.FoptsmcError` and a
    ``ValueError``)."""


def _file(p: pathlib.Path, key: str) -> bytes | None:
    """The bytes of file ``p`` (None: no such file); a path the system refuses (too long,
    a NUL) or an unreadable file is a SpecError naming ``key``, not a raw OSError."""
    try:
        if not p.is_file():
            return None
        return p.read_bytes()
    except (OSError, ValueError) as exc:
        _fail(key, f"cannot read {str(p)[:200]!r}: {getattr(exc, 'strerror', None) or exc}")


def _fail(key: str, message: str):
    raise SpecError(f"sweep spec: {key}: {message}")


# --- small checkers ---------------------------------------------------------------------
def _show(value) -> str:
    """A value for a message, at most 80 characters."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _real(value, key, positive=False, nonneg=False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(key, f"must be a number, got {_show(value)}")
    try:
        value = float(value)
    except OverflowError:  # an int beyond the doubles
        _fail(key, f"must be finite, got {_show(value)}")
    if not math.isfinite(value):
        _fail(key, f"must be finite, got {value!r}")
    if positive and value <= 0:
        _fail(key, f"must be > 0, got {value!r}")
    if nonneg and value < 0:
        _fail(key, f"must be >= 0, got {value!r}")
    return value


def _int(value, key, low=0, high=None) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        _fail(key, f"must be an integer >= {low}, got {_show(value)}")
    if high is not None and value > high:
        _fail(key, f"must be an integer <= {high}, got {_show(value)}")
    return int(value)


def _str(value, key) -> str:
    if not isinstance(value, str) or not value:
        _fail(key, f"must be a non-empty string, got {value!r}")
    return value


def _table(value, key) -> dict:
    if not isinstance(value, dict):
        _fail(key, f"must be a table, got {type(value).__name__}")
    return value


def _unknown(table: dict, allowed, key: str):
    extra = sorted(set(table) - set(allowed))
    if extra:
        _fail(f"{key}.{extra[0]}" if key else extra[0],
              f"unknown key; allowed: {', '.join(sorted(allowed))}")


def _vector(value, key, n, nonneg=False, positive=False) -> list[float]:
    """A number (broadcast) or n numbers."""
    if isinstance(value, (list, tuple)):
        if len(value) != n:
            _fail(key, f"needs {n} numbers (one per joint), got {len(value)}")
        return [_real(v, f"{key}[{i}]", nonneg=nonneg, positive=positive)
                for i, v in enumerate(value)]
    return [_real(value, key, nonneg=nonneg, positive=positive)] * n


def param_fields(kind: str) -> set[str]:
    """The parameters of law ``kind``: the typed class's fields (foptsmc, baseline), else the
    law's table rows."""
    if kind in PARAMS_FOR:
        return {f.name for f in dataclasses.fields(PARAMS_FOR[kind])}
    from ..laws import laws
    return {r.name for r in laws()[kind]["params"]}


# --- the value of one option (fixed or one axis value) ----------------------------------
def _option_value(name: str, kind: str, value, key: str, n: int):
    if name == "torque_limit":
        if value == "robot":
            return "robot"
        return _vector(value, key, n, positive=True)
    if kind == "vector":
        return _vector(value, key, n)
    if kind == "pair":
        if not (isinstance(value, (list, tuple)) and len(value) == 2):
            _fail(key, f"needs [T1, T2] (two positive times, s), got {value!r}")
        return [_real(value[0], f"{key}[0]", positive=True),
                _real(value[1], f"{key}[1]", positive=True)]
    if kind == "noise":  # scalar, or (std_q, std_qd)
        if isinstance(value, (list, tuple)):
            if len(value) != 2:
                _fail(key, f"needs a number or [std_q, std_qd], got {value!r}")
            return [_real(v, f"{key}[{i}]", nonneg=True) for i, v in enumerate(value)]
        return _real(value, key, nonneg=True)
    if kind == "int":
        return _int(value, key, low=1)
    positive = name in ("dt", "t_final", "torque_limit_scale", "quantization")
    return _real(value, key, positive=positive,
                 nonneg=name in ("disturbance_scale", "error_size", "speed",
                                 "frictionloss", "payload"))


def _axis_kind(name: str, key: str) -> str:
    if name in OWN_AXES:
        return OWN_AXES[name]
    if name in SIMULATE_OPTIONS:
        if SIMULATE_OPTIONS[name] == "int":
            _fail(key, f"{name} cannot be an axis (set it in [run])")
        return SIMULATE_OPTIONS[name]
    if name.startswith("params."):
        return "param"
    _fail(key, f"unknown axis; axes: {', '.join(AXES)}")


def _axis(name: str, table, key: str, n: int, controllers: list[dict], mode: str) -> dict:
    if isinstance(table, list):
        table = {"values": table}
    table = _table(table, key)
    how = [k for k in (*GRID, *RANDOM) if k in table]
    _unknown(table, (*GRID, *RANDOM), key)
    if len(how) != 1:
        _fail(key, f"needs exactly one of {', '.join(GRID + RANDOM)}")
    how = how[0]
    kind = _axis_kind(name, key)
    if kind == "param":
        field = name.split(".", 1)[1]
        users = [c["label"] for c in controllers if field in param_fields(c["kind"])]
        if not users:
            opts = " (the options of issue 9)" if field in ("boundary_layer", "error_layer") \
                else ""
            raise SpecError(f"sweep spec: {key}: option {name} needs a foptsmc with "
                            f"FoPtSMCParams.{field}{opts}, or a controller that has it; "
                            f"no controller's parameters have {field!r}")
    if how in RANDOM and mode != "random":
        _fail(f"{key}.{how}", "random sampling needs [sweep] mode = \"random\"")
    spec = table[how]
    tag = f"{key}.{how}"

    def value(v, k):
        if kind == "param":
            return _real(v, k)
        return _option_value(name, kind, v, k, n)

    if how in ("linspace", "geomspace"):
        if kind not in ("scalar", "param"):
            _fail(tag, f"{how} makes numbers; {name} needs lists: use values = [...]")
        if not (isinstance(spec, list) and len(spec) == 3):
            _fail(tag, f"needs [start, stop, count], got {spec!r}")
        a, b = _real(spec[0], f"{tag}[0]"), _real(spec[1], f"{tag}[1]")
        count = _int(spec[2], f"{tag}[2]", low=1, high=MAX_AXIS_POINTS)
        if how == "geomspace" and (a <= 0 or b <= 0):
            _fail(tag, "geomspace needs start and stop > 0")
        grid = (np.linspace if how == "linspace" else np.geomspace)(a, b, count)
        values = [value(float(v), f"{tag} value {float(v)!r}") for v in grid]
        return {"name": name, "kind": kind, "how": "values", "values": values,
                "written": {how: [a, b, count]}}
    if how in ("values", "choice"):
        if not (isinstance(spec, list) and spec):
            _fail(tag, f"needs a non-empty list, got {_show(spec)}")
        if len(spec) > MAX_AXIS_POINTS:
            _fail(tag, f"has {len(spec)} values; at most {MAX_AXIS_POINTS} per axis")
        values = [value(v, f"{tag}[{i}]") for i, v in enumerate(spec)]
        return {"name": name, "kind": kind, "how": "values" if how == "values" else "choice",
                "values": values}
    # uniform / loguniform: [lo, hi], each a number or (vector axes) n numbers
    if kind in ("pair", "noise"):
        _fail(tag, f"{name} cannot be sampled with {how}; use choice = [...]")
    if not (isinstance(spec, list) and len(spec) == 2):
        _fail(tag, f"needs [low, high], got {spec!r}")
    if kind == "vector":
        lo, hi = _vector(spec[0], f"{tag}[0]", n), _vector(spec[1], f"{tag}[1]", n)
    else:
        lo, hi = [_real(spec[0], f"{tag}[0]")], [_real(spec[1], f"{tag}[1]")]
    if any(h < l for l, h in zip(lo, hi)):
        _fail(tag, f"needs low <= high, got {spec!r}")
    if how == "loguniform" and min(lo) <= 0:
        _fail(tag, "loguniform needs low > 0")
    for bound in (lo, hi):  # the box must be valid values of the option
        for v in bound:
            if kind != "vector":
                value(v, tag)
    if name == "torque_limit" and min(lo) <= 0:
        _fail(tag, "torque limits must be > 0")
    return {"name": name, "kind": kind, "how": how,
            "low": spec[0] if kind != "vector" else lo, "high": spec[1] if kind != "vector"
            else hi}


@dataclasses.dataclass(frozen=True)
class Spec:
    """A checked sweep spec: ``data`` (normalised, JSON types) and its ``digest``."""

    data: dict
    digest: str

    @property
    def controllers(self) -> list[dict]:
        return self.data["controllers"]

    @property
    def batch_size(self) -> int:
        return self.data["sweep"]["batch_size"]


def _robot_n(robot: dict) -> int:
    if robot.get("name") == "puma560":
        return 3
    from .run import load_robot
    return load_robot(robot).n


def load(source, base: pathlib.Path | None = None) -> Spec:
    """Check a spec: a path to a TOML file, TOML text is not accepted (give a path), or a
    dict.  Relative URDF paths are taken from the spec file's folder (or ``base``)."""
    if isinstance(source, (str, pathlib.Path)):
        path = pathlib.Path(source)
        data = _file(path, "file")
        if data is None:
            raise SpecError(f"sweep spec: file {str(path)[:200]!r} does not exist")
        try:
            raw = tomllib.loads(data.decode())
        except UnicodeDecodeError as exc:
            raise SpecError(f"sweep spec: {str(path)[:200]}: not UTF-8 text: {exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise SpecError(f"sweep spec: {path}: not valid TOML: {exc}") from None
        base = base or path.parent
    elif isinstance(source, dict):
        raw = copy.deepcopy(source)
    else:
        raise SpecError(f"sweep spec must be a TOML file path or a dict, got "
                        f"{type(source).__name__}")
    base = pathlib.Path(base or ".")
    _unknown(raw, TOP, "")

    sweep = dict(SWEEP_KEYS)
    given = _table(raw.get("sweep", {}), "sweep")
    _unknown(given, set(SWEEP_KEYS) | {"check_after"}, "sweep")
    sweep.update(given)
    if "check_after" in sweep:  # only when given: other specs' digests stay as they were
        sweep["check_after"] = _real(sweep["check_after"], "sweep.check_after",
                                     positive=True)
    if not isinstance(sweep["name"], str):
        _fail("sweep.name", f"must be a string, got {_show(sweep['name'])}")
    if not isinstance(sweep["mode"], str):
        _fail("sweep.mode", f"must be \"product\" or \"random\", got {_show(sweep['mode'])}")
    if sweep["mode"] not in ("product", "random"):
        _fail("sweep.mode", f"must be \"product\" or \"random\", got {sweep['mode']!r}")
    sweep["seed"] = _int(sweep["seed"], "sweep.seed", high=MAX_SEED)
    sweep["samples"] = _int(sweep["samples"], "sweep.samples", high=MAX_SAMPLES)
    if sweep["mode"] == "random" and sweep["samples"] < 1:
        _fail("sweep.samples", "random mode needs samples >= 1")
    if sweep["mode"] == "product" and sweep["samples"]:
        _fail("sweep.samples", "only with mode = \"random\"")
    sweep["batch_size"] = _int(sweep["batch_size"], "sweep.batch_size", low=1,
                               high=MAX_BATCH)
    sweep["band"] = _real(sweep["band"], "sweep.band", positive=True)

    robot = _table(raw.get("robot", {"name": "puma560"}), "robot")
    _unknown(robot, ROBOT_KEYS, "robot")
    robot = dict(robot)
    if sum(k in robot for k in ("name", "urdf", "mjcf")) != 1:
        _fail("robot", "give exactly one of name (a built-in robot), urdf (a file) and "
                       "mjcf (a shipped MJCF arm or a file: Robot.from_mjcf)")
    if "name" in robot:
        from .. import robots as _robots
        names = ("puma560",) + tuple(_robots.names())
        if not isinstance(robot["name"], str) or robot["name"] not in names:
            _fail("robot.name", f"unknown robot {robot['name']!r}; built in: {', '.join(names)}")
        extra = sorted(set(robot) - {"name"})
        if extra:
            _fail(f"robot.{extra[0]}", "only with robot.urdf")
    elif "mjcf" in robot:
        extra = sorted(set(robot) - {"mjcf", "joints"})
        if extra:
            _fail(f"robot.{extra[0]}", "not with robot.mjcf (joints only)")
        robot.update(_mjcf_source(robot["mjcf"], "robot.mjcf", base))
        if "joints" in robot and not (isinstance(robot["joints"], list) and all(
                isinstance(j, str) for j in robot["joints"])):
            _fail("robot.joints", "must be a list of joint names")
    else:
        p = pathlib.Path(_str(robot["urdf"], "robot.urdf"))
        p = p if p.is_absolute() else (base / p)
        data = _file(p, "robot.urdf")
        if data is None:
            _fail("robot.urdf", f"file {str(p)[:200]!r} does not exist")
        robot["urdf"] = str(p.resolve())
        robot["urdf_sha256"] = hashlib.sha256(data).hexdigest()
        if "joints" in robot and not (isinstance(robot["joints"], list) and all(
                isinstance(j, str) for j in robot["joints"])):
            _fail("robot.joints", "must be a list of joint names")
    n = _robot_n(robot)

    plant = _plant(raw.get("plant"), base, n)
    if plant is not None:
        from ..mujoco_plant import MujocoPlant
        try:
            mj = MujocoPlant(mjcf_file({"mjcf": plant["mujoco"]}))
        except Exception as exc:  # noqa: BLE001 - mujoco missing, a file it cannot load
            _fail("plant.mujoco", str(exc))
        if mj.n != n:
            _fail("plant.mujoco", f"{mj.name} has {mj.n} degrees of freedom, the robot {n}")

    traj = dict(_table(raw.get("trajectory", {"kind": "default"}), "trajectory"))
    _unknown(traj, TRAJECTORY_KEYS, "trajectory")
    traj.setdefault("kind", "default")
    kind = traj["kind"]
    allowed = {"default": set(), "paper": set(), "around": {"amplitude"},
               "sinusoid": {"center", "amplitude", "omega", "phase"}}
    if not isinstance(kind, str) or kind not in allowed:
        _fail("trajectory.kind", f"must be one of {', '.join(allowed)}, got {kind!r}")
    if "smooth_start" in traj:
        traj["smooth_start"] = _real(traj["smooth_start"], "trajectory.smooth_start",
                                     positive=True)
    extra = sorted(set(traj) - {"kind", "smooth_start"} - allowed[kind])
    if extra:
        _fail(f"trajectory.{extra[0]}", f"not a key of kind {kind!r}")
    if kind == "paper" and n != 3:
        _fail("trajectory.kind", f"the paper's trajectory has 3 joints, the robot {n}")
    if kind == "around":
        traj["amplitude"] = _real(traj.get("amplitude", 0.3), "trajectory.amplitude",
                                  nonneg=True)
    if kind == "sinusoid":
        for k in ("center", "amplitude", "omega"):
            if k not in traj:
                _fail(f"trajectory.{k}", "missing (kind \"sinusoid\" needs center, "
                                         "amplitude, omega)")
        for k in ("center", "amplitude", "omega", "phase"):
            if k in traj:
                traj[k] = _vector(traj[k], f"trajectory.{k}", n)

    initial = dict(_table(raw.get("initial", {}), "initial"))
    _unknown(initial, INITIAL_KEYS, "initial")
    initial = {"error_direction": _vector(initial.get("error_direction", -1.0),
                                          "initial.error_direction", n),
               "speed_direction": _vector(initial.get("speed_direction", 1.0),
                                          "initial.speed_direction", n)}

    run = dict(_table(raw.get("run", {}), "run"))
    if "log_every" in run:
        # The row's metrics (settling time, total variation, RMS) are of the logged samples:
        # a decimated log would change them silently.
        _fail("run.log_every", "is not a sweep option: every run's metrics are computed "
                               "from all of its samples")
    _unknown(run, SIMULATE_OPTIONS, "run")
    axes_given = set(_table(raw.get("axes", {}), "axes"))
    for k, default in (("t_final", 6.0), ("dt", 1e-4)):
        if k not in axes_given:
            run.setdefault(k, default)
    for k in list(run):
        run[k] = _option_value(k, SIMULATE_OPTIONS[k], run[k], f"run.{k}", n)

    ctrls = raw.get("controllers")
    if not isinstance(ctrls, list) or not ctrls:
        _fail("controllers", "needs at least one [[controllers]] table "
                             "(label, kind = \"foptsmc\" | \"baseline\")")
    controllers, labels = [], set()
    for i, c in enumerate(ctrls):
        key = f"controllers[{i}]"
        c = dict(_table(c, key))
        _unknown(c, CONTROLLER_KEYS, key)
        kind = c.get("kind", "foptsmc")
        from ..laws import laws as _laws
        if not isinstance(kind, str) or kind not in _laws():
            _fail(f"{key}.kind", f"must be a built-in law ({', '.join(_laws())}), got {kind!r}")
        label = _str(c.get("label", kind), f"{key}.label")
        if label in labels:
            _fail(f"{key}.label", f"{label!r} is used twice")
        labels.add(label)
        params = dict(_table(c.get("params", {}), f"{key}.params"))
        fields = param_fields(kind)
        for k, v in params.items():
            if k not in fields:
                hint = " (the options of issue 9)" if k in ("boundary_layer",
                                                           "error_layer") else ""
                holder = PARAMS_FOR[kind].__name__ if kind in PARAMS_FOR else "table"
                raise SpecError(f"sweep spec: {key}.params.{k}: unknown parameter of "
                                f"{kind}; option {k} needs a foptsmc whose "
                                f"{holder} has it{hint}. Parameters: "
                                f"{', '.join(sorted(fields))}")
            # a number, or one per joint (a per-joint row of a law's table, e.g. m_bar)
            params[k] = [_real(x, f"{key}.params.{k}[{j}]") for j, x in enumerate(v)] \
                if isinstance(v, list) else _real(v, f"{key}.params.{k}")
        entry = {"label": label, "kind": kind, "params": params, "T1": None, "T2": None}
        if ("T1" in c) != ("T2" in c):
            _fail(f"{key}.{'T2' if 'T1' in c else 'T1'}", "T1 and T2 go together")
        if "T1" in c:
            if kind != "foptsmc":
                _fail(f"{key}.T1", "T1/T2 design only FoPtSMC gains")
            entry["T1"] = _real(c["T1"], f"{key}.T1", positive=True)
            entry["T2"] = _real(c["T2"], f"{key}.T2", positive=True)
        controllers.append(entry)

    axes_raw = _table(raw.get("axes", {}), "axes")
    axes = []
    for name, table in axes_raw.items():
        if name == "params" and isinstance(table, dict) and not any(
                k in table for k in (*GRID, *RANDOM)):  # [axes.params.a3]
            for field, sub in table.items():
                axes.append((f"params.{field}", sub, f"axes.params.{field}"))
        else:
            axes.append((ALIASES.get(name, name), table, f"axes.{name}"))
    checked = []
    seen = set()
    for name, table, key in axes:
        if name in seen:
            _fail(key, "given twice")
        seen.add(name)
        if name in run:
            _fail(key, "also set in [run]; give it in one place")
        if name in PLANT_AXES:
            if plant is None:
                _fail(key, f"{name} changes the MuJoCo plant: it needs a [plant] table "
                           "(mujoco = \"panda\" or a file)")
            if name in plant["given"]:
                _fail(key, f"also set in [plant]; give it in one place")
        checked.append(_axis(name, table, key, n, controllers, sweep["mode"]))
    names = {a["name"] for a in checked}
    if {"error_size", "q0_offset"} <= names:
        _fail("axes.q0_offset", "give error_size or q0_offset, not both")
    if {"speed", "qd0"} <= names:
        _fail("axes.qd0", "give speed or qd0, not both")
    if "T1_T2" in names:
        for c in controllers:
            if c["T1"] is not None:
                _fail("axes.T1_T2", f"controller {c['label']!r} fixes T1/T2 already")
    _check_robot_limits(robot, run, checked)
    if sweep["mode"] == "random" and not any(a["how"] in RANDOM for a in checked):
        _fail("sweep.mode", "random mode needs at least one random axis "
                            "(uniform, loguniform or choice)")

    maps = raw.get("maps", [])
    if isinstance(maps, dict):
        maps = [maps]
    if not isinstance(maps, list):
        _fail("maps", "must be a list of [[maps]] tables")
    checked_maps = []
    for i, m in enumerate(maps):
        key = f"maps[{i}]"
        m = dict(_table(m, key))
        _unknown(m, MAP_KEYS, key)
        for k in ("x", "y"):
            if not isinstance(m.get(k), str) or m.get(k) not in names:
                _fail(f"{key}.{k}", f"must name a scalar axis of this spec "
                                    f"({', '.join(sorted(names)) or 'none'}), "
                                    f"got {m.get(k)!r}")
            ax = next(a for a in checked if a["name"] == m[k])
            if ax["kind"] not in ("scalar", "param"):
                _fail(f"{key}.{k}", f"axis {m[k]} is not a scalar")
        if m["x"] == m["y"]:
            _fail(f"{key}.y", "must differ from x")
        m.setdefault("value", "settling_time")
        if not isinstance(m["value"], str) or m["value"] not in MAP_VALUES:
            _fail(f"{key}.value", f"must be one of {', '.join(MAP_VALUES)}")
        if m["value"] == "max_abs_e_after_check" and "smooth_start" not in traj \
                and "check_after" not in sweep:
            _fail(f"{key}.value", "max_abs_e_after_check needs [sweep] check_after or "
                                  "[trajectory] smooth_start")
        m.setdefault("name", f"map_{m['value']}_{m['x']}_{m['y']}")
        _str(m["name"], f"{key}.name")
        checked_maps.append({k: m[k] for k in ("name", "x", "y", "value")})

    runs = count_runs(controllers, checked, sweep)
    if runs > MAX_RUNS:
        _fail("axes", f"the sweep has {runs} runs (controllers x grid x samples); at most "
                      f"{MAX_RUNS}: split it into several sweeps")
    data = {"format": FORMAT, "sweep": sweep, "robot": robot, "n": n, "trajectory": traj,
            "initial": initial, "run": run, "controllers": controllers, "axes": checked,
            "maps": checked_maps}
    if plant is not None:  # only then: the digest of every other spec is unchanged
        plant.pop("given")
        data["plant"] = plant
    _check_params(data)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return Spec(data=json.loads(text), digest=hashlib.sha256(text.encode()).hexdigest())


def _mjcf_source(value, key: str, base: pathlib.Path) -> dict:
    """A shipped MJCF arm's name (``foptsmc.robots.MJCF``), kept as the name, or a file
    path, made absolute, with its SHA-256 (so that the digest follows the file)."""
    from .. import robots as _robots
    if isinstance(value, str) and value in _robots.MJCF:
        return {"mjcf": value}
    p = pathlib.Path(_str(value, key))
    p = p if p.is_absolute() else (base / p)
    data = _file(p, key)
    if data is None:
        _fail(key, f"neither a shipped MJCF arm ({', '.join(sorted(_robots.MJCF))}) nor an "
                   f"existing file: {str(p)[:200]!r}")
    return {"mjcf": str(p.resolve()), "mjcf_sha256": hashlib.sha256(data).hexdigest()}


def mjcf_file(source: dict) -> pathlib.Path:
    """The file of a normalised ``{"mjcf": ...}`` (a shipped arm's name or a path)."""
    from .. import robots as _robots
    name = source["mjcf"]
    return _robots.mjcf_path(name) if name in _robots.MJCF else pathlib.Path(name)


def _plant(table, base: pathlib.Path, n: int) -> dict | None:
    """The normalised [plant] table (None without one): MuJoCo as every run's plant, a
    variant of ``mujoco`` (a shipped MJCF arm or a file) with ``frictionloss`` (N m, every
    joint; default 0) and a point ``payload`` (kg, default 0) at ``payload_pos`` (m, in
    ``payload_body``'s frame, default the last body) -- :func:`foptsmc.mujoco_variant.
    write_variant` -- integrated at ``timestep`` (s; default the file's).  The controller
    never knows the variant."""
    if table is None:
        return None
    table = dict(_table(table, "plant"))
    _unknown(table, PLANT_KEYS, "plant")
    if "mujoco" not in table:
        _fail("plant.mujoco", "missing: a shipped MJCF arm (e.g. \"panda\") or a file")
    out = _mjcf_source(table["mujoco"], "plant.mujoco", base)
    out = {"mujoco": out["mjcf"], **({"mujoco_sha256": out["mjcf_sha256"]}
                                    if "mjcf_sha256" in out else {})}
    out["given"] = sorted(k for k in ("frictionloss", "payload") if k in table)
    for k in ("frictionloss", "payload"):
        out[k] = _real(table.get(k, 0.0), f"plant.{k}", nonneg=True)
    pos = table.get("payload_pos", [0.0, 0.0, 0.0])
    if not (isinstance(pos, list) and len(pos) == 3):
        _fail("plant.payload_pos", f"needs [x, y, z] (m), got {_show(pos)}")
    out["payload_pos"] = [_real(v, f"plant.payload_pos[{i}]") for i, v in enumerate(pos)]
    out["payload_body"] = None if "payload_body" not in table else _str(
        table["payload_body"], "plant.payload_body")
    out["timestep"] = None if "timestep" not in table else _real(
        table["timestep"], "plant.timestep", positive=True)
    return out


def _check_robot_limits(robot: dict, run: dict, axes: list[dict]) -> None:
    """``torque_limit = "robot"`` (or ``torque_limit_scale`` without limits, a factor on
    the robot's) needs a robot that has limits: refused here, not in a worker."""
    names = {a["name"]: a for a in axes}
    key = None
    if run.get("torque_limit") == "robot":
        key = "run.torque_limit"
    elif "torque_limit" in names and "robot" in names["torque_limit"].get("values", []):
        key = "axes.torque_limit"
    elif "torque_limit_scale" in names and "torque_limit" not in run \
            and "torque_limit" not in names:
        key = "axes.torque_limit_scale"
    if key is None:
        return
    from .run import load_robot
    r = load_robot(robot)
    if r.torque_limit is None:
        _fail(key, f"needs the robot's own torque limits, and {r.name} has none; give "
                   "torque_limit as numbers (N m)")


def run_table(options) -> dict:
    """The ``[run]`` table of a :class:`foptsmc.LoopOptions`: its options a spec can hold
    (dt, t_final, substeps, torque_limit, disturbance_scale, noise_std, quantization); the
    others are refused with the reason (a sweep draws each run's seed from
    ``[sweep] seed``, computes metrics from every sample, and names its robot itself)."""
    from ..loop_options import LoopOptions
    if not isinstance(options, LoopOptions):
        raise SpecError(f"sweep spec: run: options must be a foptsmc.LoopOptions, got "
                        f"{type(options).__name__}")
    default = LoopOptions()
    for name, why in (("seed", "each run's seed comes from [sweep] seed"),
                      ("log_every", "every run's metrics are computed from all samples"),
                      ("plant", "not a [run] option of a sweep"),
                      ("fractional", "not a [run] option of a sweep")):
        if getattr(options, name) is not getattr(default, name) and \
                getattr(options, name) != getattr(default, name):
            _fail(f"run.{name}", f"cannot come from LoopOptions: {why}")
    table = {"t_final": options.t_final, "dt": options.dt}
    if options.substeps != 1:
        table["substeps"] = options.substeps
    if options.disturbance_scale != 1.0:
        table["disturbance_scale"] = options.disturbance_scale
    for name in ("torque_limit", "quantization"):
        v = getattr(options, name)
        if v is not None:
            table[name] = v if isinstance(v, str) else np.asarray(v, float).tolist()
    noise = options.noise_std
    if isinstance(noise, tuple) and len(noise) == 2:
        table["noise_std"] = [float(noise[0]), float(noise[1])]
    elif np.ndim(noise) != 0:
        _fail("run.noise_std", "a sweep takes a number or [std_q, std_qd], not per-joint "
                               "noise")
    elif float(noise) != 0.0:
        table["noise_std"] = float(noise)
    return table


def count_runs(controllers: list[dict], axes: list[dict], sweep: dict) -> int:
    """Runs of a sweep, from its sizes alone (exact integers, nothing allocated)."""
    reps = max(sweep["samples"], 1) if sweep["mode"] == "random" else 1
    total = 0
    for c in controllers:
        combos = 1
        for ax in axes:
            if ax["how"] == "values" and _applies(ax, c):
                combos *= len(ax["values"])
        total += combos * reps
    return total


def controller_params(controller: dict, n: int, overrides: dict | None = None,
                      times: tuple[float, float] | None = None):
    """The parameter object of a controller: its params, axis ``overrides`` and (FoPtSMC)
    gains from (T1, T2) -- the controller's own or an axis value ``times``."""
    from ..params import gains_for_settling_time
    values = dict(controller["params"])
    values.update(overrides or {})
    t1t2 = times if times is not None else (
        (controller["T1"], controller["T2"]) if controller["T1"] is not None else None)
    if controller["kind"] == "foptsmc" and t1t2 is not None:
        for k in ("a1", "a2", "b1", "b2"):
            values.pop(k, None)
        return gains_for_settling_time(t1t2[0], t1t2[1], n=n, **values)
    if controller["kind"] in PARAMS_FOR:
        return PARAMS_FOR[controller["kind"]](**values)
    from ..controller import checked_params  # any other law: its table's names, checked in C
    return checked_params(controller["kind"], values)


def _check_params(data: dict) -> None:
    """Every controller with each axis value on its own: parameters accepted by the C
    check and gains finite -- so that a bad value is refused before any run."""
    n = data["n"]
    for c in data["controllers"]:
        fields = param_fields(c["kind"])
        cases = [({}, None, f"controllers {c['label']!r}")]
        for ax in data["axes"]:
            vals = ax.get("values") or [ax.get("low"), ax.get("high")]
            if ax["kind"] == "param" and ax["name"][7:] in fields:
                cases += [({ax["name"][7:]: v}, None, f"axes.{ax['name']} = {v!r}")
                          for v in vals]
            if ax["name"] == "T1_T2" and c["kind"] == "foptsmc" and "values" in ax:
                cases += [({}, tuple(v), f"axes.T1_T2 = {v!r}") for v in ax["values"]]
        for overrides, times, where in cases:
            try:
                controller_params(c, n, overrides, times)
            except (ValueError, TypeError) as exc:
                raise SpecError(f"sweep spec: {where} (controller {c['label']!r}): "
                                f"{exc}") from None


# --- expansion ---------------------------------------------------------------------------
@dataclasses.dataclass
class Plan:
    """Every run of a sweep, as columns of length ``runs`` (run index = row number).

    ``columns``: ``controller`` (index into the spec's controllers), ``sample`` (random
    mode: the draw; -1 otherwise), and one column per axis -- (runs,) floats, (runs, n)
    for vector axes, (runs, 2) for T1_T2 and noise pairs; NaN where an axis does not apply
    to a run's controller.
    """

    spec: Spec
    columns: dict

    @property
    def runs(self) -> int:
        return len(self.columns["controller"])

    @property
    def batches(self) -> int:
        return -(-self.runs // self.spec.batch_size)

    def batch(self, b: int) -> dict:
        """The columns of batch ``b`` (runs b*batch_size ... )."""
        lo = b * self.spec.batch_size
        hi = min(lo + self.spec.batch_size, self.runs)
        return {k: v[lo:hi] for k, v in self.columns.items()} | {
            "run": np.arange(lo, hi, dtype=np.int64)}


def _width(ax: dict, n: int) -> int:
    if ax["kind"] == "vector":
        return n
    if ax["kind"] == "pair":
        return 2
    if ax["kind"] == "noise":
        return 2
    return 1


def _as_row(ax: dict, v, n: int, spec_data: dict) -> np.ndarray:
    if ax["name"] == "torque_limit" and v == "robot":
        from .run import load_robot
        v = list(load_robot(spec_data["robot"]).torque_limit)
    if ax["kind"] == "noise" and not isinstance(v, list):
        v = [v, v]
    return np.atleast_1d(np.asarray(v, dtype=float))


def _applies(ax: dict, controller: dict) -> bool:
    if ax["kind"] == "param":
        return ax["name"][7:] in param_fields(controller["kind"])
    if ax["name"] == "T1_T2":
        return controller["kind"] == "foptsmc"
    return True


def expand(spec: Spec) -> Plan:
    """All runs: controllers (in order) x the grid of the axes (in spec order, last
    fastest) x the random samples (random mode).  Random axes are drawn here, once, in
    spec order, each as ``rng.uniform(low, high, size=(samples, width))`` (log-uniform:
    exp of that in log space; choice: ``rng.integers``) from ``default_rng(seed)``."""
    d = spec.data
    n = d["n"]
    runs = count_runs(d["controllers"], d["axes"], d["sweep"])
    if runs > MAX_RUNS:  # a Spec made by hand, not by load()
        _fail("axes", f"the sweep has {runs} runs; at most {MAX_RUNS}")
    rng = np.random.default_rng(d["sweep"]["seed"])
    samples = d["sweep"]["samples"] if d["sweep"]["mode"] == "random" else 0
    drawn = {}
    for ax in d["axes"]:
        w = _width(ax, n)
        if ax["how"] in ("uniform", "loguniform"):
            lo, hi = np.asarray(ax["low"], float), np.asarray(ax["high"], float)
            shape = (samples, n) if ax["kind"] == "vector" else (samples,)
            if ax["how"] == "uniform":
                x = rng.uniform(lo, hi, size=shape)
            else:
                x = np.exp(rng.uniform(np.log(lo), np.log(hi), size=shape))
            drawn[ax["name"]] = x.reshape(samples, w)
        elif ax["how"] == "choice":
            idx = rng.integers(0, len(ax["values"]), size=samples)
            table = np.stack([_as_row(ax, v, n, d) for v in ax["values"]])
            drawn[ax["name"]] = table[idx]
    grid_axes = [ax for ax in d["axes"] if ax["how"] == "values"]
    tables = {ax["name"]: np.stack([_as_row(ax, v, n, d) for v in ax["values"]])
              for ax in grid_axes}
    parts = {ax["name"]: [] for ax in d["axes"]}
    ctrl, sample = [], []
    for ci, c in enumerate(d["controllers"]):
        mine = [ax for ax in grid_axes if _applies(ax, c)]
        combos = list(itertools.product(*(range(len(ax["values"])) for ax in mine)))
        reps = max(samples, 1)
        count = len(combos) * reps
        ctrl.append(np.full(count, ci, dtype=np.int64))
        sample.append(np.tile(np.arange(reps), len(combos)) if samples
                      else np.full(count, -1, dtype=np.int64))
        idx = np.array(combos, dtype=np.int64).reshape(len(combos), len(mine))
        for j, ax in enumerate(mine):
            parts[ax["name"]].append(np.repeat(tables[ax["name"]][idx[:, j]], reps, axis=0))
        for ax in d["axes"]:
            w = _width(ax, n)
            if ax["how"] == "values" and ax in mine:
                continue
            if ax["name"] in drawn and _applies(ax, c):
                parts[ax["name"]].append(np.tile(drawn[ax["name"]], (len(combos), 1)))
            else:
                parts[ax["name"]].append(np.full((count, w), np.nan))
    columns = {"controller": np.concatenate(ctrl), "sample": np.concatenate(sample)}
    for ax in d["axes"]:
        col = np.concatenate(parts[ax["name"]], axis=0)
        columns[ax["name"]] = col[:, 0] if col.shape[1] == 1 and ax["kind"] != "vector" \
            else col
    return Plan(spec=spec, columns=columns)
