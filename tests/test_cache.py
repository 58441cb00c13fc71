"""Issue 31: one cache for every compiled library (bindings/foptsmc/cache.py).

Every load of a damaged library runs in a subprocess: a SIGBUS there fails the test (a
negative return code) instead of killing pytest."""
from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import foptsmc
from foptsmc import cache, robot_build

DATA = pathlib.Path(__file__).resolve().parent / "data"
HAVE_CMAKE = shutil.which("cmake") is not None
HAVE_CC = shutil.which("cc") is not None or shutil.which("gcc") is not None

_LAW = '''
import math, os, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import law_helper  # a helper module the law imports: its change must reach the cache key
from foptsmc.symbolic.law import Law, Param

def torque(i, _sigma, _aux):
    return i.robot.gravity(i.q) - law_helper.GAIN * i.k["kp"] * i.e, i.e, None

LAW = Law(name="helped", title="P with a helper's gain", torque=torque,
          params=(Param("kp", 10.0, 0.0, math.inf, per_joint=True),))
'''

_LAW_RUN = """
import sys, numpy as np, foptsmc
robot = foptsmc.Robot.from_urdf(sys.argv[1], name="two_link")
law = foptsmc.Law.from_file(sys.argv[2])
ctl = foptsmc.Controller(robot=robot, law=law, dt=1e-3)
tau = ctl.step(0.0, np.full(robot.n, 0.1), np.zeros(robot.n))
print("tau", " ".join(repr(float(v)) for v in tau))
"""

_MUJOCO_LOAD = """
from foptsmc import mujoco_plant
mffi, mlib = mujoco_plant._library()
print("mujoco", mffi.string(mlib.fop_mujoco_version()).decode())
"""


def _python(code: str, *args, cache_dir: pathlib.Path, env=None) -> subprocess.CompletedProcess:
    full = dict(os.environ, FOPTSMC_CACHE_DIR=str(cache_dir), FOPTSMC_QUIET="1", **(env or {}))
    return subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True,
                          text=True, env=full, timeout=600)


def _corrupt(how: str, lib: pathlib.Path) -> None:
    if how == "truncated":  # mapped past its end: SIGBUS before the cache was verified
        os.truncate(lib, lib.stat().st_size // 2)
    elif how == "garbage":
        lib.write_bytes(b"\x7fELF" + bytes(range(256)) * 64)
    elif how == "empty":
        lib.write_bytes(b"")


@pytest.fixture(scope="module")
def law_cache(tmp_path_factory):
    """The user law above for the two-link URDF arm, built into a fresh cache."""
    tmp = tmp_path_factory.mktemp("lawcache")
    (tmp / "law_helper.py").write_text("GAIN = 1.0\n")
    (tmp / "helped.py").write_text(_LAW)
    proc = _python(_LAW_RUN, DATA / "two_link.urdf", tmp / "helped.py", cache_dir=tmp / "c")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return tmp, proc.stdout


@pytest.mark.skipif(not HAVE_CMAKE, reason="needs cmake")
@pytest.mark.parametrize("how", ["truncated", "garbage", "empty"])
def test_bad_cached_law_library_is_rebuilt(law_cache, how):
    """Before: ``law_library_for`` returned any file that existed -- a truncated law killed
    Python with SIGBUS on every run after, a garbage one raised a raw OSError forever."""
    tmp, first = law_cache
    (folder,) = (tmp / "c" / "laws").glob("two_link-helped-*")
    (lib,) = (folder / "build").glob("*.so")
    _corrupt(how, lib)
    proc = _python(_LAW_RUN, DATA / "two_link.urdf", tmp / "helped.py", cache_dir=tmp / "c")
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-3000:])
    assert proc.stdout == first  # the same law, rebuilt
    (lib,) = (folder / "build").glob("*.so")
    record = cache.read_record(folder)
    assert record["size"] == lib.stat().st_size and record["sha256"] == cache.sha256_file(lib)
    assert not list((tmp / "c" / "laws").glob(".trash-*"))


@pytest.mark.skipif(not HAVE_CMAKE, reason="needs cmake")
def test_a_changed_helper_module_rebuilds_the_law(law_cache, tmp_path):
    """Before: the key was the law file's text, so a change in a module the law imports ran
    the old compiled law silently.  The key is now the generated C source."""
    tmp, _ = law_cache
    for name in ("law_helper.py", "helped.py"):
        shutil.copyfile(tmp / name, tmp_path / name)
    cache_dir = tmp_path / "c"
    runs = []
    for gain in ("1.0", "3.0"):
        (tmp_path / "law_helper.py").write_text(f"GAIN = {gain}\n")
        proc = _python(_LAW_RUN, DATA / "two_link.urdf", tmp_path / "helped.py",
                       cache_dir=cache_dir)
        assert proc.returncode == 0, proc.stderr[-3000:]
        runs.append([float(v) for v in proc.stdout.split()[1:]])
    assert runs[0] != runs[1]
    assert len(list((cache_dir / "laws").glob("two_link-helped-*"))) == 2


def test_cache_key_holds_the_named_inputs_only():
    key, inputs = cache.key_of({"a": b"1", "b": "2"})
    assert cache.key_of({"b": "2", "a": b"1"})[0] == key  # order of the mapping: no effect
    assert cache.key_of({"a": b"1", "b": "3"})[0] != key
    assert cache.key_of({"a": b"1", "c": "2"})[0] != key  # the names count too
    assert dict(inputs) == {"a": cache._digest(b"1"), "b": cache._digest(b"2")}


def test_cache_paths_cmake_can_build_in_are_kept():
    for ok in ("/tmp/a$b", "/tmp/c#d", "/tmp/with space", "/tmp/ünï"):
        cache.check_cmake_path(pathlib.Path(ok))  # no error: CMake builds there


@pytest.mark.parametrize("bad", ['with"quote', "semi;colon", "new\nline", "back\\slash"])
def test_a_cache_path_cmake_cannot_hold_is_refused_naming_it(tmp_path, monkeypatch, bad):
    """Before: CMake failed somewhere in its output without naming the folder."""
    from foptsmc.symbolic import urdf
    base = urdf.load(DATA / "two_link.urdf", name="two_link")
    root = tmp_path / bad
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(root))
    with pytest.raises(foptsmc.FoptsmcError) as err:
        robot_build.library_for(base, "k" * 20)
    assert repr(str(root / "robots")) in str(err.value) and "FOPTSMC_CACHE_DIR" in str(err.value)


# --- the MuJoCo plant's cache ---------------------------------------------------------------
mujoco_needed = pytest.mark.skipif(
    not HAVE_CC or __import__("importlib").util.find_spec("mujoco") is None,
    reason="needs mujoco and a C compiler")


@pytest.fixture(scope="module")
def mujoco_cache(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mjcache")
    proc = _python(_MUJOCO_LOAD, cache_dir=tmp / "c")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return tmp / "c", proc.stdout


@mujoco_needed
@pytest.mark.parametrize("how", ["truncated", "garbage", "empty"])
def test_bad_cached_mujoco_plant_is_rebuilt(mujoco_cache, how):
    cache_dir, first = mujoco_cache
    (folder,) = (cache_dir / "mujoco").glob("plant-*")
    lib = folder / "libfoptsmc_mujoco.so"
    _corrupt(how, lib)
    proc = _python(_MUJOCO_LOAD, cache_dir=cache_dir)
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-3000:])
    assert proc.stdout == first
    record = cache.read_record(folder)
    assert record["size"] == lib.stat().st_size and record["sha256"] == cache.sha256_file(lib)


@mujoco_needed
def test_mujoco_plant_cc_with_flags_and_missing_compiler(tmp_path, monkeypatch):
    """``CC="gcc -m64"`` (a command with flags) builds; a missing compiler is a
    FoptsmcError naming it (before: a raw FileNotFoundError); CFLAGS, which the command
    does not use, is not in the key."""
    from foptsmc import mujoco_plant
    cc = shutil.which("gcc") or shutil.which("cc")
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(tmp_path / "c"))
    monkeypatch.setenv("CC", f"{cc} -m64")
    lib = mujoco_plant.library_path()
    assert cache.verify(lib.parent, mujoco_plant._entry()[0]) is None
    key = mujoco_plant._entry()[0].key
    monkeypatch.setenv("CFLAGS", "-O0 -DSOMETHING")
    assert mujoco_plant._entry()[0].key == key
    monkeypatch.setenv("CC", "no-such-compiler-xyz -m64")
    with pytest.raises(foptsmc.FoptsmcError, match="no-such-compiler-xyz"):
        mujoco_plant.library_path()


def test_a_failing_compiler_is_a_foptsmc_error_with_its_output(tmp_path):
    script = tmp_path / "failing-cc"
    script.write_text("#!/bin/sh\necho 'fatal: the compiler says no' >&2\nexit 3\n")
    script.chmod(0o755)
    with pytest.raises(foptsmc.FoptsmcError) as err:
        cache.run([str(script), "x.c"], tmp_path, "compiling x")
    assert "exit 3" in str(err.value) and "the compiler says no" in str(err.value)
    with pytest.raises(foptsmc.FoptsmcError, match="cannot run"):
        cache.run([str(tmp_path / "absent")], tmp_path, "compiling x")


def test_law_file_is_code_says_the_security_note():
    text = (pathlib.Path(__file__).resolve().parent.parent / "docs" / "security.md").read_text()
    assert "Law.from_file" in text and "--law PATH" in text
    assert "is executed" in text
