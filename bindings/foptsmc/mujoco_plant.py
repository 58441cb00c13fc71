"""MuJoCo as the plant: ``simulate(robot=..., plant=MujocoPlant(path))`` and ``Loop``.

The closed loop runs in C: libfoptsmc's loop (``fop_loop_run_ops``, the same loop core as
every C loop: torque limits, noise, quantisation, decimated logs, chunks) calls the MuJoCo
plant of ``libfoptsmc_mujoco`` (``native/fop_mujoco_plant.c``) once per sample, which
writes the applied torque to ``qfrc_applied`` and calls ``mj_step`` dt / timestep times.
No Python runs per step.  The library is compiled on first use against the ``mujoco``
wheel's ``libmujoco`` and headers (``pip install 'foptsmc[mujoco]'``) and cached like every
compiled library (:mod:`foptsmc.cache`: verified before ``dlopen``, rebuilt once if bad),
keyed by its source, the runtime header, MuJoCo's header and the compile command.

The file's integrator and timestep are MuJoCo's to choose (the user's file; ``timestep=``
replaces the file's), and are reported in the results (``run.options["mujoco"]``).  The
file's joints must be the controller robot's joints in its order, with no other degrees of
freedom; otherwise the plant refuses, naming the difference.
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


class MujocoPlant:
    """A MuJoCo model (MJCF or URDF file) as the plant of a closed loop.

    ``MujocoPlant(path, timestep=None)``: the file's timestep and integrator (``timestep``:
    replace the file's).  Pass it as ``simulate(plant=...)`` or ``Loop(plant=...)``; the
    controller's model comes from ``robot=`` (default in the CLI: the MJCF's own,
    ``Robot.from_mjcf(path)``)."""

    def __init__(self, path, timestep: float | None = None):
        if not isinstance(path, (str, pathlib.Path)):
            raise InvalidInputError(f"MujocoPlant needs a file path, got {type(path).__name__}")
        p = pathlib.Path(path)
        if not p.is_file():
            raise InvalidInputError(f"MuJoCo model file {str(p)!r} does not exist")
        if timestep is not None:
            from .arrays import real_scalar
            timestep = real_scalar(timestep, "timestep")
            if not timestep > 0:
                raise InvalidInputError(f"timestep = {timestep!r} must be > 0 (s)")
        self.path = p
        self.timestep = timestep
        try:
            import mujoco
        except ImportError:
            raise FoptsmcError("MuJoCo as the plant needs the mujoco package: "
                               "pip install 'foptsmc[mujoco]'") from None
        try:
            model = mujoco.MjModel.from_xml_path(str(p))
        except Exception as exc:
            raise InvalidInputError(f"MuJoCo cannot load {str(p)!r}: {exc}") from None
        self.joint_names = tuple(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or ""
                                 for j in range(model.njnt))
        self.n = int(model.nv)
        self.name = f"mujoco:{p.name}"
        self.integrator = mujoco.mjtIntegrator(int(model.opt.integrator)).name
        self.file_timestep = float(model.opt.timestep)
        self.mujoco_version = mujoco.__version__
        self.has_uncertainty = False

    def create(self, robot, dt: float):
        """(cdata fop_mujoco_plant*, owned by the GC, info dict) for ``robot``'s joints at
        controller period ``dt``; InvalidInputError naming what differs."""
        mffi, mlib = _library()
        names = [mffi.new("char[]", name.encode()) for name in robot.joint_names]
        array = mffi.new("const char *[]", names)
        out = mffi.new("fop_mujoco_plant **")
        err = mffi.new("char[]", 1024)
        status = mlib.fop_mujoco_plant_create(str(self.path).encode(), robot.n, array, dt,
                                              self.timestep or 0.0, out, err, 1024)
        if status != 0:
            raise InvalidInputError(f"MuJoCo plant {self.path.name} for robot {robot.name}: "
                                    f"{mffi.string(err).decode(errors='replace')}")
        ptr = mffi.gc(out[0], mlib.fop_mujoco_plant_destroy)
        info = {"file": str(self.path), "timestep": float(mlib.fop_mujoco_plant_timestep(ptr)),
                "integrator": self.integrator,
                "steps_per_sample": int(mlib.fop_mujoco_plant_steps(ptr)),
                "version": mffi.string(mlib.fop_mujoco_version()).decode()}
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


__all__ = ["MujocoPlant", "library_path"]
