"""Property-based fuzzing of the public Python API (issue "Hardening", Python part).

Every call either returns finite outputs or raises InvalidInputError / FoptsmcError --
never TypeError, OverflowError, ZeroDivisionError, MemoryError or a crash -- and a rejected
Controller.step leaves the controller as it was (its next torque equals, bit for bit, that
of a twin which never saw the bad call).  Bounded and reproducible: derandomize=True, no
example database, max_examples chosen so that the file runs in well under a minute.
"""
from __future__ import annotations

import os

import math

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

import foptsmc  # noqa: E402
from foptsmc import model  # noqa: E402
from foptsmc._ffi import lib  # noqa: E402

ALLOWED = (foptsmc.InvalidInputError, foptsmc.FoptsmcError)
#: Examples run per test; tests/conftest.py reports them (and the calls below) in the
#: terminal summary of the run that made them, summed over xdist workers
#: (FOPTSMC_FUZZ_REPORT=PATH also writes them as JSON).
COUNTS: dict[str, int] = {}
#: Per function: (calls that returned, calls refused with an allowed error).
OUTCOMES: dict[str, tuple[int, int]] = {}


#: FOPTSMC_FUZZ_SCALE=k multiplies every budget (a long local run; CI uses 1).
SCALE = max(1, int(os.environ.get("FOPTSMC_FUZZ_SCALE", "1")))


def fuzz(n: int):
    return settings(max_examples=n * SCALE, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck), print_blob=True)


def count(name: str) -> None:
    COUNTS[name] = COUNTS.get(name, 0) + 1


# --- strategies ----------------------------------------------------------------------------
SPECIAL_FLOATS = st.sampled_from([0.0, -0.0, math.nan, math.inf, -math.inf, 1e308, -1e308,
                                  5e-324, 1e-300, 1e300, 1.7976931348623157e308])
FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), SPECIAL_FLOATS,
                   st.floats(-10, 10))
INTS = st.one_of(st.integers(-10, 10), st.sampled_from([2**31, 2**63, 10**400, -10**400,
                                                        10**1000]))
SCALARS = st.one_of(
    FLOATS, INTS, st.booleans(), st.complex_numbers(max_magnitude=1e3), st.none(),
    st.text(max_size=4), st.sampled_from(["1.0", "nan", b"1", "1e-4"]),
    st.builds(np.float32, st.floats(-1e3, 1e3, width=32)), st.builds(np.int64, st.integers(-9, 9)),
    st.just(np.bool_(True)), st.just(np.float64("nan")))
DTYPES = st.sampled_from(["f8", "f4", "f2", "i8", "i4", "u1", "?", "c16", "U3", "M8[D]",
                          "m8[s]", "O", "g"])


@st.composite
def ndarrays(draw, n=None, max_dims=2):
    dtype = np.dtype(draw(DTYPES))
    if n is not None and draw(st.booleans()):
        shape = (n,)
    else:
        shape = draw(hnp.array_shapes(min_dims=0, max_dims=max_dims, min_side=0, max_side=4))
    if dtype.kind == "O":
        return np.array(draw(st.lists(SCALARS, min_size=int(np.prod(shape)),
                                      max_size=int(np.prod(shape)))) + [None],
                        dtype=object)[:-1].reshape(shape)
    if dtype == np.dtype("g"):
        return np.array(draw(hnp.arrays("f8", shape)), dtype="g") * np.longdouble(
            draw(st.sampled_from([1.0, 1e300])))
    return draw(hnp.arrays(dtype, shape))


def mostly(good, bad, weight: int = 6):
    """``good`` about weight / (weight + 1) of the time, else ``bad``."""
    return st.integers(0, weight).flatmap(lambda i: bad if i == weight else good)


def vectors(n: int):
    """Anything a user might pass for a vector of n numbers, good and bad."""
    good = st.one_of(hnp.arrays("f8", n, elements=st.floats(-3, 3)),
                     st.lists(st.floats(-3, 3), min_size=n, max_size=n))
    return mostly(good, st.one_of(ndarrays(n), st.lists(SCALARS, min_size=max(n - 1, 0),
                                                          max_size=n + 1),
                                  st.tuples(*[st.one_of(FLOATS, INTS)] * n), SCALARS), 8)


#: Calls of the public API made through checked() / refused() (for the report).
CALLS = [0]


def refused(fn, *args, allowed=ALLOWED, **kwargs):
    """fn(...) must raise an allowed error: the arguments are invalid by construction.  A
    return is a silent acceptance (the test fails); another exception, a wrong type."""
    key = getattr(fn, "__qualname__", "call")
    CALLS[0] += 1
    try:
        out = fn(*args, **kwargs)
    except allowed:
        OUTCOMES[key] = OUTCOMES.get(key, (0, 0))[0], OUTCOMES.get(key, (0, 0))[1] + 1
        return
    raise AssertionError(f"silent acceptance: {key}{args!r:.200} {kwargs!r:.200} -> {out!r:.80}")


def checked(fn, *args, **kwargs):
    """fn(...) or None if it raised an allowed error; any other exception fails the test."""
    key = getattr(fn, "__qualname__", "call")
    CALLS[0] += 1
    try:
        out = fn(*args, **kwargs)
    except ALLOWED:
        OUTCOMES[key] = OUTCOMES.get(key, (0, 0))[0], OUTCOMES.get(key, (0, 0))[1] + 1
        return None
    OUTCOMES[key] = OUTCOMES.get(key, (0, 0))[0] + 1, OUTCOMES.get(key, (0, 0))[1]
    return out


def assert_finite(*arrays):
    for a in arrays:
        assert np.all(np.isfinite(np.asarray(a, dtype=float))), a


# --- Controller.step -----------------------------------------------------------------------
GOOD_Q = np.array([0.1, -0.2, 0.3])
GOOD_QD = np.array([0.0, 0.05, -0.1])


@fuzz(1000)
@given(t=mostly(st.floats(0, 10), st.one_of(FLOATS, SCALARS)), q=vectors(3), qd=vectors(3),
       desired=st.one_of(st.none(), st.tuples(vectors(3), vectors(3), vectors(3))),
       controller=st.sampled_from(["foptsmc", "baseline"]), warm=st.integers(0, 3))
def test_controller_step(t, q, qd, desired, controller, warm):
    count("Controller.step")
    ctl, twin = foptsmc.Controller(controller=controller), \
        foptsmc.Controller(controller=controller)
    for k in range(warm):
        np.testing.assert_array_equal(ctl.step(k * 1e-4, GOOD_Q, GOOD_QD),
                                      twin.step(k * 1e-4, GOOD_Q, GOOD_QD))
    args = (t, q, qd) + (desired or ())
    tau = checked(ctl.step, *args)
    if tau is not None:
        assert tau.shape == (3,)
        assert_finite(tau, ctl.sigma)
        np.testing.assert_array_equal(twin.step(*args), tau)  # deterministic
    t_next = (warm + 1) * 1e-4
    np.testing.assert_array_equal(ctl.step(t_next, GOOD_Q, GOOD_QD),
                                  twin.step(t_next, GOOD_Q, GOOD_QD))
    np.testing.assert_array_equal(ctl.sigma, twin.sigma)


@fuzz(200)
@given(dt=mostly(st.floats(1e-6, 1e-2), st.one_of(FLOATS, SCALARS)), fractional=st.one_of(
    st.none(), st.fixed_dictionaries({"method": st.sampled_from(["soe", "gl", "x", 1])},
                                     optional={"memory": mostly(st.integers(1, 3000),
                                                                st.one_of(INTS, FLOATS)),
                                               "horizon": mostly(st.floats(1e-2, 1e4),
                                                                 st.one_of(FLOATS, SCALARS)),
                                               "tolerance": mostly(st.floats(1e-12, 1e-3),
                                                                   st.one_of(FLOATS, SCALARS))}),
    st.dictionaries(st.text(max_size=3), SCALARS, max_size=2)))
def test_controller_create(dt, fractional):
    count("Controller()")
    ctl = checked(foptsmc.Controller, dt=dt, fractional=fractional)
    if ctl is not None:
        assert math.isfinite(ctl.dt) and ctl.dt > 0
        tau = checked(ctl.step, 0.0, GOOD_Q, GOOD_QD)
        if tau is not None:
            assert_finite(tau)


# --- parameters ----------------------------------------------------------------------------
FOP_FIELDS = [f for f in foptsmc.FoPtSMCParams.__dataclass_fields__]
BASE_FIELDS = [f for f in foptsmc.BaselineParams.__dataclass_fields__]


@fuzz(500)
@given(kind=st.sampled_from(["foptsmc", "baseline"]), data=st.data())
def test_params(kind, data):
    count("params")
    cls, fields = ((foptsmc.FoPtSMCParams, FOP_FIELDS) if kind == "foptsmc"
                   else (foptsmc.BaselineParams, BASE_FIELDS))
    values = data.draw(st.dictionaries(st.sampled_from(fields),
                                       mostly(st.floats(0.01, 0.99), st.one_of(FLOATS, SCALARS)),
                                       max_size=4))
    p = checked(cls, **values)
    if p is not None:
        for name in fields:
            v = getattr(p, name)
            assert type(v) is float and math.isfinite(v)
        if kind == "foptsmc":
            bounds = checked(foptsmc.predefined_time_bound, p)
            if bounds is not None:
                assert all(math.isfinite(b) and b > 0 for b in bounds)


@fuzz(300)
@given(T1=mostly(st.floats(1e-3, 1e3), st.one_of(FLOATS, SCALARS)),
       T2=mostly(st.floats(1e-3, 1e3), st.one_of(FLOATS, SCALARS)),
       eta=mostly(st.floats(0.01, 0.99), SCALARS),
       n=mostly(st.integers(1, 40), st.one_of(INTS, FLOATS)))
def test_gains_for_settling_time(T1, T2, eta, n):
    count("gains_for_settling_time")
    p = checked(foptsmc.gains_for_settling_time, T1, T2, eta=eta, n=n)
    if p is not None:
        assert all(math.isfinite(getattr(p, f)) for f in FOP_FIELDS)


# --- fractional engine ---------------------------------------------------------------------
@fuzz(400)
@given(order=mostly(st.floats(0.01, 1.99), st.one_of(FLOATS, SCALARS)),
       dt=mostly(st.floats(1e-6, 1e-1), st.one_of(FLOATS, SCALARS)),
       channels=mostly(st.sampled_from([1, 2, 3]), st.one_of(st.integers(-1, 70), INTS,
                                                             SCALARS)),
       method=mostly(st.sampled_from(["soe", "gl"]), st.sampled_from(["bad", None, 1])),
       memory=mostly(st.one_of(st.none(), st.integers(1, 3000)),
                     st.one_of(st.integers(-1, 0), st.sampled_from([10**7, 2**31]))),
       horizon=st.one_of(st.none(), st.none(), st.floats(1e-3, 1e5), FLOATS),
       tolerance=st.one_of(st.none(), st.none(), st.floats(1e-14, 1e-2), FLOATS),
       xs=st.lists(mostly(st.one_of(vectors(2), vectors(1), st.floats(-3, 3)),
                          st.one_of(vectors(3), SCALARS)), max_size=6),
       run=mostly(st.integers(0, 50).flatmap(lambda n: st.one_of(
           hnp.arrays("f8", (n,), elements=st.floats(-3, 3)),
           hnp.arrays("f8", (n, 2), elements=st.floats(-3, 3)))), ndarrays(max_dims=2), 3))
def test_fractional(order, dt, channels, method, memory, horizon, tolerance, xs, run):
    count("FractionalDerivative")
    d = checked(foptsmc.FractionalDerivative, order, dt, channels=channels, method=method,
                memory=memory, horizon=horizon, tolerance=tolerance)
    if d is None:
        return
    assert isinstance(d.past_horizon, bool)
    for x in xs:
        before = d.samples
        y = checked(d.step, x)
        if y is None:
            assert d.samples == before, "a rejected sample is not committed"
        else:
            assert y.shape == (d.channels,)
            assert_finite(y)
    out = checked(d.run, run)
    if out is not None:
        assert out.shape[1] == d.channels
        assert_finite(out)


# --- trajectories ---------------------------------------------------------------------------
@fuzz(300)
@given(center=mostly(vectors(3), ndarrays(max_dims=1)),
       amplitude=mostly(st.one_of(st.floats(-2, 2), vectors(3)), SCALARS),
       omega=mostly(st.one_of(st.floats(-10, 10), vectors(3)), st.one_of(SCALARS, FLOATS)),
       phase=st.one_of(st.none(), st.floats(-4, 4), vectors(3)),
       ts=st.lists(mostly(st.floats(-1e3, 1e3), st.one_of(FLOATS, SCALARS)), max_size=3))
def test_trajectory_sinusoid(center, amplitude, omega, phase, ts):
    count("Trajectory.sinusoid")
    tr = checked(foptsmc.Trajectory.sinusoid, center, amplitude, omega, phase)
    if tr is None:
        return
    for t in ts + [0.0]:
        out = checked(tr.evaluate, t)
        if out is not None:
            assert_finite(*out)
            assert all(o.shape == (tr.n,) for o in out)


@fuzz(300)
@given(t=mostly(st.lists(st.floats(-5, 5), min_size=2, max_size=6, unique=True).map(sorted),
                st.one_of(st.lists(st.one_of(FLOATS, SCALARS), max_size=5),
                          ndarrays(max_dims=2)), 4),
       q=mostly(st.lists(st.floats(-3, 3), min_size=6, max_size=6), ndarrays(max_dims=2), 4),
       qd=st.one_of(st.none(), st.none(), ndarrays(max_dims=2)),
       ts=st.lists(st.one_of(st.floats(-6, 6), FLOATS), max_size=3))
def test_trajectory_from_samples(t, q, qd, ts):
    count("Trajectory.from_samples")
    if isinstance(q, list) and isinstance(t, list) and len(q) != len(t):
        q = q[:len(t)] + [0.0] * (len(t) - len(q))
    tr = checked(foptsmc.Trajectory.from_samples, t, q, qd)
    if tr is None:
        return
    for s in ts:
        out = checked(tr.evaluate, s)
        if out is not None:
            assert_finite(*out)


# --- model terms ----------------------------------------------------------------------------
@fuzz(400)
@given(q=vectors(3), qd=vectors(3), t=mostly(st.floats(-1e3, 1e3), st.one_of(FLOATS, SCALARS)))
def test_model(q, qd, t):
    count("model")
    robot = foptsmc.Robot.puma560()
    for fn, args in ((model.mass_matrix, (q,)), (model.coriolis_matrix, (q, qd)),
                     (model.gravity, (q,)), (model.paper_trajectory, (t,)),
                     (robot.mass_matrix, (q,)), (robot.bias, (q, qd)),
                     (robot.gravity, (q,)), (robot.coriolis_matrix, (q, qd))):
        out = checked(fn, *args)
        if out is not None:
            assert_finite(*(out if isinstance(out, tuple) else (out,)))


# --- simulate -------------------------------------------------------------------------------
@fuzz(300)
@given(t_final=mostly(st.floats(0, 2e-3), st.one_of(FLOATS, SCALARS)),
       dt=mostly(st.floats(1e-5, 1e-3), st.sampled_from([0.0, -1e-4, math.nan, True, "1e-4",
                                                         1e300])),
       substeps=mostly(st.integers(1, 8), st.sampled_from(
           [0, -1, lib.FOP_MAX_SUBSTEPS + 1, 2**31, 2**31 - 1, 10**400, 2.0, True])),
       q0=st.one_of(st.none(), vectors(3)), qd0=st.one_of(st.none(), vectors(3)),
       controller=st.sampled_from(["foptsmc", "baseline"]),
       fractional=st.one_of(st.none(), st.just({"method": "gl", "memory": 100}),
                            st.just({"method": "gl", "tolerance": 1e-8})))
def test_simulate(t_final, dt, substeps, q0, qd0, controller, fractional):
    count("simulate (C)")
    run = checked(foptsmc.simulate, controller, t_final=t_final, dt=dt, substeps=substeps,
                  q0=q0, qd0=qd0, fractional=fractional)
    if run is not None:
        assert_finite(run.t, run.q, run.qd, run.tau, run.sigma, run.e)
        assert run.q.shape == (run.t.size, 3)


@fuzz(20)
@given(q0=st.one_of(st.none(), vectors(3),
                    st.sampled_from([[1e300] * 3, [1e150, 0, 0], [0, 1e154, 0]])),
       qd0=st.one_of(st.none(), st.sampled_from([[1e150, 0, 0], [0, 0, 0], [1e10, 0, 0]])),
       controller=st.sampled_from(["foptsmc", "baseline"]))
def test_simulate_reference_fails_like_c(q0, qd0, controller):
    """Same inputs, both backends: both succeed (finite) or both raise the same class."""
    count("simulate (C vs reference)")
    results = []
    for backend in ("c", "python"):
        try:
            run = foptsmc.simulate(controller, backend=backend, t_final=3e-4, q0=q0, qd0=qd0)
            assert_finite(run.q, run.qd, run.tau, run.sigma)
            results.append("ok")
        except foptsmc.InvalidInputError:
            results.append("invalid")
        except foptsmc.FoptsmcError:
            results.append("error")
    assert results[0] == results[1], results


# --- issue 21: the entry points of the review -------------------------------------------------
import dataclasses  # noqa: E402
import pathlib  # noqa: E402

from foptsmc import budget as _budget  # noqa: E402
from foptsmc import sweep as _sweep  # noqa: E402
from foptsmc.sweep.store import Store as _Store, SweepError as _SweepError  # noqa: E402

JUNK = st.one_of(SCALARS, st.lists(SCALARS, max_size=3),
                 st.dictionaries(st.text(max_size=2), SCALARS, max_size=2),
                 st.sampled_from([object(), np.zeros(3), np.array(0.5), b"\x00", float,
                                  pathlib.Path("x"), 10**400, -(2**70)]))


def _is_real(x) -> bool:
    """A real number as the API takes one (a 0-d real array included; bool refused)."""
    if isinstance(x, np.ndarray) and x.ndim == 0 and x.dtype.kind in "fiu":
        return True
    return isinstance(x, (int, float, np.integer, np.floating)) and \
        not isinstance(x, (bool, np.bool_))


def _finite_real(x) -> bool:
    if not _is_real(x):
        return False
    try:
        return math.isfinite(float(x))
    except OverflowError:
        return False


@fuzz(400)
@given(robot=mostly(st.just("robot"), JUNK, 5),
       amplitude=mostly(st.floats(0, 2), st.one_of(JUNK, FLOATS)))
def test_trajectory_around(robot, amplitude):
    count("Trajectory.around")
    is_robot = isinstance(robot, str) and robot == "robot"
    r = foptsmc.Robot.puma560() if is_robot else robot
    valid = is_robot and _finite_real(amplitude) and float(amplitude) >= 0
    if not valid:
        return refused(foptsmc.Trajectory.around, r, amplitude=amplitude)
    tr = checked(foptsmc.Trajectory.around, r, amplitude=amplitude)
    assert tr is not None
    assert_finite(*tr.evaluate(0.3))


#: Arguments of the budget functions, each invalid by construction (a valid set would run
#: closed-loop simulations: every drawn call has at least one of these).
BAD_BUDGET = {
    "trajectory": st.one_of(st.sampled_from(["paper", "default"]), JUNK.filter(
        lambda x: x is not None)),
    "rtol": st.sampled_from([1e-16, 0.0, -0.01, math.nan, math.inf, "0.01", True, None,
                             [0.01], 10**400, 5e-324]),
    "t_min": st.sampled_from([0.0, -1.0, math.nan, "1", None, True]),
    "error": st.sampled_from([-1.0, math.nan, "x", [0.1, 0.2], None]),
    "torque_limit": st.sampled_from([0.0, -5.0, math.nan, "robot", [1.0], [0.0] * 3]),
    "workers": st.sampled_from([0, -1, 2.5, "2", 10**6, True]),
    "dt": st.sampled_from([0.0, -1e-4, math.nan, "1e-4", True, 1e300]),
}


@fuzz(300)
@given(fn=st.sampled_from(["shortest", "largest"]),
       bad=st.lists(st.sampled_from(sorted(BAD_BUDGET)), min_size=1, max_size=3, unique=True),
       data=st.data())
def test_budget_entry_points(fn, bad, data):
    count("budget")
    kwargs = {k: data.draw(BAD_BUDGET[k]) for k in bad}
    if fn == "shortest":
        refused(_budget.shortest_time_for_budget, **kwargs)
    else:
        if "t_min" in kwargs:  # its bracket is in scale, not time
            kwargs["s_min"] = kwargs.pop("t_min")
        refused(_budget.largest_box_for_budget, 1.0, 1.0, **kwargs)


@fuzz(300)
@given(name=st.one_of(JUNK, st.text(max_size=6), st.sampled_from(["puma560", "PUMA560",
                                                                  " ur5", "ur5\0"])))
def test_robot_builtin(name):
    count("Robot.builtin")
    if isinstance(name, str) and name == "puma560":
        assert checked(foptsmc.Robot.builtin, name) is foptsmc.Robot.puma560()
    else:
        refused(foptsmc.Robot.builtin, name)


_URDF = ('<robot name="fz"><link name="base"/><link name="l0"><inertial><mass value="2"/>'
         '<inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
         '</link><joint name="j0" type="revolute"><parent link="base"/><child link="l0"/>'
         '<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="3"/>'
         '</joint></robot>')
BAD_URDF_ARGS = {
    "path": JUNK.filter(lambda x: not isinstance(x, (str, bytes, pathlib.Path))),
    "joints": st.one_of(st.lists(JUNK.filter(lambda x: not isinstance(x, str)), min_size=1,
                                 max_size=2), st.sampled_from([5, 1.0, {"j0": 1}, b"j0"])),
    "root": JUNK.filter(lambda x: x is not None and not isinstance(x, str)),
    "tip": JUNK.filter(lambda x: x is not None and not isinstance(x, str)),
    "name": JUNK.filter(lambda x: x is not None and not isinstance(x, str)),
    "home": st.one_of(st.sampled_from(["0", [True], ["0.1"], [None], 1.0, {"a": 1}]),
                      st.lists(st.sampled_from(["x", True, None, b"1"]), min_size=1)),
}


@fuzz(300)
@given(bad=st.lists(st.sampled_from(sorted(BAD_URDF_ARGS)), min_size=1, max_size=3,
                    unique=True), data=st.data())
def test_robot_from_urdf_argument_types(bad, data):
    """Every call has at least one argument of a wrong type: refused before any build."""
    count("Robot.from_urdf")
    kwargs = {k: data.draw(BAD_URDF_ARGS[k]) for k in bad}
    path = kwargs.pop("path", _URDF)
    refused(foptsmc.Robot.from_urdf, path, **kwargs)


_SPEC = {"sweep": {"name": "fz", "batch_size": 4, "seed": 1},
         "run": {"t_final": 0.01},
         "controllers": [{"label": "f", "kind": "foptsmc", "params": {"a3": 0.5}},
                         {"label": "b", "kind": "baseline"}],
         "axes": {"error_size": {"values": [0.1, 0.2]},
                  "speed": {"linspace": [0.0, 0.5, 3]}},
         "maps": [{"x": "error_size", "y": "speed"}]}
#: Where a value goes, and which Python types the key takes (others must be refused).
_SPEC_KEYS = {
    ("sweep", "name"): (str,), ("sweep", "batch_size"): (int,), ("sweep", "seed"): (int,),
    ("sweep", "mode"): (str,), ("sweep", "band"): (int, float), ("run", "t_final"): (int, float),
    ("run", "dt"): (int, float), ("controllers", 0, "kind"): (str,),
    ("controllers", 0, "label"): (str,), ("controllers", 0, "params", "a3"): (int, float),
    ("axes", "error_size", "values"): (list,), ("axes", "speed", "linspace"): (list,),
    ("maps", 0, "x"): (str,), ("trajectory",): (dict,), ("robot",): (dict,),
    ("axes", "t_final"): (dict, list), ("sweep", "samples"): (int,),
}
SPEC_VALUES = st.one_of(JUNK, st.integers(-3, 10**7), st.sampled_from(
    [10**9, 2**63, 10**400, -1, 0, [10**9], {"linspace": [0, 1, 10**9]},
     {"values": [[1.0]]}, {"uniform": [0, 1]}, "random", "product", [0.0, 1.0, 10**9],
     {"kind": ["around"]}, {"name": ["ur5"]}, {"name": "puma560"}, ["t_final"]]))


@fuzz(600)
@given(key=st.sampled_from(sorted(_SPEC_KEYS, key=repr)), value=SPEC_VALUES)
def test_sweep_load(key, value):
    """One value of a valid spec replaced: a SpecError (or InvalidInputError), never
    another exception; a value of a type the key does not take is refused; an accepted
    spec expands within the caps."""
    count("sweep.load")
    raw = __import__("copy").deepcopy(_SPEC)
    node = raw
    for k in key[:-1]:
        node = node[k]
    node[key[-1]] = value
    allowed = (_sweep.SpecError, foptsmc.FoptsmcError)
    wrong_type = isinstance(value, bool) or not isinstance(value, _SPEC_KEYS[key]) or (
        isinstance(value, float) and not math.isfinite(value))
    if wrong_type:
        return refused(_sweep.load, raw, allowed=allowed)
    CALLS[0] += 1
    a, b = OUTCOMES.get("load", (0, 0))
    try:
        spec = _sweep.load(raw)
    except allowed:
        OUTCOMES["load"] = a, b + 1
        return
    OUTCOMES["load"] = a + 1, b
    plan = _sweep.expand(spec)
    assert plan.runs <= _sweep.spec.MAX_RUNS
    assert plan.runs == _sweep.spec.count_runs(spec.data["controllers"], spec.data["axes"],
                                               spec.data["sweep"])


@fuzz(200)
@given(cut=st.integers(0, 4000), noise=st.binary(max_size=64), where=st.integers(0, 4000))
def test_sweep_damaged_batch(tmp_path_factory, cut, noise, where):
    """A batch file truncated or overwritten anywhere: the sweep's store either reads it
    or says which file to delete (SweepError) -- never a raw Arrow error."""
    count("sweep batch file")
    folder = tmp_path_factory.mktemp("store")
    spec = _sweep.load({"controllers": [{"label": "f"}], "axes": {"t_final": [0.01]}})
    store = _Store(folder, spec).open()
    store.batch_dir.mkdir(parents=True, exist_ok=True)
    rows = {"run": np.arange(3, dtype=np.int64), "value": np.array([0.1, 0.2, 0.3])}
    store.write(0, rows)
    data = bytearray(store.path(0).read_bytes())
    data = data[:cut] if cut < len(data) else data
    if noise:
        at = min(where, len(data))
        data[at:at + len(noise)] = noise
    store.path(0).write_bytes(bytes(data))
    CALLS[0] += 1
    try:
        done = store.done()
        if 0 in done:
            store.read(1)
    except _SweepError as exc:
        assert "delete it" in str(exc) and str(store.path(0)) in str(exc)


@pytest.fixture(scope="module")
def short_run():
    return foptsmc.simulate(t_final=2e-3)


@fuzz(400)
@given(t0=st.one_of(JUNK, FLOATS, st.floats(-1, 1)))
def test_max_abs_error_after(short_run, t0):
    count("SimulationResult.max_abs_error_after")
    if not _is_real(t0) or (not isinstance(t0, (int, np.integer)) and math.isnan(float(t0))):
        return refused(short_run.max_abs_error_after, t0)
    out = checked(short_run.max_abs_error_after, t0)
    if out is None:
        return  # an int beyond the doubles, refused
    if float(t0) <= float(short_run.t[-1]):
        assert math.isfinite(out) and out >= 0
    else:
        assert math.isnan(out)  # documented: no sample at or after t0


@fuzz(400)
@given(params=st.one_of(JUNK, st.just("default"), st.just("none")),
       n=mostly(st.integers(1, 40), st.one_of(INTS, FLOATS, SCALARS)))
def test_predefined_time_bound(params, n):
    count("predefined_time_bound")
    tag = params if isinstance(params, str) else None
    p = foptsmc.FoPtSMCParams() if tag == "default" else (None if tag == "none" else params)
    valid_n = isinstance(n, (int, np.integer)) and not isinstance(n, (bool, np.bool_)) \
        and 1 <= n <= 2**31 - 1
    if not (p is None or isinstance(p, foptsmc.FoPtSMCParams)) or not valid_n:
        return refused(foptsmc.predefined_time_bound, p, n=n)
    out = checked(foptsmc.predefined_time_bound, p, n=n)
    if out is not None:
        assert all(math.isfinite(v) and v > 0 for v in out)


@fuzz(400)
@given(T1=st.floats(5e-324, 1.7e308), T2=st.floats(5e-324, 1.7e308),
       eta=mostly(st.floats(0.01, 0.99), st.sampled_from([1e-300, 0.999999999])),
       n=st.integers(1, 32))
def test_gains_for_settling_time_extremes(T1, T2, eta, n):
    """Issue 21: gains returned for extreme valid inputs must be gains whose bound can be
    evaluated (finite, positive)."""
    count("gains_for_settling_time (extremes)")
    p = checked(foptsmc.gains_for_settling_time, T1, T2, eta=eta, n=n)
    if p is not None:
        t1, t2 = foptsmc.predefined_time_bound(p, n=n)
        assert math.isfinite(t1) and math.isfinite(t2) and t1 > 0 and t2 > 0


# --- issue 31: the laws' surface, smooth starts, the MuJoCo plant, sweep spec paths --------
LAW_NAMES = tuple(foptsmc.laws())
_CONTROLLERS: dict = {}


def _law_controller(name: str):
    """One controller per built-in law (PUMA 560, dt 1e-4), made once."""
    if name not in _CONTROLLERS:
        _CONTROLLERS[name] = foptsmc.Controller(law=name, dt=1e-4)
    return _CONTROLLERS[name]


def _param_values(rows):
    good = st.one_of(st.floats(0.01, 0.99), st.lists(st.floats(0.01, 0.99), min_size=3,
                                                       max_size=3))
    keys = st.one_of(st.sampled_from(rows), st.text(max_size=4), st.integers(), st.none(),
                     st.sampled_from([b"kp", 1.5, ("a1",), rows[0] + "\n"]))
    return st.dictionaries(mostly(st.sampled_from(rows), keys, 3),
                           mostly(good, st.one_of(FLOATS, SCALARS, JUNK, vectors(3)), 3),
                           max_size=3)


def _step_is_finite(ctl) -> None:
    tau = checked(ctl.step, 0.0, np.array([-0.2, -0.2, -0.2]), np.zeros(3))
    if tau is not None:
        assert np.all(np.isfinite(tau))


@fuzz(300)
@given(law=mostly(st.sampled_from(LAW_NAMES), st.one_of(JUNK, st.text(max_size=6)), 8),
       data=st.data())
def test_controller_law_params(law, data):
    """Controller(law=..., params=...): a controller, or an allowed error (an unknown law, a
    row it does not have, a value outside the row's range or beyond float64, junk)."""
    count("Controller(law, params)")
    rows = (sorted(r.name for r in foptsmc.Law(law).table())
            if isinstance(law, str) and law in LAW_NAMES else ["kp"])
    params = data.draw(_param_values(rows))
    ctl = checked(foptsmc.Controller, law=law, params=params, dt=1e-4)
    if ctl is not None:
        _step_is_finite(ctl)


@fuzz(400)
@given(law=st.sampled_from(LAW_NAMES), data=st.data())
def test_set_params(law, data):
    """set_params: all changes applied or none (a refused call leaves the vector as it
    was), and the next step is finite or refused."""
    count("Controller.set_params")
    ctl = _law_controller(law)
    rows = sorted(r.name for r in ctl.law.table())
    before = ctl.params
    values = data.draw(_param_values(rows))
    CALLS[0] += 1
    try:
        ctl.set_params(values)
    except ALLOWED:
        assert ctl.params is before  # a refused change leaves the controller as it was
    _step_is_finite(ctl)


@fuzz(300)
@given(law=st.sampled_from(LAW_NAMES), tau=vectors(3))
def test_set_applied_torque(law, tau):
    count("Controller.set_applied_torque")
    ctl = _law_controller(law)
    checked(ctl.set_applied_torque, tau)
    _step_is_finite(ctl)


@fuzz(300)
@given(depth=st.integers(1, 24), q0=vectors(3), qd0=st.one_of(st.none(), vectors(3)),
       duration=mostly(st.floats(1e-3, 5), st.one_of(FLOATS, SCALARS)),
       ts=st.lists(st.one_of(st.floats(-1, 10), FLOATS), min_size=1, max_size=3))
def test_trajectory_smooth_start(depth, q0, qd0, duration, ts):
    """Nested smooth starts: each a trajectory or an allowed error; deeper than the cap is
    always refused; every accepted one evaluates to finite values or an allowed error."""
    count("Trajectory.smooth_start")
    cap = lib.FOP_TRAJECTORY_MAX_DEPTH
    tr = foptsmc.Trajectory.paper()
    for level in range(2, depth + 2):
        if level > cap:
            return refused(tr.smooth_start, q0, duration, qd0)
        nxt = checked(tr.smooth_start, q0, duration, qd0)
        if nxt is None:
            return
        tr = nxt
        for t in ts:
            out = checked(tr.evaluate, t)
            if out is not None:
                assert all(np.all(np.isfinite(v)) for v in out)


_HAVE_MUJOCO = __import__("importlib").util.find_spec("mujoco") is not None


@st.composite
def mujoco_paths(draw, folder):
    kind = draw(st.sampled_from(["missing", "folder", "empty", "garbage", "bad-xml", "junk",
                                 "text"]))
    if kind == "missing":
        return str(folder / "absent.xml")
    if kind == "folder":
        return str(folder)
    if kind == "junk":
        return draw(JUNK)
    if kind == "text":
        return draw(st.one_of(st.text(max_size=40), st.just("a" * 5000)))
    path = folder / f"{kind}.xml"
    content = {"empty": b"", "garbage": draw(st.binary(max_size=64)),
               "bad-xml": b"<mujoco><worldbody><body><joint/></body></worldbody></mujoco>"}
    path.write_bytes(content[kind])
    return str(path)


@pytest.mark.skipif(not _HAVE_MUJOCO, reason="needs mujoco")
@fuzz(150)
@given(data=st.data(), timestep=st.one_of(st.none(), FLOATS, SCALARS, JUNK))
def test_mujoco_plant_construction(tmp_path_factory, data, timestep):
    """MujocoPlant(path, timestep) with missing, folder, empty, garbage and invalid files,
    junk paths and junk timesteps: refused with an allowed error (none of them is a model)."""
    count("MujocoPlant()")
    folder = tmp_path_factory.mktemp("mj", numbered=True)
    path = data.draw(mujoco_paths(folder))
    refused(foptsmc.MujocoPlant, path, timestep=timestep)


@pytest.mark.skipif(not _HAVE_MUJOCO, reason="needs mujoco")
def test_mujoco_plant_over_long_path():
    """Was a finding (issue 31): Path.is_file() raised OSError(ENAMETOOLONG)."""
    refused(foptsmc.MujocoPlant, "a" * 5000)


@fuzz(300)
@given(where=st.sampled_from(["file", "urdf", "mjcf"]),
       text=st.one_of(st.text(max_size=12), st.sampled_from(["a" * 5000, "/" + "b" * 300,
                                                            "x\x00y", "", ".", "/", "~"])))
def test_sweep_spec_paths(tmp_path_factory, where, text):
    """Paths in or of a sweep spec (missing, too long, a NUL, a folder): refused with a
    SpecError, never a raw OSError / ValueError."""
    count("sweep.load (paths)")
    if where == "file":
        return refused(_sweep.load, text if text else "absent.toml")
    raw = __import__("copy").deepcopy(_SPEC)
    raw["robot"] = {where: text}
    checked(_sweep.load, raw, tmp_path_factory.getbasetemp())
