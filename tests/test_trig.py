"""symbolic.trig.sincos: sin and cos of a joint angle as arithmetic, within 1 ulp of libm."""
import casadi as ca
import numpy as np
import pytest

from foptsmc.symbolic import trig


@pytest.fixture(scope="module")
def sincos():
    q = ca.SX.sym("q")
    s, c = trig.sincos(q)
    f = ca.Function("sincos", [q], [s, c])

    def run(x):
        x = np.asarray(x, dtype=float).ravel()
        out = f.map(x.size)(x.reshape(1, -1))
        return tuple(np.array(v).ravel() for v in out)
    run.function = f
    return run


def _ulps(got, want):
    """|got - want| in units of the last place of want (0 where both are 0)."""
    scale = np.spacing(np.abs(want))
    return np.abs(got - want) / scale


def _near(points):
    """the points and their neighbouring doubles on both sides"""
    return np.concatenate([points, np.nextafter(points, -np.inf), np.nextafter(points, np.inf)])


CASES = {
    "joint range, dense": np.linspace(-7.0, 7.0, 100001),
    "large angles": np.random.default_rng(3).uniform(-1e5, 1e5, 50000),
    # the hard cases of the reduction: next to the multiples of pi/2 and pi/4
    "next to k pi/2": _near(np.arange(-2000.0, 2001.0) * (np.pi / 2)),
    "next to k pi/4 (quadrant edges)": _near(np.arange(-400.0, 401.0) * (np.pi / 4)),
    "tiny": np.concatenate([np.random.default_rng(4).uniform(-1e-8, 1e-8, 2000),
                            [0.0, 5e-324, -5e-324, 1e-300]]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_within_one_ulp_of_libm(sincos, case):
    x = CASES[case]
    s, c = sincos(x)
    assert np.max(_ulps(s, np.sin(x))) <= 1.0
    assert np.max(_ulps(c, np.cos(x))) <= 1.0
    # most values are the C library's exactly (1-ulp differences are rare)
    assert np.mean(s == np.sin(x)) > 0.9 and np.mean(c == np.cos(x)) > 0.9


def test_exact_values_and_signs(sincos):
    s, c = sincos([0.0, -0.0])
    assert list(s) == [0.0, 0.0] and list(c) == [1.0, 1.0]
    # the quadrant: every k pi/2 + small r lands on the right signs
    k = np.arange(-8, 9)
    x = k * np.pi / 2 + 0.1
    s, c = sincos(x)
    assert np.all(np.sign(s) == np.sign(np.sin(x))) and np.all(np.sign(c) == np.sign(np.cos(x)))


def test_nan_and_infinity_propagate(sincos):
    s, c = sincos([np.nan, np.inf, -np.inf])
    assert np.all(np.isnan(s)) and np.all(np.isnan(c))


def test_no_library_call_and_no_branch_in_the_generated_code(sincos):
    code = ca.CodeGenerator("t.c")
    code.add(sincos.function)
    body = code.dump()
    body = body[body.index("static int casadi_f0"):]
    body = body[:body.index("\n}\n")]
    arithmetic = [line for line in body.splitlines()[1:] if "arg[" not in line and "res[" not in line]
    assert len(arithmetic) > 50
    for line in arithmetic:
        for call in ("sin(", "cos(", "floor(", "fmod(", "?", "if"):
            assert call not in line, line
