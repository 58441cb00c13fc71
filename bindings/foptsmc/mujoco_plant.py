"""MuJoCo as the plant: ``simulate(robot=..., plant=MujocoPlant(path))`` and ``Loop``.

The closed loop runs in C: libfoptsmc's loop (``fop_loop_run_ops``, the same loop core as
every C loop: torque limits, noise, quantisation, decimated logs, chunks) calls the MuJoCo
plant of ``libfoptsmc_mujoco`` (``native/fop_mujoco_plant.c``) once per sample, which
applies the torque and calls ``mj_step`` dt / timestep times.  No Python runs per step.
The library is compiled on first use against the ``mujoco`` wheel's ``libmujoco`` and
headers (``pip install 'foptsmc[mujoco]'``) and cached like every compiled library
(:mod:`foptsmc.cache`: verified before ``dlopen``, rebuilt once if bad), keyed by its
source, the runtime header, MuJoCo's header and the compile command.

**The file as downloaded.**  The plant reads the file with :mod:`symbolic.mjcf_file`, the
module ``Robot.from_mjcf`` reads it with, and edits a copy in memory (``mujoco.MjSpec``;
the user's file is never changed):

* *motor* actuators on the controller's joints carry the torque: ctrl = tau / (gain gear),
  so the file's ``forcerange``, ``ctrlrange`` and the joint's ``actuatorfrcrange`` clamp it
  as the drive would;
* *servo* actuators on them (position, velocity, any with a bias: a hidden PD at ctrl = 0)
  are deleted and the torque of those joints goes to ``qfrc_applied``;
* joints outside the chain (a gripper's fingers) are welded at their reference position,
  as the model welds them, with their actuators, tendons and equality constraints;
* keyframes and sensors are removed (the loop sets the initial state); the rest of the
  file (options, contacts, bodies, joint terms, gravcomp) is MuJoCo's, untouched.

What was done is in ``MujocoPlant.arm.summary()`` and the run's ``options["mujoco"]``
(``foptsmc run`` prints it).  What cannot be modelled is refused, naming the element.

The file's integrator and timestep are MuJoCo's to choose (``timestep=`` replaces the
file's), and are reported in the results (``run.options["mujoco"]``).
"""
from __future__ import annotations

import importlib.util
import pathlib

import cffi

from . import cache, robot_build
from ._ffi import ffi
from .errors import FoptsmcError, InvalidInputError

_SOURCE = pathlib.Path(__file__).resolve().parent / "native" / "fop_mujoco_plant.c"
_CDEF = """
typedef struct fop_mujoco_plant fop_mujoco_plant;
int fop_mujoco_plant_create(const char *path, int nq, const char *const *joint_names,
                            double dt, double timestep, fop_mujoco_plant **out, char *err,
                            int err_len);
int fop_mujoco_plant_create_model(const void *model, int nq, const char *const *joint_names,
                                  const int *actuator, const double *ctrl_per_torque,
                                  double dt, double timestep, fop_mujoco_plant **out,
                                  char *err, int err_len);
const fop_plant_ops *fop_mujoco_plant_ops(const fop_mujoco_plant *p);
double fop_mujoco_plant_timestep(const fop_mujoco_plant *p);
int fop_mujoco_plant_integrator(const fop_mujoco_plant *p);
int fop_mujoco_plant_steps(const fop_mujoco_plant *p);
const char *fop_mujoco_version(void);
double fop_mujoco_plant_bench(fop_mujoco_plant *p, const double *q0, const double *qd0,
                              const double *tau, long long n);
void fop_mujoco_plant_destroy(fop_mujoco_plant *p);
"""
_LIB = None


def _mujoco_dir() -> pathlib.Path:
    spec = importlib.util.find_spec("mujoco")
    if spec is None or not spec.submodule_search_locations:
        raise FoptsmcError("MuJoCo as the plant needs the mujoco package: "
                           "pip install 'foptsmc[mujoco]'")
    return pathlib.Path(list(spec.submodule_search_locations)[0])


def _libmujoco(root: pathlib.Path) -> pathlib.Path:
    found = sorted(root.glob("libmujoco.so*"))
    if not found or not (root / "include" / "mujoco" / "mujoco.h").is_file():
        raise FoptsmcError(f"the mujoco package at {root} has no libmujoco.so or "
                           "include/mujoco/mujoco.h")
    return found[0]


def _entry():
    """(cache entry, compile command without its output file) of libfoptsmc_mujoco.so: the
    key holds the source, the runtime header, libmujoco (its path and bytes' size and
    SHA-256 prefix are in its folder's name and content) and the compile command itself
    (``$CC`` split as shell words), nothing else."""
    root = _mujoco_dir()
    libmujoco = _libmujoco(root)
    cc = cache.c_compiler()
    cmd = cc + ["-O2", "-std=c11", "-shared", "-fPIC", "-Wall",
                "-I", str(robot_build.header_path().parent), "-I", str(root / "include"),
                str(_SOURCE), str(libmujoco), f"-Wl,-rpath,{root}", "-lm"]
    key, inputs = cache.key_of({
        "source": _SOURCE.read_bytes(), "header": robot_build.header_path().read_bytes(),
        "mujoco header": (root / "include" / "mujoco" / "mujoco.h").read_bytes(),
        "command": "\0".join(cmd)})
    entry = cache.Entry(kind="mujoco", name="mujoco", stem="plant", key=key,
                        library="libfoptsmc_mujoco.so", what="MuJoCo plant", inputs=inputs)
    return entry, cmd


def _build_into(cmd):
    def build(tmp: pathlib.Path):
        cache.run(cmd + ["-o", str(tmp / "libfoptsmc_mujoco.so")], tmp,
                  "compiling the MuJoCo plant")
    return build


def library_path() -> pathlib.Path:
    """libfoptsmc_mujoco.so, compiled on first use and cached (:mod:`foptsmc.cache`:
    verified before use, rebuilt once if bad)."""
    entry, cmd = _entry()
    return cache.ensure(entry, _build_into(cmd))


def _library():
    global _LIB
    if _LIB is None:
        entry, cmd = _entry()

        def open_library(path, record):
            # An FFI of its own (the package's is out-of-line and cannot be included): the
            # plant ops pass to the loop as an address.
            mffi = cffi.FFI()
            mffi.cdef("typedef struct fop_plant_ops fop_plant_ops;" + _CDEF)
            mlib = mffi.dlopen(str(path))
            mlib.fop_mujoco_version  # a library without the plant's symbols: AttributeError
            return mffi, mlib

        _LIB = cache.load(entry, _build_into(cmd), open_library)
    return _LIB


def _symbolic_file():
    """symbolic.mjcf_file (MuJoCo and numpy only: no CasADi needed)."""
    try:
        return importlib.import_module("foptsmc.symbolic.mjcf_file")
    except ModuleNotFoundError:  # a source tree: symbolic/ beside bindings/
        return importlib.import_module("symbolic.mjcf_file")


def plant_model(path, joints=None):
    """``(mjModel, ArmFile, actuator ids, ctrl per torque)``: the file at ``path`` as the
    plant of the chain ``joints`` (default: every hinge joint), edited as the module
    docstring says; InvalidInputError naming what cannot be modelled."""
    mujoco = _mujoco_module()
    mf = _symbolic_file()
    try:
        _, arm = mf.read_arm(path, joints)
        spec = mujoco.MjSpec.from_file(str(path))
    except mf.MJCFError as exc:
        raise InvalidInputError(f"MuJoCo plant {pathlib.Path(path).name}: {exc}") from None
    except Exception as exc:
        raise InvalidInputError(f"MuJoCo cannot load {str(path)!r}: {exc}") from None
    welded = set(arm.welded)
    servo = {a.index for a in arm.actuators if a.kind == "servo"}
    dropped = set(arm.dropped_actuators)
    actuators = list(spec.actuators)
    kept = []
    for index, act in enumerate(actuators):
        name = act.name or f"actuator_{index}"
        if index in servo or name in dropped:
            spec.delete(act)
        else:
            kept.append(index)
    for eq in list(spec.equalities):
        if eq.name in arm.dropped_equalities or not eq.name:
            spec.delete(eq)
    for tendon in list(spec.tendons):  # tendons of welded joints only (read_arm refused others)
        spec.delete(tendon)
    for sensor in list(spec.sensors):
        spec.delete(sensor)
    for key in list(spec.keys):
        spec.delete(key)
    for joint in list(spec.joints):
        if joint.name in welded:
            spec.delete(joint)
    try:
        model = spec.compile()
    except Exception as exc:
        raise InvalidInputError(f"MuJoCo plant {pathlib.Path(path).name}: the file with "
                                f"{', '.join(sorted(welded)) or 'no joint'} welded and its "
                                f"servos off does not compile: {exc}") from None
    new_index = {old: new for new, old in enumerate(kept)}
    motors = arm.motors
    act_ids = [new_index[motors[i].index] if i in motors else -1 for i in range(len(arm.chain))]
    ctrl = [1.0 / motors[i].scale if i in motors else 0.0 for i in range(len(arm.chain))]
    return model, arm, act_ids, ctrl


def _mujoco_module():
    try:
        import mujoco
    except ImportError:
        raise FoptsmcError("MuJoCo as the plant needs the mujoco package: "
                           "pip install 'foptsmc[mujoco]'") from None
    return mujoco


class MujocoPlant:
    """A MuJoCo model (MJCF or URDF file, as downloaded) as the plant of a closed loop.

    ``MujocoPlant(path, timestep=None, joints=None)``: the file's timestep and integrator
    (``timestep``: replace the file's); ``joints``: the chain (default: every hinge joint,
    as ``Robot.from_mjcf``).  Pass it as ``simulate(plant=...)`` or ``Loop(plant=...)``;
    the controller's model comes from ``robot=`` (default in the CLI: the MJCF's own,
    ``Robot.from_mjcf(path)``).  What the plant does with the file's actuators, fingers and
    keyframes: the module docstring; :attr:`arm` and :meth:`summary` say it for this file."""

    def __init__(self, path, timestep: float | None = None, joints=None):
        if not isinstance(path, (str, pathlib.Path)):
            raise InvalidInputError(f"MujocoPlant needs a file path, got {type(path).__name__}")
        p = pathlib.Path(path)
        try:
            found = p.is_file()
        except (OSError, ValueError) as exc:  # a name beyond NAME_MAX, a NUL
            raise InvalidInputError(f"cannot read MuJoCo model file {str(p)[:200]!r}: "
                                    f"{getattr(exc, 'strerror', None) or exc}") from None
        if not found:
            raise InvalidInputError(f"MuJoCo model file {str(p)[:200]!r} does not exist")
        if timestep is not None:
            from .arrays import real_scalar
            timestep = real_scalar(timestep, "timestep")
            if not (timestep > 0 and timestep < float("inf")):
                raise InvalidInputError(f"timestep = {timestep!r} must be > 0 and finite (s)")
        self.path = p
        self.timestep = timestep
        mujoco = _mujoco_module()
        self._chain = None if joints is None else tuple(
            [joints] if isinstance(joints, str) else joints)
        self._model, self.arm, self._actuators, self._ctrl = plant_model(p, self._chain)
        self.joint_names = self.arm.chain
        self.n = len(self.arm.chain)
        self.name = f"mujoco:{p.name}"
        self.integrator = self.arm.integrator
        self.file_timestep = self.arm.timestep
        self.mujoco_version = mujoco.__version__
        self.has_uncertainty = False

    def summary(self) -> list[str]:
        """What the plant did with the file's elements (one line each)."""
        return self.arm.summary()

    def create(self, robot, dt: float):
        """(cdata fop_mujoco_plant*, owned by the GC, info dict) for ``robot``'s joints at
        controller period ``dt``; InvalidInputError naming what differs."""
        mffi, mlib = _library()
        if self._chain is None and tuple(robot.joint_names) != self.arm.chain \
                and set(robot.joint_names) <= set(self.arm.chain) | set(self.arm.welded):
            # the controller's robot is another chain of the file (Robot.from_mjcf(path,
            # joints=...)): the plant welds the joints outside that chain
            self._model, self.arm, self._actuators, self._ctrl = plant_model(
                self.path, tuple(robot.joint_names))
            self.joint_names, self.n = self.arm.chain, len(self.arm.chain)
        names = [mffi.new("char[]", name.encode()) for name in robot.joint_names]
        array = mffi.new("const char *[]", names)
        out = mffi.new("fop_mujoco_plant **")
        err = mffi.new("char[]", 1024)
        if robot.n != self.n:
            raise InvalidInputError(
                f"MuJoCo plant {self.path.name} for robot {robot.name}: the MuJoCo model has "
                f"{self.n} joints in its chain ({', '.join(self.arm.chain)}); the "
                f"controller's robot has {robot.n} ({', '.join(robot.joint_names)})")
        acts = mffi.new("int[]", self._actuators)
        ctrl = mffi.new("double[]", self._ctrl)
        status = mlib.fop_mujoco_plant_create_model(
            mffi.cast("const void *", self._model._address), robot.n, array, acts, ctrl, dt,
            self.timestep or 0.0, out, err, 1024)
        if status != 0:
            raise InvalidInputError(f"MuJoCo plant {self.path.name} for robot {robot.name}: "
                                    f"{mffi.string(err).decode(errors='replace')}")
        ptr = mffi.gc(out[0], mlib.fop_mujoco_plant_destroy)
        info = {"file": str(self.path), "timestep": float(mlib.fop_mujoco_plant_timestep(ptr)),
                "integrator": self.integrator,
                "steps_per_sample": int(mlib.fop_mujoco_plant_steps(ptr)),
                "version": mffi.string(mlib.fop_mujoco_version()).decode(),
                "motors": [a.name for a in self.arm.actuators if a.kind == "motor"],
                "servos_off": list(self.arm.servos_off),
                "welded": list(self.arm.welded),
                "notes": self.summary()}
        return ptr, info

    @staticmethod
    def ops(ptr):
        """The fop_plant_ops* of a created plant (for fop_loop_run_ops)."""
        mffi, mlib = _library()
        address = int(mffi.cast("uintptr_t", mlib.fop_mujoco_plant_ops(ptr)))
        return ffi.cast("const fop_plant_ops *", address)

    @staticmethod
    def bench(ptr, q0, qd0, tau, n: int) -> float:
        """Mean ns of one controller period of mj_step alone (see fop_mujoco_plant_bench)."""
        import numpy as np
        mffi, mlib = _library()
        arrays = [np.ascontiguousarray(v, dtype=float) for v in (q0, qd0, tau)]
        ptrs = [mffi.cast("double *", a.ctypes.data) for a in arrays]
        return float(mlib.fop_mujoco_plant_bench(ptr, *ptrs, int(n)))

    def __repr__(self) -> str:
        return f"MujocoPlant({str(self.path)!r})"


__all__ = ["MujocoPlant", "library_path", "plant_model"]
