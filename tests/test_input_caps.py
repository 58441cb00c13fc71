"""Caps on every input and the type checks of issue 21 ("Untrusted robot files"): each
reproducer of the review is refused quickly with a message naming what is wrong."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

import foptsmc
from foptsmc import budget, cli, sweep
from foptsmc.sweep import spec as spec_mod
from foptsmc.sweep.store import Store, SweepError
from foptsmc.symbolic import urdf, urdf_checks

BAD = (foptsmc.InvalidInputError,)


def _urdf(joint_origin='xyz="0 0 0.3" rpy="0 0 0"', inertial_origin='xyz="0 0 0.15"',
          axis="0 0 1", extra_links=0) -> str:
    links = "".join(f'<link name="x{i}"/>' for i in range(extra_links))
    joints = "".join(f'<joint name="f{i}" type="fixed"><parent link="base"/>'
                     f'<child link="x{i}"/></joint>' for i in range(extra_links))
    return (f'<robot name="r"><link name="base"/>{links}{joints}'
            f'<link name="l0"><inertial><origin {inertial_origin}/><mass value="2"/>'
            f'<inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
            f'</link><joint name="j0" type="revolute"><parent link="base"/><child link="l0"/>'
            f'<origin {joint_origin}/><axis xyz="{axis}"/>'
            f'<limit lower="-3" upper="3" effort="100" velocity="3"/></joint></robot>')


# --- URDF numbers, sizes, counts ----------------------------------------------------------
@pytest.mark.parametrize("joint_origin, inertial_origin, axis, words", [
    ('xyz="nan 0 0"', 'xyz="0 0 0.15"', "0 0 1", ["joint 'j0'", "xyz", "finite"]),
    ('rpy="0 inf 0"', 'xyz="0 0 0.15"', "0 0 1", ["joint 'j0'", "rpy", "finite"]),
    ('rpy="1e308 0 0"', 'xyz="0 0 0.15"', "0 0 1", ["joint 'j0'", "rpy", "out of range"]),
    ('xyz="0 0 1e308"', 'xyz="0 0 0.15"', "0 0 1", ["joint 'j0'", "xyz", "out of range"]),
    ('xyz="0 0 0.3"', 'xyz="0 NaN 0"', "0 0 1", ["link 'l0'", "inertial", "finite"]),
    ('xyz="0 0 0.3"', 'rpy="-inf 0 0"', "0 0 1", ["link 'l0'", "rpy"]),
    ('xyz="0 0 0.3"', 'xyz="0 0 0.15"', "0 0 1e-320", ["joint 'j0'", "axis"]),
    ('xyz="0 0 0.3"', 'xyz="0 0 0.15"', "0 0 1e300", ["joint 'j0'", "axis"]),
    ('xyz="0 0 0.3"', 'xyz="0 0 0.15"', "0 nan 1", ["joint 'j0'", "axis"]),
    ('xyz="0 0"', 'xyz="0 0 0.15"', "0 0 1", ["joint 'j0'", "three numbers"]),
])
def test_urdf_numbers_must_be_finite_and_in_range(joint_origin, inertial_origin, axis, words):
    """Issue 21: NaN, Inf and 1e308 in <origin> were accepted (a NaN rotation loaded, then
    every step failed; a NaN was reported as "moves no mass"); an axis of 1e-320 raised
    ZeroDivisionError."""
    with pytest.raises(urdf.URDFError) as err:
        urdf.load(_urdf(joint_origin, inertial_origin, axis))
    message = str(err.value)
    assert all(w in message for w in words), message
    assert "moves no mass" not in message


def test_urdf_in_range_numbers_still_load():
    model = urdf.load(_urdf('xyz="0 0 0.3" rpy="3.14159 -1.5 900"', 'xyz="0 0 0.15"',
                            "0 0 2e-9"))
    assert model.n == 1


def test_urdf_size_and_counts_are_capped():
    """Issue 21: a 35 MB URDF of 300 000 fixed links did not load in 300 s (2 GB)."""
    big = _urdf() + " " * (urdf_checks.MAX_BYTES + 1)
    start = time.perf_counter()
    with pytest.raises(urdf.URDFError, match=f"at most {urdf_checks.MAX_BYTES}"):
        urdf.load(big)
    with pytest.raises(urdf.URDFError, match=r"10002 <link>.*at most 10000"):
        urdf.load(_urdf(extra_links=urdf_checks.MAX_ELEMENTS))
    assert time.perf_counter() - start < 30  # refused, not loaded (generous: shared CI)
    with pytest.raises(foptsmc.InvalidInputError, match="bytes"):
        foptsmc.Robot.from_urdf(big)


# --- budget: the bisection ends -------------------------------------------------------------
def test_budget_rtol_below_float_spacing_is_refused(capsys):
    """Issue 21: `foptsmc budget --rtol 1e-16` never returned."""
    for fn, args in ((budget.shortest_time_for_budget, ()),
                     (budget.largest_box_for_budget, (1.0, 1.0))):
        with pytest.raises(foptsmc.InvalidInputError, match="rtol"):
            fn(*args, rtol=1e-16)
    rc = cli.main(["budget", "--rtol", "1e-16"])
    err = capsys.readouterr().err
    assert rc == 2 and "rtol" in err and "Traceback" not in err


def test_bisection_stops_at_adjacent_doubles():
    """With the smallest rtol accepted the bisection still ends: at the tolerance or where
    no double lies between the ends (a threshold between two adjacent doubles)."""
    threshold = 1.0 + 3 * np.finfo(float).eps
    steps = []

    def step(x):
        steps.append(x)
        return x >= threshold, None

    good, bad = budget._bisect((2.0, None), (0.5, None), budget.MIN_RTOL, step)
    assert good[0] >= threshold > bad[0]
    assert good[0] / bad[0] <= 1 + budget.MIN_RTOL or np.nextafter(bad[0], 3) >= good[0]
    assert len(steps) < 200
    # rtol 0 (not accepted from users): still ends, at adjacent doubles
    good, bad = budget._bisect((2.0, None), (0.5, None), 0.0, step)
    assert np.nextafter(bad[0], 3.0) == good[0]


def test_budget_trajectory_type_is_checked():
    with pytest.raises(foptsmc.InvalidInputError, match="trajectory"):
        budget.shortest_time_for_budget(trajectory="paper")
    with pytest.raises(foptsmc.InvalidInputError, match="trajectory"):
        budget.largest_box_for_budget(1.0, 1.0, trajectory=[0.1, 0.2, 0.3])


# --- sweep: sizes capped before allocation ---------------------------------------------------
def _spec(**axes):
    return {"controllers": [{"label": "f", "kind": "foptsmc"}], "axes": axes}


@pytest.mark.parametrize("raw, words", [
    (_spec(t_final={"linspace": [0.1, 1.0, 10**9]}), ["linspace[2]", "<= 100000"]),
    ({**_spec(error_size={"uniform": [0.0, 1.0]}),
      "sweep": {"mode": "random", "samples": 10**9}}, ["sweep.samples", "<= 1000000"]),
    (_spec(t_final={"linspace": [0.1, 1.0, 10**4]}, error_size={"linspace": [0, 1, 10**4]}),
     ["100000000 runs", "at most 10000000"]),
    (_spec(t_final=list(np.linspace(0.1, 1, 100_001))), ["100001 values"]),
])
def test_sweep_sizes_are_capped_before_allocation(raw, words):
    """Issue 21: one TOML line with a 10^9-point axis or 10^9 samples made sweep.load
    allocate 7.45 GiB.  Now refused at once, the count in the message."""
    start = time.perf_counter()
    with pytest.raises(sweep.SpecError) as err:
        sweep.load(raw)
    assert time.perf_counter() - start < 20
    assert all(w in str(err.value) for w in words), str(err.value)


@pytest.mark.parametrize("raw, key", [
    ({**_spec(), "sweep": {"name": ["x"]}}, "sweep.name"),
    ({**_spec(), "sweep": {"mode": {"a": 1}}}, "sweep.mode"),
    ({**_spec(), "sweep": {"seed": 10**400}}, "sweep.seed"),
    ({**_spec(), "sweep": {"batch_size": 2**70}}, "sweep.batch_size"),
    ({**_spec(), "trajectory": {"kind": ["around"]}}, "trajectory.kind"),
    ({"controllers": [{"label": "f", "kind": {"x": 1}}]}, "controllers[0].kind"),
    ({"controllers": [{"label": "f", "params": {"a3": 10**400}}]}, "params.a3"),
    (_spec(t_final={"values": [[1.0]]}), "axes.t_final"),
    ({**_spec(), "robot": {"name": ["ur5"]}}, "robot.name"),
    ({**_spec(t_final=[1.0, 2.0], dt=[1e-4]), "maps": [{"x": ["t_final"], "y": "dt"}]},
     "maps[0].x"),
])
def test_sweep_wrong_types_are_spec_errors(raw, key):
    with pytest.raises(sweep.SpecError, match=key.replace("[", r"\[").replace("]", r"\]")):
        sweep.load(raw)


def test_corrupted_batch_says_to_delete_it(tmp_path):
    """Issue 21: a corrupted Parquet batch blocked the sweep's resume and the message did
    not say to delete it."""
    s = sweep.load(_spec(t_final=[0.01]))
    store = Store(tmp_path / "out", s).open()
    bad = store.path(0)
    bad.parent.mkdir(parents=True, exist_ok=True)
    bad.write_bytes(b"PAR1 not really parquet")
    with pytest.raises(SweepError) as err:
        store.done()
    assert str(bad) in str(err.value) and "delete it" in str(err.value)
    with pytest.raises(SweepError, match="delete it"):
        store.read(1)


# --- entry points ---------------------------------------------------------------------------
@pytest.mark.parametrize("amplitude", ["0.5", True, None, math.nan, -0.1, [0.1]])
def test_trajectory_around_checks_amplitude(amplitude):
    with pytest.raises(BAD, match="amplitude"):
        foptsmc.Trajectory.around(foptsmc.Robot.puma560(), amplitude=amplitude)


def test_trajectory_around_checks_robot():
    with pytest.raises(BAD, match="robot"):
        foptsmc.Trajectory.around("puma560")


@pytest.mark.parametrize("name", [["ur5"], None, 5, b"ur5"])
def test_robot_builtin_checks_type(name):
    with pytest.raises(BAD, match="must be a str"):
        foptsmc.Robot.builtin(name)


@pytest.mark.parametrize("kwargs, word", [
    ({"path": 123}, "urdf"), ({"path": None}, "urdf"), ({"path": ["a.urdf"]}, "urdf"),
    ({"joints": 5}, "joints"), ({"joints": ["j0", 1]}, "joints"), ({"name": 3}, "name"),
    ({"root": ["base"]}, "root"), ({"tip": 1.0}, "tip"), ({"home": "0"}, "home"),
    ({"home": [True]}, "home"), ({"path": "/nonexistent\0file"}, "URDF"),
    ({"path": '<robot name="a\ud800"/>'}, "surrogate"),
])
def test_robot_from_urdf_checks_argument_types(kwargs, word):
    args = {"path": _urdf(), **kwargs}
    path = args.pop("path")
    with pytest.raises(BAD, match=word):
        foptsmc.Robot.from_urdf(path, **args)


@pytest.mark.parametrize("t0", ["1", None, math.nan, [0.5], True])
def test_max_abs_error_after_checks_t0(t0):
    run = foptsmc.simulate(t_final=1e-3)
    with pytest.raises(BAD, match="t0"):
        run.max_abs_error_after(t0)
    assert math.isfinite(run.max_abs_error_after(0.0))


@pytest.mark.parametrize("params", [0, "", [], (), False, {}])
def test_predefined_time_bound_falsy_args_are_not_defaults(params):
    with pytest.raises(BAD, match="FoPtSMCParams"):
        foptsmc.predefined_time_bound(params)
    assert foptsmc.predefined_time_bound(None) == foptsmc.predefined_time_bound()


@pytest.mark.parametrize("T1, T2, n", [(1e-300, 1.0, 3), (1e300, 1e300, 3), (1e-9, 1e9, 40),
                                        (5e-324, 5e-324, 1), (1e308, 1e-308, 2)])
def test_gains_for_settling_time_returns_only_bounded_designs(T1, T2, n):
    """Issue 21: for extreme valid inputs gains_for_settling_time returned gains that
    predefined_time_bound refuses.  Now: either refused, or the bound is finite."""
    try:
        p = foptsmc.gains_for_settling_time(T1, T2, n=n)
    except foptsmc.InvalidInputError as exc:
        assert "T1" in str(exc)
        return
    t1, t2 = foptsmc.predefined_time_bound(p, n=n)
    assert math.isfinite(t1) and math.isfinite(t2) and t1 > 0 and t2 > 0


def test_version_with_extra_arguments_is_an_error(capsys):
    """Issue 21: `foptsmc --version extra` exited 0."""
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version", "extra"])
    assert exc.value.code == 2
    assert "--version" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0


def test_batch_with_a_bad_byte_in_its_schema_says_to_delete_it(tmp_path):
    """Found by the fuzz of issue 21 (scale 10): a batch file with byte 0x80 written at
    offset 259 (a column name in the footer) made pyarrow raise UnicodeDecodeError, not a
    SweepError."""
    s = sweep.load(_spec(t_final=[0.01]))
    store = Store(tmp_path / "out", s).open()
    store.batch_dir.mkdir(parents=True, exist_ok=True)
    store.write(0, {"run": np.arange(3, dtype=np.int64), "value": np.array([0.1, 0.2, 0.3])})
    data = bytearray(store.path(0).read_bytes())
    data[259:260] = b"\x80"
    store.path(0).write_bytes(bytes(data))
    with pytest.raises(SweepError, match="delete it"):
        store.done()
