"""One cache for every compiled library: robots, laws, the MuJoCo plant (and any later one).

Each library lives in its own folder ``<cache root>/<kind>/<stem>-<key>/``:

* **Key**: the first 20 hex digits of a SHA-256 over named inputs (:func:`key_of`) -- every
  input that changes the library and nothing else.  The caller chooses them: a robot's
  URDF bytes, options and generators; a law's *generated C sources* (so a helper module the
  law imports counts); the MuJoCo plant's source, header, compiler command and libmujoco.
* **Build**: always in a private temporary folder under ``<kind>/`` (``tempfile.mkdtemp``),
  which is renamed into place once the library and its record are complete: concurrent
  processes never see half a library, and a concurrent process's good build is used.
* **Record** (``library.json`` in the folder): the library's relative path, SHA-256 and
  size, the kind, the name, the key and the SHA-256 of each named input (plus fields the
  caller adds, e.g. a robot descriptor's content hash).
* **Verify before dlopen** (:func:`verify`): the record must describe this kind, name and
  key, and the library's size and SHA-256 must match it.  A truncated library would
  otherwise be mapped past its end (SIGBUS), a garbage one fail obscurely.
* **Heal** (:func:`load`): a library that fails the check, or whose ``open`` fails
  (:class:`Unusable`, ``OSError``, ``AttributeError``), is moved aside by ``rename`` and
  rebuilt once; if the rebuilt one fails too, :class:`~foptsmc.FoptsmcError` names its path
  and the reason.
* **Tools**: compiler-not-found and compiler failures are :class:`FoptsmcError` with the
  command and the tail of its output (:func:`run`); ``CC`` is split like a shell word list
  (``CC="gcc -m64"``, :func:`c_compiler`).  A cache path CMake cannot hold (``"``, ``;``,
  ``\\``, a control character) is refused naming the path
  (:func:`check_cmake_path`).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import pathlib
import shlex
import shutil
import subprocess
import tempfile
from typing import Callable, Mapping

from .errors import FoptsmcError

RECORD = "library.json"
#: Characters a CMake build folder may not hold (tried with CMake 3.25: a folder with
#: ``"``, ``;`` or ``\`` fails to configure or build; ``$`` and ``#`` work): CMake splits
#: lists at ``;`` and reads ``"`` and ``\`` as syntax; a control character (newline) ends
#: a line.
CMAKE_PATH_FORBIDDEN = frozenset('";\\')


class Unusable(Exception):
    """Raised by a library's ``open`` function: the file loaded but is not the library its
    record describes (the message says why)."""


@dataclasses.dataclass(frozen=True)
class Entry:
    """One cached library: ``<root>/<kind>/<stem>-<key>/<library>``."""

    kind: str          # sub-folder of the cache root: "robots", "laws", "mujoco"
    name: str          # what the record describes (robot name, "<robot>-<law>", "mujoco")
    stem: str          # the folder's name before "-<key>"
    key: str
    library: str       # path of the library inside the folder, e.g. "build/libx.so"
    what: str          # for messages: "robot ur5", "law pd for robot two"
    inputs: tuple = ()  # ((name, sha256 hex), ...) of the key's inputs, recorded

    @property
    def root(self) -> pathlib.Path:
        from .robot_build import cache_root
        return cache_root() / self.kind

    @property
    def folder(self) -> pathlib.Path:
        return self.root / f"{self.stem}-{self.key}"

    @property
    def path(self) -> pathlib.Path:
        return self.folder / self.library


def _digest(value) -> str:
    if isinstance(value, str):
        value = value.encode()
    if not isinstance(value, (bytes, bytearray)):
        raise TypeError(f"a cache input must be bytes or str, got {type(value).__name__}")
    return hashlib.sha256(value).hexdigest()


def key_of(inputs: Mapping[str, bytes | str]) -> tuple[str, tuple]:
    """``(key, recorded inputs)``: the first 20 hex digits of a SHA-256 over the named
    inputs (in name order), and ``((name, sha256), ...)`` to record."""
    digests = tuple((name, _digest(inputs[name])) for name in sorted(inputs))
    h = hashlib.sha256()
    for name, d in digests:
        h.update(hashlib.sha256(name.encode()).digest())
        h.update(bytes.fromhex(d))
    return h.hexdigest()[:20], digests


def tree_bytes(folder: pathlib.Path) -> bytes:
    """Every file under ``folder`` (relative path and bytes, in path order) as one byte
    string, for :func:`key_of` (e.g. a generated C project)."""
    h = hashlib.sha256()
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        rel = path.relative_to(folder).as_posix().encode()
        h.update(hashlib.sha256(rel).digest())
        h.update(hashlib.sha256(path.read_bytes()).digest())
    return h.digest()


def sha256_file(path: pathlib.Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_record(folder: pathlib.Path) -> dict:
    return json.loads((folder / RECORD).read_text())


def write_record(folder: pathlib.Path, entry: Entry, extra: Mapping | None = None) -> None:
    """Write ``folder/library.json`` for the library ``folder/entry.library``."""
    lib = folder / entry.library
    record = {"library": entry.library, "sha256": sha256_file(lib), "size": lib.stat().st_size,
              "kind": entry.kind, "name": entry.name, "key": entry.key,
              "inputs": dict(entry.inputs)}
    record.update(extra or {})
    (folder / RECORD).write_text(json.dumps(record, indent=2, sort_keys=True) + "\n")


def verify(folder: pathlib.Path, entry: Entry, *, name_field: str = "name") -> str | None:
    """Why the build in ``folder`` cannot be used as ``entry`` (None: it can): its record
    must describe the entry's name and key, the library's size and SHA-256 must match it.
    Nothing maps the library before this passes."""
    lib = folder / entry.library
    try:
        record = read_record(folder)
    except FileNotFoundError:
        return f"{folder / RECORD} is missing"
    except (OSError, ValueError) as exc:
        return f"{folder / RECORD} is unreadable ({exc})"
    if not isinstance(record, dict) or record.get(name_field) != entry.name or \
            record.get("key") != entry.key:
        return f"{folder / RECORD} does not describe {entry.what} (key {entry.key})"
    try:
        size = lib.stat().st_size
        if size != record.get("size"):
            return f"{lib} has {size} bytes, its build recorded {record.get('size')}"
        if sha256_file(lib) != record.get("sha256"):
            return f"{lib} does not match the SHA-256 its build recorded"
    except OSError as exc:
        return f"{lib} cannot be read ({exc.strerror or exc})"
    return None


def writable(root: pathlib.Path) -> None:
    """Make ``root``, or raise FoptsmcError if it cannot be created or written."""
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FoptsmcError(f"the cache folder {root} cannot be created "
                           f"({exc.strerror or exc}): set FOPTSMC_CACHE_DIR to a writable "
                           "folder") from None
    if not os.access(root, os.W_OK | os.X_OK):
        raise FoptsmcError(f"the cache folder {root} is not writable: set FOPTSMC_CACHE_DIR "
                           "to a writable folder")


def check_cmake_path(path: pathlib.Path) -> None:
    """FoptsmcError naming ``path`` if CMake cannot build in it (see
    :data:`CMAKE_PATH_FORBIDDEN`): before, CMake failed with a message that did not name
    the folder."""
    text = str(path)
    bad = sorted({ch for ch in text if ch in CMAKE_PATH_FORBIDDEN or ord(ch) < 32
                  or ord(ch) == 127})
    if bad:
        raise FoptsmcError(f"the cache folder {text!r} holds {', '.join(map(repr, bad))}, "
                           "which CMake cannot build in: set FOPTSMC_CACHE_DIR to a folder "
                           "without \" ; \\ or control characters")


def discard(folder: pathlib.Path, what: str) -> None:
    """Move a bad cached build out of the way (atomically: a rename), then delete it."""
    try:
        trash = pathlib.Path(tempfile.mkdtemp(prefix=".trash-", dir=folder.parent))
    except OSError as exc:
        raise FoptsmcError(f"cannot replace the bad cached {what} library in {folder}: "
                           f"{exc.strerror or exc}") from None
    try:
        os.rename(folder, trash / "old")
    except FileNotFoundError:  # another process moved it already
        pass
    except OSError as exc:
        shutil.rmtree(trash, ignore_errors=True)
        raise FoptsmcError(f"cannot replace the bad cached {what} library in {folder}: "
                           f"{exc.strerror or exc}") from None
    shutil.rmtree(trash, ignore_errors=True)


def run(cmd: list[str], cwd: pathlib.Path | None, what: str) -> None:
    """Run a build command; FoptsmcError with the command and the tail of its output if it
    cannot be started (not found, not executable) or fails."""
    try:
        proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, errors="replace")
    except OSError as exc:
        raise FoptsmcError(f"{what}: cannot run {shlex.join(cmd)}: "
                           f"{exc.strerror or exc}") from None
    if proc.returncode != 0:
        tail = "\n".join(proc.stdout.strip().splitlines()[-30:])
        raise FoptsmcError(f"{what} failed (exit {proc.returncode}): {shlex.join(cmd)}\n{tail}")


def c_compiler() -> list[str]:
    """The C compiler command: ``$CC`` split as shell words (``CC="gcc -m64"``), else
    ``cc`` or ``gcc`` on PATH; FoptsmcError if there is none."""
    env = os.environ.get("CC", "").strip()
    if env:
        try:
            words = shlex.split(env)
        except ValueError as exc:
            raise FoptsmcError(f"CC={env!r} is not a command line ({exc})") from None
        if not words:
            raise FoptsmcError(f"CC={env!r} names no compiler")
        exe = shutil.which(words[0])
        if exe is None:
            raise FoptsmcError(f"CC={env!r}: the compiler {words[0]!r} is not found "
                               "(not on PATH, or not executable)")
        return [exe] + words[1:]
    exe = shutil.which("cc") or shutil.which("gcc")
    if exe is None:
        raise FoptsmcError("building needs a C compiler (cc or gcc) on PATH, or CC set")
    return [exe]


def ensure(entry: Entry, build: Callable[[pathlib.Path], Mapping | None], *,
           rebuild: bool = False, name_field: str = "name",
           build_folder: Callable[[], pathlib.Path] | None = None) -> pathlib.Path:
    """Path of ``entry``'s library, building it if the cache does not hold a verified one
    (``rebuild``: replace what is there).  ``build(tmp)`` makes ``tmp / entry.library`` in
    a fresh temporary folder and returns extra record fields; ``build_folder`` (optional)
    makes that folder itself (for callers that generate sources before the key is known)."""
    final = entry.folder
    problem = verify(final, entry, name_field=name_field) if final.exists() else "not built"
    if problem is None and not rebuild:
        return entry.path
    root = entry.root
    if build_folder is not None:
        tmp = build_folder()
    else:
        writable(root)
        tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{entry.stem}-", dir=root))
    try:
        extra = build(tmp)
        if not (tmp / entry.library).is_file():
            raise FoptsmcError(f"building {entry.what} made no {entry.library} in {tmp}")
        if not (tmp / RECORD).exists():
            write_record(tmp, entry, extra)
        if final.exists() and (rebuild or verify(final, entry, name_field=name_field)
                               is not None):
            discard(final, entry.what)  # stale, partly deleted, corrupted or foreign
        try:
            os.rename(tmp, final)
        except OSError:
            if verify(final, entry, name_field=name_field) is None:  # a concurrent good build
                return entry.path
            discard(final, entry.what)
            try:
                os.rename(tmp, final)
            except OSError as exc:
                raise FoptsmcError(f"cannot store the {entry.what} library in {final}: "
                                   f"{exc.strerror or exc}") from None
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return entry.path


def load(entry: Entry, build, open_library: Callable[[pathlib.Path, dict], object], *,
         name_field: str = "name", build_folder=None, ensure_fn=None):
    """``open_library(path, record)`` of ``entry``'s library: built or found, verified before
    ``open_library`` maps it, moved aside and rebuilt once if either fails.  FoptsmcError
    naming the library's path and the last reason if the rebuilt one fails too.
    ``ensure_fn(rebuild)`` replaces :func:`ensure` (the robot cache's, which tests patch)."""
    last = None
    for attempt in range(2):
        if ensure_fn is not None:
            path = ensure_fn(attempt > 0)
        else:
            path = ensure(entry, build, rebuild=attempt > 0, name_field=name_field,
                          build_folder=build_folder)
        folder = entry.folder
        problem = verify(folder, entry, name_field=name_field)
        if problem is not None:  # changed between the build and now
            last = problem
            continue
        try:
            return open_library(path, read_record(folder))
        except (OSError, AttributeError) as exc:
            last = f"{path} cannot be loaded: {exc}"
        except Unusable as exc:
            last = f"{path}: {exc}"
    raise FoptsmcError(f"the {entry.what} library is unusable after a rebuild: {last}")


__all__ = ["Entry", "RECORD", "Unusable", "c_compiler", "check_cmake_path", "discard",
           "ensure", "key_of", "load", "run", "sha256_file", "tree_bytes", "verify",
           "writable"]
