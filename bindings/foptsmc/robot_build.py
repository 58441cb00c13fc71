"""Generated robot libraries: written by :mod:`symbolic.package`, compiled with CMake, cached.

``Robot.from_urdf`` calls :func:`library_for`: the robot's C project is generated and built
(Release: the same ``-O3 -DNDEBUG`` as the runtime) once, under a per-user cache folder,
keyed by a hash of everything that determines it -- the URDF's bytes, the options, the
CasADi and foptsmc versions and the sources of ``symbolic/`` -- so a second call, in any
process, loads the library without recompiling.  The cache folder is
``$FOPTSMC_CACHE_DIR``, else ``$XDG_CACHE_HOME/foptsmc``, else ``~/.cache/foptsmc``.  A
build goes to a temporary folder renamed into place, so concurrent processes (sweep
workers) never see half a library.
"""
from __future__ import annotations

import hashlib
import importlib.resources
import os
import pathlib
import shutil
import subprocess
import tempfile

from .errors import FoptsmcError


def _symbolic_package():
    """symbolic.package, imported on first use (it loads CasADi)."""
    from . import _extras
    return _extras.symbolic("package", "building a URDF robot's C code")


def cache_root() -> pathlib.Path:
    env = os.environ.get("FOPTSMC_CACHE_DIR")
    if env:
        return pathlib.Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = pathlib.Path(xdg) if xdg else pathlib.Path.home() / ".cache"
    return base / "foptsmc"


def runtime_dir() -> pathlib.Path:
    """Folder of the installed runtime library (libfoptsmc.so) and include/foptsmc.h."""
    return pathlib.Path(str(importlib.resources.files("foptsmc")))


def header_path() -> pathlib.Path:
    return runtime_dir() / "include" / "foptsmc.h"


def _version() -> str:
    from . import __version__
    return __version__


def _symbolic_digest() -> str:
    """Hash of the symbolic sources and templates that generate robot code."""
    root = pathlib.Path(_symbolic_package().__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(root.glob("*.py")) + sorted((root / "templates").glob("*.in")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def cache_key(source: bytes, options: dict) -> str:
    """SHA-256 (first 20 hex digits) of a robot's inputs."""
    from . import _extras
    ca = _extras.require("casadi", "building a URDF robot's C code")

    from importlib.metadata import PackageNotFoundError, version

    def dist(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "none"

    # Everything that shapes the library: the inputs, the generators (CasADi, adam and its
    # URDF parser, foptsmc's symbolic sources and templates, the runtime header) and the
    # compiler the build picks up from the environment.
    toolchain = repr([dist("adam-robotics"), dist("urdf_parser_py"),
                      os.environ.get("CC", ""), os.environ.get("CFLAGS", "")])
    h = hashlib.sha256()
    for part in (source, repr(sorted(options.items())).encode(), ca.__version__.encode(),
                 _version().encode(), _symbolic_digest().encode(), header_path().read_bytes(),
                 toolchain.encode()):
        h.update(hashlib.sha256(part).digest())
    return h.hexdigest()[:20]


def _cmake() -> str:
    exe = shutil.which("cmake")
    if exe is None:
        raise FoptsmcError("building a robot library needs CMake (>= 3.18) on PATH: "
                           "install it, e.g. 'apt-get install cmake'")
    return exe


def _run(cmd: list[str], cwd: pathlib.Path, what: str) -> None:
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True)
    if proc.returncode != 0:
        tail = "\n".join(proc.stdout.strip().splitlines()[-30:])
        raise FoptsmcError(f"{what} failed (exit {proc.returncode}): {' '.join(cmd)}\n{tail}")


def library_file(name: str) -> str:
    return f"libfoptsmc_robot_{name}.so"


def library_for(model, key: str) -> pathlib.Path:
    """Path of the compiled robot library of ``model`` for cache key ``key``, building it
    if the cache does not hold it."""
    root = cache_root() / "robots"
    final = root / f"{model.name}-{key}"
    lib = final / "build" / library_file(model.name)
    if lib.is_file():
        return lib
    root.mkdir(parents=True, exist_ok=True)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{model.name}-", dir=root))
    try:
        src = tmp / "src"
        _symbolic_package().write(model, src, header=header_path(), version=_version(), key=key,
                       runtime_hint=str(runtime_dir()))
        cmake = _cmake()
        _run([cmake, "-S", str(src), "-B", str(tmp / "build"), "-DCMAKE_BUILD_TYPE=Release",
              "-DFOPTSMC_ROBOT_EXAMPLE=OFF"], tmp, f"configuring robot {model.name}")
        _run([cmake, "--build", str(tmp / "build"), "--target", f"foptsmc_robot_{model.name}"],
             tmp, f"compiling robot {model.name}")
        try:
            os.rename(tmp, final)
        except OSError:
            if lib.is_file():  # another process's finished build: use it
                return lib
            # A stale folder without its library (partly deleted): replace it once.
            shutil.rmtree(final, ignore_errors=True)
            try:
                os.rename(tmp, final)
            except OSError as exc:
                raise FoptsmcError(f"cannot store the robot library in {final}: {exc}") \
                    from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return lib
