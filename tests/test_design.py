"""Choosing the settling time: gains_for_settling_time inverts eq. (20) and (28)."""
from __future__ import annotations

import pytest

import foptsmc
from foptsmc.metrics import settling_time

PAIRS = [(1.0, 0.5), (0.6, 0.3), (3.0, 2.0)]


@pytest.mark.parametrize("t1,t2", PAIRS + [(0.01, 50.0)])
@pytest.mark.parametrize("eta,mu", [(0.3, 0.1), (0.7, 0.5)])
def test_round_trip(t1, t2, eta, mu):
    p = foptsmc.gains_for_settling_time(t1, t2, eta=eta, mu=mu)
    assert p.a1 == p.a2 and p.b1 == p.b2
    got = foptsmc.predefined_time_bound(p)
    assert got == pytest.approx((t1, t2), rel=1e-12)


@pytest.mark.parametrize("t1,t2", PAIRS)
def test_closed_loop_meets_the_designed_bound(t1, t2):
    p = foptsmc.gains_for_settling_time(t1, t2)
    for q0, qd0 in (((-0.2, -0.2, -0.2), (0, 0, 0)), ((1.2, -1.0, 0.8), (1.5, -1.5, 2.0))):
        run = foptsmc.simulate(params=p, t_final=t1 + t2 + 1.0, q0=q0, qd0=qd0)
        ts = settling_time(run.t, run.e, 1e-3)
        assert ts is not None and ts <= t1 + t2, (t1, t2, q0, ts)
        assert run.max_abs_error_after(t1 + t2) < 1e-4


@pytest.mark.parametrize("kwargs,match", [
    (dict(T1=0.0, T2=1.0), "T1"), (dict(T1=1.0, T2=-1.0), "T2"),
    (dict(T1=float("inf"), T2=1.0), "T1"), (dict(T1=1.0, T2=1.0, eta=1.5), "eta"),
    (dict(T1=1.0, T2=1.0, n=0), "n"),
])
def test_invalid_design_requests(kwargs, match):
    with pytest.raises(ValueError, match=match):
        foptsmc.gains_for_settling_time(**kwargs)
