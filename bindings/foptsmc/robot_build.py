"""Generated robot libraries: written by :mod:`symbolic.package`, compiled with CMake, cached.

``Robot.from_urdf`` calls :func:`library_for`: the robot's C project is generated and built
(Release: the same ``-O3 -DNDEBUG`` as the runtime) once, under a per-user cache folder,
keyed by a hash of everything that determines it -- the URDF's bytes, the options, the
CasADi and foptsmc versions and the sources of ``symbolic/`` -- so a second call, in any
process, loads the library without recompiling.  The cache folder is
``$FOPTSMC_CACHE_DIR``, else ``$XDG_CACHE_HOME/foptsmc``, else ``~/.cache/foptsmc``; each
must be an absolute path (a relative one, or an empty ``HOME``, is refused with a message,
as is a folder that cannot be written when a build is needed).  A build goes to a
temporary folder renamed into place, so concurrent processes (sweep workers) never see
half a library.

A cache that heals: each build records the SHA-256 and size of its library
(``library.json`` beside ``build/``).  :func:`load` checks the file against that record
before ``dlopen`` (a truncated library would otherwise kill the process with SIGBUS, and a
garbage or foreign one fail obscurely), then that the descriptor it exports is the one
recorded.  A library that fails either check is moved aside and rebuilt once (atomically,
as a first build); if the rebuilt one fails too, :class:`~foptsmc.FoptsmcError` names the
library's path and the loader's error.

A build says so: one line on stderr when it starts (``foptsmc: compiling robot X (first use,
cached in ...)``) and one when it is done, with the time it took; ``FOPTSMC_QUIET=1`` in the
environment silences both.  (The built-in PUMA 560, UR5 and Panda are compiled into the
library and never built here.)
"""
from __future__ import annotations

import functools
import hashlib
import importlib.resources
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

from .errors import FoptsmcError


def _symbolic_package():
    """symbolic.package, imported on first use (it loads CasADi)."""
    from . import _extras
    return _extras.symbolic("package", "building a URDF robot's C code")


def cache_root() -> pathlib.Path:
    """The cache folder (see the module docstring); FoptsmcError if the environment makes
    it a relative path (``$FOPTSMC_CACHE_DIR`` or ``$XDG_CACHE_HOME`` relative, ``HOME``
    empty or relative)."""
    env = os.environ.get("FOPTSMC_CACHE_DIR")
    if env:
        path = pathlib.Path(env)
        if not path.is_absolute():
            raise FoptsmcError(f"FOPTSMC_CACHE_DIR={env!r} is not an absolute path: the robot "
                               "cache would move with the current folder; set an absolute "
                               "path")
        return path
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        base = pathlib.Path(xdg)
        if not base.is_absolute():
            raise FoptsmcError(f"XDG_CACHE_HOME={xdg!r} is not an absolute path (the XDG "
                               "specification calls it invalid): set it to an absolute path, "
                               "or set FOPTSMC_CACHE_DIR")
        return base / "foptsmc"
    home = os.environ.get("HOME")
    if home is not None and not pathlib.Path(home).is_absolute():
        raise FoptsmcError(f"HOME={home!r} is not an absolute path: the robot cache has no "
                           "place (it would be relative to the current folder or in /.cache); "
                           "set HOME, XDG_CACHE_HOME or FOPTSMC_CACHE_DIR")
    return pathlib.Path.home() / ".cache" / "foptsmc"


def runtime_dir() -> pathlib.Path:
    """Folder of the installed runtime library (libfoptsmc.so) and include/foptsmc.h."""
    return pathlib.Path(str(importlib.resources.files("foptsmc")))


def header_path() -> pathlib.Path:
    return runtime_dir() / "include" / "foptsmc.h"


def _version() -> str:
    from . import __version__
    return __version__


@functools.lru_cache(maxsize=None)
def _symbolic_digest() -> str:
    """Hash of the symbolic sources and templates that generate robot code."""
    root = pathlib.Path(_symbolic_package().__file__).resolve().parent
    h = hashlib.sha256()
    for path in (sorted(root.glob("*.py")) + sorted((root / "laws").glob("*.py"))
                 + sorted((root / "templates").glob("*.in"))):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


@functools.lru_cache(maxsize=None)
def _dists() -> tuple[str, str]:
    """Versions of adam-robotics and urdf_parser_py (fixed for a process)."""
    from importlib.metadata import PackageNotFoundError, version

    def dist(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "none"
    return dist("adam-robotics"), dist("urdf_parser_py")


@functools.lru_cache(maxsize=None)
def _header_bytes() -> bytes:
    return header_path().read_bytes()


def cache_key(source: bytes, options: dict) -> str:
    """SHA-256 (first 20 hex digits) of a robot's inputs."""
    from . import _extras
    ca = _extras.require("casadi", "building a URDF robot's C code")

    # Everything that shapes the library: the inputs, the generators (CasADi, adam and its
    # URDF parser, foptsmc's symbolic sources and templates, the runtime header) and the
    # compiler the build picks up from the environment.
    toolchain = repr([_dists(), os.environ.get("CC", ""), os.environ.get("CFLAGS", "")])
    h = hashlib.sha256()
    for part in (source, repr(sorted(options.items())).encode(), ca.__version__.encode(),
                 _version().encode(), _symbolic_digest().encode(), _header_bytes(),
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


RECORD = "library.json"


def _sha256(path: pathlib.Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _record(folder: pathlib.Path, name: str, key: str) -> None:
    """Write ``folder/library.json``: what the build made (hash and size of the library,
    the descriptor's content hash from the manifest)."""
    lib = folder / "build" / library_file(name)
    manifest = json.loads((folder / "src" / "manifest.json").read_text())
    (folder / RECORD).write_text(json.dumps({
        "library": f"build/{library_file(name)}", "sha256": _sha256(lib),
        "size": lib.stat().st_size, "robot": name, "key": key,
        "descriptor": manifest["descriptor"], "content_hash": manifest["content_hash"],
    }, indent=2) + "\n")


def verify(folder: pathlib.Path, name: str, key: str) -> str | None:
    """Why the cached build in ``folder`` cannot be used (None: it can).  Checks the
    library's size and SHA-256 against the build's record before anything maps it."""
    lib = folder / "build" / library_file(name)
    try:
        record = json.loads((folder / RECORD).read_text())
    except FileNotFoundError:
        return f"{folder / RECORD} is missing"
    except (OSError, ValueError) as exc:
        return f"{folder / RECORD} is unreadable ({exc})"
    if not isinstance(record, dict) or record.get("robot") != name or record.get("key") != key:
        return f"{folder / RECORD} does not describe robot {name} (key {key})"
    try:
        size = lib.stat().st_size
        if size != record.get("size"):
            return f"{lib} has {size} bytes, its build recorded {record.get('size')}"
        if _sha256(lib) != record.get("sha256"):
            return f"{lib} does not match the SHA-256 its build recorded"
    except OSError as exc:
        return f"{lib} cannot be read ({exc.strerror or exc})"
    return None


def quiet() -> bool:
    """Whether builds are silent: ``FOPTSMC_QUIET`` set to anything but ``""`` or ``0``."""
    return os.environ.get("FOPTSMC_QUIET", "") not in ("", "0")


class _Progress:
    """The two lines a first-use build prints on stderr (unless :func:`quiet`): what is
    compiled and where it is cached, then the time it took (or that it failed)."""

    def __init__(self, what: str, root: pathlib.Path):
        self.what, self.root = what, root

    def __enter__(self):
        self.t0 = time.perf_counter()
        if not quiet():
            print(f"foptsmc: compiling {self.what} (first use, cached in {self.root}) ...",
                  file=sys.stderr, flush=True)
        return self

    def __exit__(self, exc_type, exc, tb):
        if not quiet():
            took = time.perf_counter() - self.t0
            done = "compiled" if exc_type is None else "failed to compile"
            print(f"foptsmc: {done} {self.what} in {took:.1f} s", file=sys.stderr, flush=True)
        return False


def _writable(root: pathlib.Path) -> None:
    """Make ``root`` (the robots folder), or raise FoptsmcError if it cannot be written."""
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FoptsmcError(f"the robot cache {root} cannot be created ({exc.strerror or exc}): "
                           "set FOPTSMC_CACHE_DIR to a writable folder") from None
    if not os.access(root, os.W_OK | os.X_OK):
        raise FoptsmcError(f"the robot cache {root} is not writable: set FOPTSMC_CACHE_DIR "
                           "to a writable folder")


def _build(model, key: str, root: pathlib.Path) -> pathlib.Path:
    """Generate and compile ``model`` into a fresh temporary folder under ``root``, with
    its record; return that folder (the caller renames it into place)."""
    _writable(root)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{model.name}-", dir=root))
    try:
        with _Progress(f"robot {model.name}", root):
            src = tmp / "src"
            # The arm only: every law comes from the law cache (law_library_for).
            _symbolic_package().write(model, src, header=header_path(), version=_version(),
                                      key=key, laws=())
            cmake = _cmake()
            _run([cmake, "-S", str(src), "-B", str(tmp / "build"),
                  "-DCMAKE_BUILD_TYPE=Release", "-DFOPTSMC_ROBOT_EXAMPLE=OFF"], tmp,
                 f"configuring robot {model.name}")
            _run([cmake, "--build", str(tmp / "build"), "--target",
                  f"foptsmc_robot_{model.name}"], tmp, f"compiling robot {model.name}")
            _record(tmp, model.name, key)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return tmp


def _discard(folder: pathlib.Path) -> None:
    """Move a bad cached build out of the way (atomically: a rename), then delete it."""
    try:
        trash = pathlib.Path(tempfile.mkdtemp(prefix=".trash-", dir=folder.parent))
    except OSError as exc:
        raise FoptsmcError(f"cannot replace the bad cached robot library in {folder}: "
                           f"{exc.strerror or exc}") from None
    try:
        os.rename(folder, trash / "old")
    except FileNotFoundError:  # another process moved it already
        pass
    except OSError as exc:
        shutil.rmtree(trash, ignore_errors=True)
        raise FoptsmcError(f"cannot replace the bad cached robot library in {folder}: "
                           f"{exc.strerror or exc}") from None
    shutil.rmtree(trash, ignore_errors=True)


def library_for(model, key: str, *, rebuild: bool = False) -> pathlib.Path:
    """Path of the compiled robot library of ``model`` for cache key ``key``, building it
    if the cache does not hold a verified one (``rebuild``: replace what is there)."""
    root = cache_root() / "robots"
    final = root / f"{model.name}-{key}"
    lib = final / "build" / library_file(model.name)
    problem = verify(final, model.name, key) if final.exists() else "not built"
    if problem is None and not rebuild:
        return lib
    tmp = _build(model, key, root)
    try:
        if final.exists() and verify(final, model.name, key) is not None or \
                (rebuild and final.exists()):
            _discard(final)  # stale, partly deleted, corrupted or another library
        try:
            os.rename(tmp, final)
        except OSError:
            if verify(final, model.name, key) is None:  # another process's good build
                return lib
            _discard(final)
            try:
                os.rename(tmp, final)
            except OSError as exc:
                raise FoptsmcError(f"cannot store the robot library in {final}: "
                                   f"{exc.strerror or exc}") from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return lib


def load(model, key: str):
    """``(ffi, handle, descriptor pointer)`` of ``model``'s library for ``key``: built or
    found in the cache, verified before and after ``dlopen``, rebuilt once if it fails.
    FoptsmcError names the library and the loader's error if the rebuilt one fails too."""
    import cffi

    from ._ffi import ffi, load_function
    getter = f"fop_robot_desc_{model.name}"
    last = None
    for attempt in range(2):
        lib = library_for(model, key, rebuild=attempt > 0)
        problem = verify(lib.parent.parent, model.name, key)
        if problem is not None:  # changed between the build and now
            last = problem
            continue
        try:  # ctypes' dlopen: the package's ffi is out-of-line and cannot be included
            handle, fn = load_function(lib, getter, "const fop_robot_desc *(*)(void)")
            desc = fn()
        except (OSError, AttributeError) as exc:
            last = f"{lib} cannot be loaded: {exc}"
            continue
        record = json.loads((lib.parent.parent / RECORD).read_text())
        got = "" if desc == ffi.NULL else ffi.string(desc.content_hash).decode(errors="replace")
        if got != record.get("content_hash"):
            last = (f"{lib} exports a descriptor with content hash {got!r}, its build "
                    f"recorded {record.get('content_hash')!r}")
            continue
        return fn, handle, desc
    raise FoptsmcError(f"the robot library of {model.name} is unusable after a rebuild: {last}")


def law_library_file(robot_name: str, law_name: str) -> str:
    return f"libfoptsmc_law_{robot_name}_{law_name}.so"


def law_cache_key(robot_hash: str, law_content: str) -> str:
    """SHA-256 (first 20 hex digits) of a law package's inputs: the robot's content hash,
    the law's source, the generators and the runtime header (as :func:`cache_key`)."""
    from . import _extras
    ca = _extras.require("casadi", "building a law's C code")
    h = hashlib.sha256()
    for part in (robot_hash.encode(), law_content.encode(), ca.__version__.encode(),
                 _version().encode(), _symbolic_digest().encode(), header_path().read_bytes(),
                 os.environ.get("CC", "").encode(), os.environ.get("CFLAGS", "").encode()):
        h.update(hashlib.sha256(part).digest())
    return h.hexdigest()[:20]


def law_library_for(law, model, robot_hash: str) -> pathlib.Path:
    """Path of the compiled law package of ``law`` (a symbolic Law) for ``model`` (whose
    loaded library has content hash ``robot_hash``), built into the cache if needed, the
    same way as robots (temporary folder renamed into place)."""
    key = law_cache_key(robot_hash, law.content())
    root = cache_root() / "laws"
    final = root / f"{model.name}-{law.name}-{key}"
    lib = final / "build" / law_library_file(model.name, law.name)
    if lib.is_file():
        return lib
    root.mkdir(parents=True, exist_ok=True)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{model.name}-{law.name}-", dir=root))
    target = f"foptsmc_law_{model.name}_{law.name}"
    try:
        with _Progress(f"law {law.name} for robot {model.name}", root):
            src = tmp / "src"
            _symbolic_package().write_law(law, model, src, header=header_path(),
                                          version=_version(), robot_hash=robot_hash)
            cmake = _cmake()
            _run([cmake, "-S", str(src), "-B", str(tmp / "build"),
                  "-DCMAKE_BUILD_TYPE=Release"], tmp,
                 f"configuring law {law.name} for robot {model.name}")
            _run([cmake, "--build", str(tmp / "build"), "--target", target], tmp,
                 f"compiling law {law.name} for robot {model.name}")
        try:
            os.rename(tmp, final)
        except OSError:
            if lib.is_file():
                return lib
            shutil.rmtree(final, ignore_errors=True)
            os.rename(tmp, final)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return lib
