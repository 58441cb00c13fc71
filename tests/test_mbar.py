"""The TDE inertia check (issue 20, item 1): foptsmc.mbar.admissible_mbar."""
import numpy as np
import pytest

from foptsmc import Robot, mbar
from foptsmc.errors import InvalidInputError


@pytest.fixture(scope="module")
def puma_report():
    return mbar.admissible_mbar("puma560", samples=300, seed=1)


def test_puma_has_an_admissible_range_that_holds_on_fresh_positions(puma_report):
    rep = puma_report
    assert rep.spectral_interval is not None
    lo, hi = rep.spectral_interval
    k, factor, which = rep.recommended
    assert which == "weighted+spectral" and lo < k < hi and factor < 1
    assert k == rep.weighted_best[0]
    assert rep.admits(k) == {"spectral": True, "weighted": True}
    assert not rep.admits(1.01 * rep.weighted_max)["weighted"]
    # The condition at positions the search did not see (same box), with the recommended k.
    robot = Robot.puma560()
    rng = np.random.default_rng(99)
    lower, upper = mbar._box(robot, None)  # the PUMA has no limits: home +- pi
    for q in lower + rng.random((50, 3)) * (upper - lower):
        b = np.linalg.solve(robot.mass_matrix(q), np.diag(rep.d))
        assert np.linalg.norm(np.eye(3) - k * b, 2) < 1
    # Beyond the upper end the condition fails somewhere on the searched set.
    assert not rep.admits(hi * 1.001)["spectral"]


def test_weighted_bound_is_two_over_the_largest_eigenvalue():
    robot = Robot.puma560()
    box = ([-0.5, -0.5, -0.5], [0.5, 0.5, 0.5])
    rep = mbar.admissible_mbar(robot, box=box, samples=40, seed=3)
    d = rep.d
    lam = []
    for q in mbar._positions(np.array(box[0], float), np.array(box[1], float), 40, 3):
        s = np.sqrt(d)[:, None] * np.linalg.inv(robot.mass_matrix(q)) * np.sqrt(d)[None, :]
        lam.extend(np.linalg.eigvalsh((s + s.T) / 2))
    assert rep.weighted_max == pytest.approx(2 / max(lam), rel=1e-12)
    assert rep.lam_min == pytest.approx(min(lam), rel=1e-12)
    # The spectral range lies inside the weighted one (the norm bounds the spectral radius).
    assert rep.spectral_interval[1] <= rep.weighted_max * (1 + 1e-12)


def test_deterministic_and_default_diagonal_is_home_inertia():
    a = mbar.admissible_mbar("puma560", samples=50, seed=7)
    b = mbar.admissible_mbar("puma560", samples=50, seed=7)
    assert a.to_dict() == b.to_dict()
    home = Robot.puma560().home
    assert np.array_equal(a.d, np.diag(Robot.puma560().mass_matrix(home)))
    assert "recommended" in a.summary()


@pytest.mark.parametrize("kwargs, match", [
    ({"samples": 0}, "samples"), ({"samples": 1.5}, "samples"), ({"seed": -1}, "seed"),
    ({"d": [1.0, -1.0, 1.0]}, "d must"), ({"d": [1.0, np.nan, 1.0]}, "d must"),
    ({"box": ([0, 0, 0], [1, 1, -1])}, "exceeds"), ({"box": 3}, "pair"),
    ({"box": ([0, 0, np.inf], [1, 1, 1])}, "finite"),
])
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        mbar.admissible_mbar("puma560", **kwargs)
