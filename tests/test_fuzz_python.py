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
#: Examples run per test, reported by the summary below (for the issue's report).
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


def checked(fn, *args, **kwargs):
    """fn(...) or None if it raised an allowed error; any other exception fails the test."""
    key = getattr(fn, "__qualname__", "call")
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


def test_zz_report_counts(capsys):
    """Not a check: prints how many examples each fuzz test ran (pytest -s shows it)."""
    with capsys.disabled():
        print("\nfuzz examples run: " + ", ".join(f"{k} {v}" for k, v in COUNTS.items()))
        print("calls returned / refused: " + ", ".join(f"{k} {a}/{b}"
                                                       for k, (a, b) in OUTCOMES.items()))
