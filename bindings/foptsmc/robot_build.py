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

A cache that heals (the layer every compiled library shares, :mod:`foptsmc.cache`): each
build records the SHA-256 and size of its library (``library.json`` beside ``build/``).  :func:`load` checks the file against that record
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

from . import cache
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
    # compiler and flags the CMake build picks up from the environment (CC, CFLAGS, LDFLAGS).
    toolchain = repr([_dists(), _cmake_toolchain()])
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
    cache.run(cmd, cwd, what)


def library_file(name: str) -> str:
    return f"libfoptsmc_robot_{name}.so"


RECORD = cache.RECORD
_sha256 = cache.sha256_file


def _entry(name: str, key: str) -> cache.Entry:
    return cache.Entry(kind="robots", name=name, stem=name, key=key,
                       library=f"build/{library_file(name)}", what=f"robot {name}")


def _record(folder: pathlib.Path, name: str, key: str) -> None:
    """Write ``folder/library.json`` (:func:`foptsmc.cache.write_record`): what the build
    made, plus the robot and the descriptor's content hash from the manifest."""
    manifest = json.loads((folder / "src" / "manifest.json").read_text())
    cache.write_record(folder, _entry(name, key), {
        "robot": name, "descriptor": manifest["descriptor"],
        "content_hash": manifest["content_hash"]})


def verify(folder: pathlib.Path, name: str, key: str) -> str | None:
    """Why the cached build in ``folder`` cannot be used (None: it can).  Checks the
    library's size and SHA-256 against the build's record before anything maps it."""
    return cache.verify(folder, _entry(name, key), name_field="robot")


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
    cache.writable(root)


def _build(model, key: str, root: pathlib.Path) -> pathlib.Path:
    """Generate and compile ``model`` into a fresh temporary folder under ``root``, with
    its record; return that folder (the caller renames it into place)."""
    _writable(root)
    cache.check_cmake_path(root)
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
    cache.discard(folder, "robot")


def library_for(model, key: str, *, rebuild: bool = False) -> pathlib.Path:
    """Path of the compiled robot library of ``model`` for cache key ``key``, building it
    if the cache does not hold a verified one (``rebuild``: replace what is there)."""
    entry = _entry(model.name, key)
    return cache.ensure(entry, lambda tmp: None, rebuild=rebuild, name_field="robot",
                        build_folder=lambda: _build(model, key, entry.root))


def load(model, key: str):
    """``(fn, handle, descriptor pointer)`` of ``model``'s library for ``key``: built or
    found in the cache, verified before and after ``dlopen``, rebuilt once if it fails.
    FoptsmcError names the library and the loader's error if the rebuilt one fails too."""
    from ._ffi import ffi, load_function
    getter = f"fop_robot_desc_{model.name}"

    def open_library(lib, record):
        # ctypes' dlopen: the package's ffi is out-of-line and cannot be included
        handle, fn = load_function(lib, getter, "const fop_robot_desc *(*)(void)")
        desc = fn()
        got = "" if desc == ffi.NULL else ffi.string(desc.content_hash).decode(errors="replace")
        if got != record.get("content_hash"):
            raise cache.Unusable(f"it exports a descriptor with content hash {got!r}, its "
                                 f"build recorded {record.get('content_hash')!r}")
        return fn, handle, desc

    return cache.load(_entry(model.name, key), None, open_library, name_field="robot",
                      ensure_fn=lambda rebuild: library_for(model, key, rebuild=rebuild))


def law_library_file(robot_name: str, law_name: str) -> str:
    return f"libfoptsmc_law_{robot_name}_{law_name}.so"


def _cmake_toolchain() -> str:
    """What a CMake build picks up from the environment besides its sources."""
    return repr([os.environ.get(v, "") for v in ("CC", "CFLAGS", "LDFLAGS")])


def _law_sources(law, model, robot_hash: str, out: pathlib.Path) -> None:
    """Generate the law package's C project into ``out``; a law whose expressions cannot be
    generated for this robot (CasADi's or the generator's error) is an InvalidInputError
    naming the law and the robot."""
    from .errors import InvalidInputError
    package = _symbolic_package()
    try:
        package.write_law(law, model, out, header=header_path(), version=_version(),
                          robot_hash=robot_hash)
    except (OSError, FoptsmcError):
        raise
    except Exception as exc:
        raise InvalidInputError(f"law {law.name} cannot be generated for robot {model.name}: "
                                f"{type(exc).__name__}: {exc}") from exc


def _law_entry(model_name: str, law_name: str, src: pathlib.Path) -> cache.Entry:
    key, inputs = cache.key_of({"generated sources": cache.tree_bytes(src),
                                "toolchain": _cmake_toolchain()})
    return cache.Entry(kind="laws", name=f"{model_name}-{law_name}",
                       stem=f"{model_name}-{law_name}", key=key,
                       library=f"build/{law_library_file(model_name, law_name)}",
                       what=f"law {law_name} for robot {model_name}", inputs=inputs)


def law_cache_key(robot_hash: str, law, model) -> str:
    """The cache key of ``law`` (a symbolic Law) for ``model`` (whose loaded library has
    content hash ``robot_hash``): a hash of the law package's *generated C sources* (which
    record the robot's content hash and the runtime header, and hold whatever helper
    modules the law's expressions came from) and the toolchain variables CMake reads
    (``CC``, ``CFLAGS``, ``LDFLAGS``)."""
    with tempfile.TemporaryDirectory(prefix="foptsmc-law-") as tmp:
        src = pathlib.Path(tmp) / "src"
        _law_sources(law, model, robot_hash, src)
        return _law_entry(model.name, law.name, src).key


def _law_prepare(law, model, robot_hash: str):
    """``(entry, tmp)``: the law's sources generated into a fresh temporary folder under
    the laws cache (``tmp / "src"``), and the cache entry they key."""
    root = cache_root() / "laws"
    try:
        cache.writable(root)
        tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{model.name}-{law.name}-", dir=root))
    except FoptsmcError:
        # A read-only cache can still hold a verified build: generate elsewhere to key it.
        tmp = pathlib.Path(tempfile.mkdtemp(prefix=f"foptsmc-{model.name}-{law.name}-"))
    try:
        _law_sources(law, model, robot_hash, tmp / "src")
        return _law_entry(model.name, law.name, tmp / "src"), tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _law_build(law, model, entry: cache.Entry, tmp: pathlib.Path) -> None:
    """Compile the law package generated in ``tmp / "src"`` into ``tmp / "build"``."""
    root = entry.root
    cache.writable(root)
    if tmp.parent != root:
        raise FoptsmcError(f"the law cache {root} is not writable: set FOPTSMC_CACHE_DIR "
                           "to a writable folder")
    cache.check_cmake_path(tmp)
    target = f"foptsmc_law_{model.name}_{law.name}"
    with _Progress(f"law {law.name} for robot {model.name}", root):
        cmake = _cmake()
        _run([cmake, "-S", str(tmp / "src"), "-B", str(tmp / "build"),
              "-DCMAKE_BUILD_TYPE=Release"], tmp,
             f"configuring law {law.name} for robot {model.name}")
        _run([cmake, "--build", str(tmp / "build"), "--target", target], tmp,
             f"compiling law {law.name} for robot {model.name}")


def _law_ensure(law, model, robot_hash: str, *, rebuild: bool = False,
                prepared=None) -> pathlib.Path:
    entry, tmp = prepared or _law_prepare(law, model, robot_hash)
    try:
        problem = cache.verify(entry.folder, entry) if entry.folder.exists() else "not built"
        if problem is None and not rebuild:
            return entry.path
        return cache.ensure(entry, lambda folder: _law_build(law, model, entry, folder),
                            rebuild=rebuild, build_folder=lambda: tmp)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def law_library_for(law, model, robot_hash: str) -> pathlib.Path:
    """Path of the compiled law package of ``law`` (a symbolic Law) for ``model`` (whose
    loaded library has content hash ``robot_hash``), built into the cache if the cache does
    not hold a verified one (:mod:`foptsmc.cache`: keyed by the generated C sources)."""
    return _law_ensure(law, model, robot_hash)


def law_load(law, model, robot_hash: str):
    """``(descriptor pointer, (handle, fn))`` of the law package: found or built, verified
    before ``dlopen``, its descriptor checked (the law's name, the robot's content hash);
    moved aside and rebuilt once if any check fails, else FoptsmcError naming the path."""
    from ._ffi import ffi, load_function
    getter = f"fop_law_desc_{model.name}_{law.name}"
    first = _law_prepare(law, model, robot_hash)
    pending = [first]

    def ensure_fn(rebuild):
        # The sources generated for the key serve the first build; a rebuild regenerates.
        return _law_ensure(law, model, robot_hash, rebuild=rebuild,
                           prepared=pending.pop() if pending else None)

    def open_library(lib, record):
        handle, fn = load_function(lib, getter, "const fop_law_desc *(*)(void)")
        desc = fn()
        if desc == ffi.NULL:
            raise cache.Unusable(f"{getter}() returned NULL")
        name = ffi.string(desc.name).decode(errors="replace") if desc.name != ffi.NULL else ""
        got = ffi.string(desc.robot_hash).decode(errors="replace") \
            if desc.robot_hash != ffi.NULL else ""
        if name != law.name or got != robot_hash:
            raise cache.Unusable(f"it exports law {name!r} for robot hash {got!r}, expected "
                                 f"{law.name!r} for {robot_hash!r}")
        return desc, (handle, fn)

    try:
        return cache.load(first[0], None, open_library, ensure_fn=ensure_fn)
    finally:
        if first[1].exists():
            shutil.rmtree(first[1], ignore_errors=True)
