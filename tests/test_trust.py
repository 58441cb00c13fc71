"""Issue 31, "Trust every cache and every error": one exception family, names checked before
CasADi sees them, bounded trajectory nesting, the CLI's repeated --param."""
from __future__ import annotations

import pathlib
import subprocess
import sys

import numpy as np
import pytest

import foptsmc
from foptsmc import cli
from foptsmc.sweep import spec as sweep_spec

DATA = pathlib.Path(__file__).resolve().parent / "data"
URDF = DATA / "two_link.urdf"
BIG = 10 ** 400  # a Python int beyond the float64 range


def test_the_exception_family():
    """SpecError was a plain ValueError outside FoptsmcError; SweepError too."""
    from foptsmc.sweep.store import SweepError
    assert issubclass(sweep_spec.SpecError, foptsmc.InvalidInputError)
    assert issubclass(sweep_spec.SpecError, foptsmc.FoptsmcError)
    assert issubclass(sweep_spec.SpecError, ValueError)
    assert issubclass(SweepError, foptsmc.FoptsmcError) and issubclass(SweepError, ValueError)


@pytest.mark.parametrize("call", [
    lambda: foptsmc.Controller(law="computed_torque", params={"kp": BIG}),
    lambda: foptsmc.Controller(law="computed_torque", params={"kp": [1.0, BIG, 1.0]}),
    lambda: foptsmc.Controller().set_params(a1=BIG),
    lambda: foptsmc.FoPtSMCParams(a1=BIG),
    lambda: foptsmc.BaselineParams(g1=BIG),
    lambda: foptsmc.Robot.from_urdf(URDF, damping=BIG),
    lambda: foptsmc.Robot.from_urdf(URDF, armature=[BIG, 0.0]),
    lambda: foptsmc.Robot.from_urdf(URDF, friction=BIG),
    lambda: foptsmc.Robot.from_urdf(URDF, home=[BIG, 0.0]),
    lambda: foptsmc.Robot.from_mjcf(foptsmc.robots.mjcf_path("panda"), damping=BIG),
], ids=["law-params", "law-params-row", "set_params", "FoPtSMCParams", "BaselineParams",
        "urdf-damping", "urdf-armature", "urdf-friction", "urdf-home", "mjcf-damping"])
def test_numbers_beyond_float64_are_invalid_input(call):
    """Before: a raw OverflowError from float()."""
    with pytest.raises(foptsmc.InvalidInputError, match="too large"):
        call()


_LAW_TEMPLATE = '''
import math
from foptsmc.symbolic.law import Law, Param
def torque(i, _s, _a):
    return -i.k[{param!r}] * i.e, i.e, None
LAW = Law(name={name!r}, title="t", torque=torque,
          params=(Param({param!r}, 1.0, 0.0, math.inf, per_joint=True),))
'''


@pytest.mark.parametrize("name", ["ab_", "a__b", "x\n", "_a", "a" * 33])
@pytest.mark.parametrize("where", ["law", "param"])
def test_names_casadi_refuses_are_refused_first(tmp_path, name, where):
    """Before: ``ab_`` and ``a__b`` passed the name check, then CasADi refused the function
    names built from them (``..._ab__torque``); ``kp\\n`` passed ``re.match("^...$")`` and
    was generated, compiled and could not be set by name."""
    law = tmp_path / "law.py"
    law.write_text(_LAW_TEMPLATE.format(name=name if where == "law" else "mine",
                                        param=name if where == "param" else "kp"))
    with pytest.raises(foptsmc.InvalidInputError, match="single '_'") as err:
        foptsmc.Law.from_file(law)
    assert repr(name) in str(err.value)


@pytest.mark.parametrize("name", ["ab_", "a__b", "x\n", "_a"])
def test_robot_names_follow_the_same_rule(name):
    with pytest.raises(foptsmc.InvalidInputError, match="single '_'"):
        foptsmc.Robot.from_urdf(URDF, name=name)


def test_the_identifier_rule_accepts_plain_names():
    from foptsmc.symbolic.robot import is_identifier
    for ok in ("kp", "tau_max", "a1_b2", "x" * 32):
        assert is_identifier(ok, 32)
    for bad in ("kp\n", "a__b", "ab_", "_a", "Kp", "1a", "x" * 33, "", None, "a-b"):
        assert not is_identifier(bad, 32)


@pytest.mark.parametrize("call", [
    lambda: sweep_spec.load("a" * 5000 + ".toml"),
    lambda: sweep_spec.load({"robot": {"urdf": "a" * 5000}}),
    lambda: sweep_spec.load({"robot": {"mjcf": "/" + "b" * 5000}}),
    lambda: foptsmc.Law.from_file("/" + "c" * 5000 + ".py"),
], ids=["spec-file", "spec-urdf", "spec-mjcf", "law-file"])
def test_over_long_paths_are_invalid_input(call):
    """Before: a raw OSError (ENAMETOOLONG) from is_file()."""
    with pytest.raises(foptsmc.InvalidInputError):
        call()


def test_a_law_file_whose_code_fails_is_invalid_input(tmp_path):
    law = tmp_path / "broken.py"
    law.write_text("raise KeyError('from the law file')\n")
    with pytest.raises(foptsmc.InvalidInputError, match="KeyError"):
        foptsmc.Law.from_file(law)


def test_trajectory_nesting_is_capped_at_composition():
    """Before: smooth starts nested about 30 000 deep segfaulted in evaluate (one C recursion
    per level).  Now FOP_TRAJECTORY_MAX_DEPTH trajectories at most, refused when composed."""
    from foptsmc._ffi import lib
    cap = lib.FOP_TRAJECTORY_MAX_DEPTH
    assert cap >= 2
    tr = foptsmc.Trajectory.paper()
    for _ in range(cap - 1):
        tr = tr.smooth_start([0.1, 0.2, 0.3], 0.5)
    q, qd, qdd = tr.evaluate(0.25)
    assert np.isfinite(q).all() and np.isfinite(qd).all() and np.isfinite(qdd).all()
    with pytest.raises(foptsmc.InvalidInputError, match="FOP_TRAJECTORY_MAX_DEPTH"):
        tr.smooth_start([0.1, 0.2, 0.3], 0.5)


def test_deep_nesting_cannot_crash_the_process():
    """The issue's reproducer in a subprocess (a segfault there fails the test)."""
    code = """
import foptsmc
tr = foptsmc.Trajectory.paper()
try:
    for _ in range(30000):
        tr = tr.smooth_start([0.1, 0.2, 0.3], 0.5)
    tr.evaluate(0.1)
    print("evaluated")
except foptsmc.InvalidInputError as exc:
    print("refused")
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-2000:])
    assert proc.stdout.strip() == "refused"


def test_repeated_param_on_the_cli_is_an_error_naming_it(capsys):
    """Before: ``--param kp=1 --param kp=2`` kept 2 silently."""
    rc = cli.main(["run", "--controller", "computed_torque", "--param", "kp=100",
                   "--param", "kd=10", "--param", "kp=200", "--t-final", "0.001"])
    out, err = capsys.readouterr()
    assert rc != 0
    assert "--param kp is given twice" in err


def test_a_law_that_cannot_be_generated_is_invalid_input(tmp_path):
    """A user law whose torque has the wrong shape: CasADi's error as an InvalidInputError
    naming the law and the robot (before it escaped as CasADi's RuntimeError or a
    ValueError)."""
    law = tmp_path / "wrong_shape.py"
    law.write_text('''
import casadi as ca
from foptsmc.symbolic.law import Law
def torque(i, _s, _a):
    return ca.vertcat(i.e, i.e), i.e, None   # 2 n values for n joints
LAW = Law(name="wrong_shape", title="t", torque=torque, params=())
''')
    robot = foptsmc.Robot.from_urdf(URDF, name="two_link")
    with pytest.raises(foptsmc.InvalidInputError, match="wrong_shape cannot be generated"):
        foptsmc.Controller(robot=robot, law=foptsmc.Law.from_file(law), dt=1e-3)
