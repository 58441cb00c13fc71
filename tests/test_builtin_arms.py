"""The shipped UR5 and Panda are built into the library (issue 22, item 3): no CasADi, no
compiler, no robot cache at run time; the same models, bit for bit, as a build of the same
shipped URDF through the cache; every built-in law for them in the library.  And a first-use
build of a URDF robot or law says so on stderr (silenced by FOPTSMC_QUIET)."""
from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
import pytest

import foptsmc
from foptsmc.laws import Law
from foptsmc import robot_build, robots
from foptsmc._ffi import ffi, lib

DATA = pathlib.Path(__file__).resolve().parent / "data"
ARMS = ("ur5", "panda")


def _run_isolated(code: str, tmp_path: pathlib.Path, blocked=("casadi", "adam", "scipy"),
                  extra_env: dict | None = None) -> subprocess.CompletedProcess:
    """``code`` in a fresh interpreter that cannot import ``blocked``, with an empty cache
    folder and a PATH holding no compiler and no CMake."""
    nobin = tmp_path / "nobin"
    nobin.mkdir(exist_ok=True)
    block = "".join(f"sys.modules[{m!r}] = None\n" for m in blocked)
    env = {"FOPTSMC_CACHE_DIR": str(tmp_path / "cache"), "PATH": str(nobin),
           "HOME": str(tmp_path), "CC": "false", "CXX": "false", **(extra_env or {})}
    return subprocess.run([sys.executable, "-c", f"import sys\n{block}{code}"],
                          capture_output=True, text=True, cwd=tmp_path, env=env, timeout=300)


def test_arms_need_no_casadi_no_compiler_and_no_cache(tmp_path):
    code = """
import numpy as np
import foptsmc
for name, n in (("ur5", 6), ("panda", 7)):
    robot = foptsmc.Robot.builtin(name)
    assert robot is getattr(foptsmc.Robot, name)()
    assert robot.n == n and robot.key == "builtin-" + name, robot.key
    run = foptsmc.simulate(robot=robot, t_final=0.05)
    assert run.tau.shape == (501, n) and np.all(np.isfinite(run.tau))
    for law in foptsmc.laws():
        ctl = foptsmc.Controller(robot=robot, law=law)
        tau = ctl.step(0.0, robot.home, np.zeros(n), robot.home, np.zeros(n), np.zeros(n))
        assert tau.shape == (n,) and np.all(np.isfinite(tau)), (name, law)
    print(name, "ok")
for heavy in ("casadi", "adam", "scipy"):
    assert sys.modules.get(heavy) is None, heavy
"""
    r = _run_isolated(code, tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["ur5", "ok", "panda", "ok"]
    assert r.stderr == ""  # nothing compiled, nothing said
    assert not (tmp_path / "cache").exists(), "the robot cache was written"


def test_c_accessors_give_the_robots_python_uses():
    for name in ARMS:
        robot = foptsmc.Robot.builtin(name)
        assert robot._ptr == getattr(lib, f"fop_robot_{name}")()
        assert lib.fop_robot_desc_of(robot._ptr) == getattr(lib, f"fop_robot_desc_{name}")()
        for law in foptsmc.laws():
            d = Law.builtin(law).descriptor(robot)
            assert d == lib.fop_law_builtin_for(robot._ptr, law.encode())
            assert ffi.string(d.robot_hash).decode() == robot.content_hash
    assert lib.fop_robot_builtin(b"kuka") == ffi.NULL
    assert "puma560, ur5, panda" in ffi.string(lib.fop_last_error()).decode()


@pytest.mark.parametrize("name", ARMS)
def test_builtin_descriptor_equals_a_fresh_generation(name, tmp_path):
    """The committed generated code is what the generator makes now from the shipped URDF
    (the content hash covers the functions' C, the URDF and the home pose), and the
    descriptor's fields are the model's (what Robot.from_urdf builds)."""
    from symbolic import arms, codegen, functions

    robot = foptsmc.Robot.builtin(name)
    entry = robots.BUILTIN[name]
    model = arms.model(name, robots.path(name), entry["home"])
    c_file = codegen.emit(functions.robot_functions(model, f"fopgen_{name}_").values(),
                          tmp_path, f"fopgen_{name}")[0]
    fresh = arms.content_hash(c_file.read_bytes(), robots.path(name).read_bytes(),
                              entry["home"])
    assert robot.content_hash == fresh
    assert robot.joint_names == model.joint_names
    assert robot.torque_limit == tuple(model.torque_limit)
    assert robot.position_lower == tuple(model.position_lower)
    assert robot.position_upper == tuple(model.position_upper)
    assert robot.velocity_limit == tuple(model.velocity_limit)
    assert robot.home == tuple(entry["home"])
    # The joint terms of the model the Python reference uses are the URDF's.
    assert robot.model.armature == model.armature
    assert robot.model.damping == model.damping
    assert robot.model.friction == model.friction


def _acceleration(robot, q, qd, tau):
    out = ffi.new("fop_plant **")
    assert lib.fop_plant_create_for(robot._ptr, out) == 0
    plant = ffi.gc(out[0], lib.fop_plant_destroy)
    qdd = np.empty(robot.n)
    args = [ffi.cast("double *", ffi.from_buffer(np.ascontiguousarray(a, dtype=float)))
            for a in (q, qd, tau)]
    assert lib.fop_plant_acceleration(plant, *args,
                                      ffi.cast("double *", ffi.from_buffer(qdd))) == 0
    return qdd


@pytest.mark.parametrize("name", ARMS)
def test_builtin_arm_equals_the_cached_build_bit_for_bit(name):
    """The built-in arm and a build of the same shipped URDF through the cache (what
    Robot.ur5() / panda() compiled before) give the same M, h, G, plant accelerations and
    FoPtSMC torques, to 0 ulp, at random states."""
    entry = robots.BUILTIN[name]
    builtin = foptsmc.Robot.builtin(name)
    cached = foptsmc.Robot.from_urdf(robots.path(name), name=name, home=entry["home"])
    assert cached.key != builtin.key and cached.content_hash != builtin.content_hash
    assert (cached.joint_names, cached.torque_limit, cached.position_lower,
            cached.position_upper, cached.velocity_limit, cached.home) == \
        (builtin.joint_names, builtin.torque_limit, builtin.position_lower,
         builtin.position_upper, builtin.velocity_limit, builtin.home)
    rng = np.random.default_rng(22)
    n = builtin.n
    ctl_b = foptsmc.Controller(robot=builtin, law="foptsmc")
    ctl_c = foptsmc.Controller(robot=cached, law="foptsmc")
    for _ in range(20):
        q, qd, tau = rng.uniform(-2, 2, n), rng.uniform(-3, 3, n), rng.uniform(-20, 20, n)
        assert np.array_equal(builtin.mass_matrix(q), cached.mass_matrix(q))
        assert np.array_equal(builtin.bias(q, qd), cached.bias(q, qd))
        assert np.array_equal(builtin.gravity(q), cached.gravity(q))
        assert np.array_equal(_acceleration(builtin, q, qd, tau),
                              _acceleration(cached, q, qd, tau))
        qdes, qddes = rng.uniform(-2, 2, n), rng.uniform(-1, 1, n)
        assert np.array_equal(ctl_b.step(0.0, q, qd, qdes, qddes, np.zeros(n)),
                              ctl_c.step(0.0, q, qd, qdes, qddes, np.zeros(n)))
    # A short closed loop: the same log, bit for bit.
    a = foptsmc.simulate(robot=builtin, t_final=0.05)
    b = foptsmc.simulate(robot=cached, t_final=0.05)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.tau, b.tau)


def test_builtin_arm_variant_and_reference_still_work():
    """A plant variant of a built-in arm goes through the cache as before (its source is
    the shipped URDF), and the Python reference loads the arm's model."""
    ur5 = foptsmc.Robot.ur5()
    heavy = ur5.variant(mass_scale=1.5)
    assert heavy.n == 6 and heavy.key not in (ur5.key, "builtin")
    q = np.asarray(ur5.home)
    np.testing.assert_allclose(heavy.gravity(q), 1.5 * ur5.gravity(q), rtol=1e-12, atol=1e-12)
    assert ur5.functions["mass"].name() == "fopgen_ur5_mass"
    m = np.asarray(ur5.functions["mass"](q)).reshape(6, 6, order="F")
    np.testing.assert_allclose(m, ur5.mass_matrix(q), rtol=1e-13, atol=1e-13)


# --- a first-use build says so ------------------------------------------------------------
_BUILD = """
import foptsmc
r = foptsmc.Robot.from_urdf(sys.argv[1], name="progress_arm")
print(r.n)
"""


def _build_in_subprocess(cache: pathlib.Path, quiet: str | None = None):
    env = dict(os.environ, FOPTSMC_CACHE_DIR=str(cache))
    env.pop("FOPTSMC_QUIET", None)
    if quiet is not None:
        env["FOPTSMC_QUIET"] = quiet
    return subprocess.run([sys.executable, "-c", "import sys\n" + _BUILD,
                           str(DATA / "two_link.urdf")], capture_output=True, text=True,
                          env=env, timeout=300)


def test_first_use_build_prints_two_lines_then_nothing(tmp_path):
    cache = tmp_path / "cache"
    first = _build_in_subprocess(cache)
    assert first.returncode == 0, first.stderr
    lines = first.stderr.strip().splitlines()
    assert len(lines) == 2, first.stderr
    assert lines[0] == (f"foptsmc: compiling robot progress_arm (first use, cached in "
                        f"{cache / 'robots'}) ...")
    assert lines[1].startswith("foptsmc: compiled robot progress_arm in ")
    assert lines[1].endswith(" s") and float(lines[1].split()[-2]) > 0
    again = _build_in_subprocess(cache)  # cached: no build, no line
    assert again.returncode == 0 and again.stderr == "", again.stderr


@pytest.mark.parametrize("value", ["1", "yes"])
def test_first_use_build_is_silenced_by_foptsmc_quiet(tmp_path, value):
    r = _build_in_subprocess(tmp_path / "cache", quiet=value)
    assert r.returncode == 0 and r.stdout.strip() == "2", r.stderr
    assert r.stderr == ""


def test_quiet_values():
    env = os.environ.copy()
    try:
        for value, expected in (("", False), ("0", False), ("1", True), ("true", True)):
            os.environ["FOPTSMC_QUIET"] = value
            assert robot_build.quiet() is expected, value
        del os.environ["FOPTSMC_QUIET"]
        assert robot_build.quiet() is False
    finally:
        os.environ.clear()
        os.environ.update(env)


def test_law_build_says_so_and_a_failed_build_says_failed(tmp_path, monkeypatch, capfd):
    """A user's law compiled for a URDF robot: the same two lines (law and robot named);
    a build that fails prints "failed to compile" before the error."""
    monkeypatch.setenv("FOPTSMC_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("FOPTSMC_QUIET", raising=False)
    law = foptsmc.Law.from_file(pathlib.Path(__file__).resolve().parents[1] / "examples" /
                                "pd_gravity_law.py")
    robot = foptsmc.Robot.ur5()  # built in: only the law is compiled
    capfd.readouterr()
    foptsmc.Controller(robot=robot, law=law, params={"kp": 400.0, "kd": 40.0})
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 2, err
    assert err[0] == (f"foptsmc: compiling law {law.name} for robot ur5 (first use, cached in "
                      f"{tmp_path / 'cache' / 'laws'}) ...")
    assert err[1].startswith(f"foptsmc: compiled law {law.name} for robot ur5 in ")
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    with tempfile.TemporaryDirectory() as other:
        monkeypatch.setenv("FOPTSMC_CACHE_DIR", other)
        with pytest.raises(foptsmc.FoptsmcError, match="configuring robot broken_arm"):
            foptsmc.Robot.from_urdf(DATA / "two_link.urdf", name="broken_arm")
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 2 and err[1].startswith("foptsmc: failed to compile robot broken_arm in ")
