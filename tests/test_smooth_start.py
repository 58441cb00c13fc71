"""Starts that do not slam (issue 20, item 2): Trajectory.smooth_start, a quintic blend
from the arm's own state into a task trajectory (symbolic/trajectories.py, generated; C
fop_trajectory_create_smooth_start)."""
import math

import numpy as np
import pytest

import foptsmc
from foptsmc import Trajectory
from foptsmc.errors import InvalidInputError


def _sin3():
    return Trajectory.sinusoid([0.1, -0.2, 0.3], [0.5, 0.4, 0.3], [1.0, 2.0, 3.0])


def test_starts_at_the_arm_and_at_rest():
    q0 = np.array([-0.2, 0.1, 0.5])
    tr = _sin3().smooth_start(q0, 0.5)
    q, qd, qdd = tr.evaluate(0.0)
    assert np.array_equal(q, q0)
    assert np.array_equal(qd, np.zeros(3))
    assert np.array_equal(qdd, np.zeros(3))


def test_starts_at_the_arms_velocity():
    q0, qd0 = np.array([-0.2, 0.1, 0.5]), np.array([0.3, -1.0, 2.0])
    q, qd, _ = _sin3().smooth_start(q0, 0.5, qd0=qd0).evaluate(0.0)
    assert np.array_equal(q, q0) and np.allclose(qd, qd0, rtol=0, atol=1e-15)


def test_is_the_task_exactly_after_the_blend():
    task = _sin3()
    tr = task.smooth_start([0.0, 0.0, 0.0], 0.4, qd0=[1.0, 2.0, 3.0])
    for t in (0.4, 0.41, 1.0, 7.3):
        for a, b in zip(tr.evaluate(t), task.evaluate(t)):
            assert np.array_equal(a, b), t


def test_derivatives_are_consistent_and_the_acceleration_continuous():
    tr = _sin3().smooth_start([0.4, -0.6, 0.0], 0.5, qd0=[0.2, 0.0, -0.1])
    h = 1e-6
    for t in np.linspace(0.01, 0.7, 23):
        qm, qdm, _ = tr.evaluate(t - h)
        qp, qdp, _ = tr.evaluate(t + h)
        _, qd, qdd = tr.evaluate(t)
        assert np.allclose((qp - qm) / (2 * h), qd, rtol=1e-6, atol=1e-6), t
        assert np.allclose((qdp - qdm) / (2 * h), qdd, rtol=1e-5, atol=1e-5), t
    # No jump in the acceleration where the blend ends.
    _, _, before = tr.evaluate(0.5 - 1e-9)
    _, _, after = tr.evaluate(0.5 + 1e-9)
    assert np.allclose(before, after, rtol=0, atol=1e-6)


def test_c_and_the_python_reference_agree():
    tr = Trajectory.paper().smooth_start([-0.2, -0.2, -0.2], 0.8)
    ref = tr.reference_evaluator()
    for t in (0.0, 0.05, 0.3, 0.79, 0.8, 2.0):
        for a, b in zip(tr.evaluate(t), ref(t)):
            assert np.allclose(a, b, rtol=1e-13, atol=1e-15), t


def test_a_blend_of_a_blend_and_of_samples():
    t = np.linspace(0, 2, 201)
    samples = Trajectory.from_samples(t, np.sin(t)[:, None] * [1.0, 2.0])
    tr = samples.smooth_start([0.5, 0.5], 0.3).smooth_start([0.0, 0.0], 0.1)
    q, qd, _ = tr.evaluate(0.0)
    assert np.array_equal(q, [0.0, 0.0]) and np.array_equal(qd, [0.0, 0.0])
    for a, b in zip(tr.evaluate(1.0), samples.evaluate(1.0)):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("duration", [0.0, -1.0, math.inf, math.nan, "1", True])
def test_bad_duration_is_refused(duration):
    with pytest.raises(InvalidInputError, match="duration"):
        _sin3().smooth_start([0, 0, 0], duration)


def test_bad_start_is_refused():
    with pytest.raises(InvalidInputError, match="q0"):
        _sin3().smooth_start([0, 0], 0.5)
    with pytest.raises(InvalidInputError, match="q0"):
        _sin3().smooth_start([0, math.nan, 0], 0.5)
    with pytest.raises(InvalidInputError, match="qd0"):
        _sin3().smooth_start([0, 0, 0], 0.5, qd0=[0, 0, math.inf])


def test_the_task_stays_alive_with_the_blend():
    tr = Trajectory.sinusoid([0.0], [1.0], [1.0]).smooth_start([0.3], 0.2)
    import gc
    gc.collect()
    assert np.array_equal(tr.evaluate(1.0)[0], [math.sin(1.0)])


def test_paper_start_slams_and_a_smooth_start_does_not():
    """The paper's start (0.2 rad off, at rest) asks a torque peak at t = 0; the same arm
    entering the paper's trajectory over 0.5 s from the same pose starts with e = 0 and
    asks far less, and still tracks: |e| < 1e-4 rad from the blend's end plus T1 + T2."""
    paper = foptsmc.simulate(t_final=4.0)
    q0 = paper.q[0]
    smooth = foptsmc.simulate(trajectory=Trajectory.paper().smooth_start(q0, 0.5), q0=q0,
                              t_final=4.0)
    assert np.array_equal(smooth.e[0], np.zeros(3))
    peak_paper = np.max(np.abs(paper.tau))
    peak_smooth = np.max(np.abs(smooth.tau))
    assert peak_smooth < 0.5 * peak_paper, (peak_smooth, peak_paper)
    t1, t2 = foptsmc.predefined_time_bound()
    assert smooth.max_abs_error_after(0.5 + t1 + t2) < 1e-4
