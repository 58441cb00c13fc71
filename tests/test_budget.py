"""Gains for a torque budget (foptsmc.budget, `foptsmc budget`): the shortest predefined
time is the shortest (the design passes on its test set, a 10 % shorter one fails, checked
here with independent simulate() runs), the largest box of that design is the box it was
designed for, the designed runs settle within T1 + T2, bad input is refused."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

import foptsmc
from foptsmc import budget, cli
from foptsmc.metrics import settling_time

PUMA_LIMIT = np.array(foptsmc.Robot.puma560().torque_limit)
# Small and fast: dt = 1e-3 (the law runs at 1 kHz, practice.md), corners + centre + 2.
FAST = dict(dt=1e-3, samples=2, rtol=0.02)


@pytest.fixture(scope="module")
def shortest():
    return budget.shortest_time_for_budget(error=0.2, speed=0.0, **FAST)


def _peak_ratio(params, res, total=None):
    """max over the result's test set of max_t |tau_command_i| / L_i, by simulate()."""
    q_des0 = foptsmc.Robot.puma560().default_trajectory().evaluate(0.0)[0]
    tf = res.t_final if total is None else 1.25 * total + 0.25
    worst = 0.0
    runs = []
    for e0, qd0 in zip(res.e0, res.qd0):
        r = foptsmc.simulate(t_final=tf, dt=res.dt, params=params, q0=q_des0 + e0, qd0=qd0)
        worst = max(worst, float((np.abs(r.tau_command).max(axis=0) / PUMA_LIMIT).max()))
        runs.append(r)
    return worst, runs


def _paper_bounds(n: int = 3) -> tuple[float, float]:
    """T1, T2 of the paper's Table 1 gains from eq. (20) and (28), written out here:
    T1 = pi / (eta sqrt(a1 a2 n^(-eta/4))),  T2 = pi / (mu sqrt(b1 b2 n^(-mu/4)))."""
    p = foptsmc.FoPtSMCParams()
    t1 = math.pi / (p.eta * math.sqrt(p.a1 * p.a2 * n ** (-p.eta / 4)))
    t2 = math.pi / (p.mu * math.sqrt(p.b1 * p.b2 * n ** (-p.mu / 4)))
    return t1, t2


def test_paper_bounds_are_the_libraries():
    np.testing.assert_allclose(foptsmc.predefined_time_bound(), _paper_bounds(), rtol=1e-14)


def test_shortest_time_is_within_budget_and_a_shorter_one_is_not(shortest):
    res = shortest
    assert res.feasible and res.kind == "shortest_time"
    paper_t1, paper_t2 = _paper_bounds()
    assert res.T1 / res.T2 == pytest.approx(paper_t1 / paper_t2)
    # the paper's design (2.88 s) asks 6-8x the limits from 0.2 rad: the answer is longer
    assert res.bound > 2 * (paper_t1 + paper_t2)
    np.testing.assert_allclose(foptsmc.predefined_time_bound(res.params), (res.T1, res.T2),
                               rtol=1e-12)
    worst, runs = _peak_ratio(res.params, res)
    assert worst <= 1.0
    assert worst == pytest.approx(res.worst_ratio, rel=1e-12)
    # a 10 % shorter predefined time exceeds the budget on the same set
    t1, t2 = 0.9 * res.T1, 0.9 * res.T2
    shorter = foptsmc.gains_for_settling_time(t1, t2)
    worst_short, _ = _peak_ratio(shorter, res, total=t1 + t2)
    assert worst_short > 1.0
    # the bracket: the neighbour fails and is within rtol of the answer
    nb = res.neighbour
    assert nb["worst_ratio"] > 1.0
    assert 1.0 < res.bound / (nb["T1"] + nb["T2"]) <= 1.0 + FAST["rtol"]
    # unclipped runs: the paper's argument applies, every run settles within T1 + T2
    for r, ts in zip(runs, res.settling_time):
        assert ts is not None and ts <= res.bound
        assert settling_time(r.t, r.e, 1e-3) == pytest.approx(ts, abs=1.5 * res.dt)


def test_largest_box_of_the_shortest_design_is_the_designed_box(shortest):
    res = budget.largest_box_for_budget(shortest.T1, shortest.T2, error=0.2, speed=0.0,
                                        **FAST)
    assert res.feasible and res.kind == "largest_box"
    # the design was the shortest for the 0.2 rad box: that box is (nearly) its largest
    assert 0.97 <= res.scale <= 1.15
    np.testing.assert_allclose(res.error, 0.2 * res.scale)
    assert res.worst_ratio <= 1.0 and res.neighbour["worst_ratio"] > 1.0
    d = res.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["scale"] == res.scale and len(d["runs"]) == len(res.settling_time)


def test_threads_give_the_same_design(shortest):
    one = budget.shortest_time_for_budget(error=0.2, speed=0.0, workers=1, **FAST)
    assert (one.T1, one.T2) == (shortest.T1, shortest.T2)
    np.testing.assert_array_equal(one.peak_ratio, shortest.peak_ratio)
    assert one.settling_time == shortest.settling_time


def test_a_larger_budget_buys_a_shorter_time(shortest):
    res = budget.shortest_time_for_budget(error=0.2, torque_limit=4 * PUMA_LIMIT, **FAST)
    assert res.feasible and res.bound < 0.75 * shortest.bound


def test_user_ratio_and_kept_gains():
    base = foptsmc.FoPtSMCParams(phi1=4.0, a3=1e-4)
    res = budget.shortest_time_for_budget(error=0.1, torque_limit=10 * PUMA_LIMIT, ratio=1.0,
                                          params=base, dt=1e-3, samples=0, rtol=0.05)
    assert res.T1 == pytest.approx(res.T2)
    assert res.params.phi1 == 4.0 and res.params.a3 == 1e-4


def test_speed_about_the_trajectory():
    # The paper's trajectory starts at qd_des(0) = (1.05, 0.42, 0) rad/s: from rest even the
    # box's centre asks more than AKB's limits of the paper's design (T1 + T2 = 2.88 s);
    # about the trajectory's velocity it serves a small box (about 16 mrad at dt = 1e-4).
    t1, t2 = foptsmc.predefined_time_bound()
    rest = budget.largest_box_for_budget(t1, t2, error=1.0, s_min=0.01, **FAST)
    assert not rest.feasible and rest.worst_ratio > 1.0
    assert "NO box" in rest.summary()
    moving = budget.largest_box_for_budget(t1, t2, error=1.0, speed_about="trajectory",
                                           **FAST)
    assert moving.feasible and 0.005 < moving.scale < 0.1
    assert moving.to_dict()["speed_about"] == "trajectory"
    with pytest.raises(foptsmc.InvalidInputError, match="speed_about"):
        budget.largest_box_for_budget(t1, t2, speed_about="moving")


def test_an_impossible_budget_is_reported_not_hidden():
    # 5 N m cannot even hold the PUMA against gravity: no T in range passes
    res = budget.shortest_time_for_budget(error=0.1, torque_limit=5.0, dt=1e-3, samples=0,
                                          t_max=6.0)
    assert not res.feasible
    assert res.worst_ratio > 1.0
    assert "NO design" in res.summary()
    box = budget.largest_box_for_budget(2.0, 1.0, error=0.1, torque_limit=5.0, dt=1e-3,
                                        samples=0, s_min=0.25)
    assert not box.feasible and box.worst_ratio > 1.0


def test_initial_conditions_are_corners_centre_and_a_seeded_sample():
    e0, qd0 = budget.initial_conditions(3, [0.5, 0.5, 0.5], [1.0, 1.0, 1.0], samples=5)
    assert e0.shape == qd0.shape == (64 + 1 + 5, 3)
    pts = np.hstack([e0, qd0])
    assert len(np.unique(pts, axis=0)) == len(pts)
    assert np.all(np.abs(pts[:64]) == np.array([0.5] * 3 + [1.0] * 3))  # corners
    assert np.all(pts[64] == 0)                                          # centre
    assert np.all(np.abs(e0) <= 0.5) and np.all(np.abs(qd0) <= 1.0)
    again = budget.initial_conditions(3, [0.5] * 3, [1.0] * 3, samples=5)
    np.testing.assert_array_equal(pts, np.hstack(again))
    # zero speed: the velocity corners collapse
    e0, qd0 = budget.initial_conditions(3, [0.5] * 3, [0.0] * 3, samples=0)
    assert len(e0) == 9 and np.all(qd0 == 0)
    # many joints: a seeded subsample of distinct corners
    e0, qd0 = budget.initial_conditions(7, [1.0] * 7, [1.0] * 7, samples=0, max_corners=32)
    assert len(e0) == 33 and np.all(np.abs(e0[:32]) == 1.0)


@pytest.mark.parametrize("kwargs, match", [
    ({"error": -0.1}, "error"),
    ({"error": [0.1, 0.2]}, "error"),
    ({"error": float("nan")}, "error"),
    ({"speed": "fast"}, "speed"),
    ({"torque_limit": [1.0, 2.0]}, "torque_limit"),
    ({"torque_limit": -1.0}, "torque_limit"),
    ({"torque_limit": float("inf")}, "unlimited"),
    ({"ratio": 0.0}, "ratio"),
    ({"params": {"a3": 1.0}}, "params"),
    ({"t_min": 5.0, "t_max": 2.0}, "t_min"),
    ({"dt": 0.0}, "dt"),
    ({"band": 0.0}, "band"),
    ({"samples": -1}, "samples"),
    ({"params": foptsmc.FoPtSMCParams(), "rtol": 0.0}, "rtol"),
])
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        budget.shortest_time_for_budget(**kwargs)


def test_bad_input_of_largest_box_is_refused():
    with pytest.raises(foptsmc.InvalidInputError, match="T1"):
        budget.largest_box_for_budget(-1.0, 1.0)
    with pytest.raises(foptsmc.InvalidInputError, match="no size"):
        budget.largest_box_for_budget(1.0, 1.0, error=0.0, speed=0.0)
    with pytest.raises(foptsmc.InvalidInputError, match="s_min"):
        budget.largest_box_for_budget(1.0, 1.0, s_min=2.0, s_max=1.0)


def test_cli_budget(tmp_path, capsys):
    rc = cli.main(["budget", "--error", "0.1", "--torque-limit", "1000", "2000", "1000",
                   "--dt", "1e-3", "--samples", "0", "--rtol", "0.05", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "shortest predefined time" in out and "T1 + T2 =" in out
    d = json.loads((tmp_path / "budget.json").read_text())
    assert d["feasible"] and d["worst_ratio"] <= 1.0 and d["torque_limit"] == [1000, 2000, 1000]
    rc = cli.main(["budget", "--T1", str(d["T1"]), "--T2", str(d["T2"]), "--error", "0.1",
                   "--torque-limit", "1000", "2000", "1000", "--dt", "1e-3", "--samples",
                   "0", "--rtol", "0.05"])
    out = capsys.readouterr().out
    assert rc == 0 and "largest box" in out


@pytest.mark.parametrize("argv, match", [
    (["budget", "--T1", "1"], "--T2"),
    (["budget", "--error", "0.1", "0.2"], "--error"),
    (["budget", "--torque-limit", "robot", "1"], "--torque-limit"),
    (["budget", "--T1", "1", "--T2", "1", "--ratio", "2"], "--ratio"),
])
def test_cli_budget_bad_arguments(argv, match, capsys):
    try:
        rc = cli.main(argv)
    except SystemExit as exc:  # argparse's own checks
        rc = exc.code
    assert rc == 2
    assert match in capsys.readouterr().err


def test_cli_budget_infeasible_exit_status(capsys):
    rc = cli.main(["budget", "--error", "0.1", "--torque-limit", "5", "--dt", "1e-3",
                   "--samples", "0"])
    assert rc == 3 and "NO design" in capsys.readouterr().out
