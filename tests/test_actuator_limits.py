"""symbolic/actuator_limits.py: bounded reaching and speed protection (issue 20, item 3),
checked on their CasADi functions (the laws that use them are tested with the laws)."""
import casadi as ca
import numpy as np
import pytest

from foptsmc.symbolic import actuator_limits as al


@pytest.fixture(scope="module")
def scale():
    tn, tf, lim = (ca.SX.sym(s, 3) for s in ("tn", "tf", "lim"))
    f = ca.Function("f", [tn, tf, lim], [al.scale_reaching(tn, tf, lim)])
    return lambda *a: np.asarray(f(*a)).ravel()


def test_unbounded_is_the_full_torque_exactly(scale):
    full = [5.0, -10.0, 3.0 + 1e-16]
    assert np.array_equal(scale([1.0, 2.0, 3.0], full, [0, 0, 0]), full)
    # Bounds that do not bind change nothing either.
    assert np.array_equal(scale([1.0, 2.0, 3.0], full, [100, 100, 100]), full)


def test_one_lambda_for_all_joints_keeps_the_direction(scale):
    # Joint 1 allows lambda = (3 - 1) / 4 = 0.5, joint 2 (-4 - 2) / -12 = 0.5, joint 3 none.
    out = scale([1.0, 2.0, 3.0], [5.0, -10.0, 3.0], [3.0, 4.0, 0.0])
    assert np.allclose(out, [3.0, -4.0, 3.0], rtol=0, atol=1e-15)
    # The tighter joint sets lambda for every joint: lambda = 0.25 from joint 1.
    out = scale([1.0, 2.0, 3.0], [9.0, -10.0, 7.0], [3.0, 100.0, 0.0])
    assert np.allclose(out, [3.0, 2.0 - 0.25 * 12.0, 3.0 + 0.25 * 4.0], rtol=0, atol=1e-15)


def test_nominal_beyond_the_bound_gets_no_reaching(scale):
    assert np.array_equal(scale([4.0, 2.0, 3.0], [5.0, -10.0, 3.0], [3.0, 100.0, 0.0]),
                          [4.0, 2.0, 3.0])


@pytest.mark.parametrize("seed", range(5))
def test_bounded_joints_stay_inside_when_the_nominal_does(scale, seed):
    rng = np.random.default_rng(seed)
    lim = rng.uniform(1, 10, 3)
    nominal = rng.uniform(-1, 1, 3) * lim
    full = nominal + rng.normal(0, 50, 3)
    out = scale(nominal, full, lim)
    assert np.all(np.abs(out) <= lim * (1 + 1e-12))
    lam = (out - nominal) / (full - nominal)
    assert np.allclose(lam, lam[0]) and 0 <= lam[0] <= 1


def test_velocity_barrier():
    u, qd, v = (ca.SX.sym(s, 2) for s in ("u", "qd", "v"))
    g = ca.Function("g", [u, qd, v], [al.velocity_barrier(u, qd, v, 0.05)])
    out = lambda *a: np.asarray(g(*a)).ravel()  # noqa: E731
    assert np.allclose(out([10, -10], [1.9, 0], [2, 0]), [2.0, -10.0])  # (2 - 1.9) / 0.05
    assert np.allclose(out([-100, 10], [1.9, -1.95], [2, 2]), [-78.0, 10.0])
    assert np.array_equal(out([3.0, -4.0], [0.1, 0.2], [0, 0]), [3.0, -4.0])
