"""The C closed loop against the Python reference: the full 10 s paper scenario at 10 kHz,
sample by sample.

Why the tolerances are what they are
------------------------------------
The two loops evaluate the same generated equations; they differ only in floating-point
detail: the fractional derivative (C: exact window + sum of exponentials designed for
1e-10 relative kernel accuracy; Python: the direct full-memory sum), the 3x3 solve (Eigen
LLT vs LAPACK LU) and summation order.  Those differences are ~1e-16 relative per
operation; in sigma the fractional one enters multiplied by a3 = 2e-4.

1. *Until the tracking error first crosses zero* (in any joint, in either run) sign(e) is
   constant and |e| is bounded away from 0, so the sampled loop is a map with bounded
   sensitivity, even though sign(sigma) already chatters: the same decisions are taken
   unless a sigma sample falls within rounding of 0, which the test checks did not happen.
   The runs then agree to rounding amplified by at most the number of steps (< 1e4 here):
   well under 1e-9 rad in q, 1e-7 rad/s in qd and 1e-6 relative in tau.  Those are the
   bounds checked.

2. *After that* the singular factor |e|^(-eta/2) (derivative ~|e|^(-1-eta/2)) and the
   D^(1+alpha) impulses at every sign change of e make the map's sensitivity unbounded:
   rounding-level differences grow until the runs take different switching decisions and
   chatter independently, so single samples of tau legitimately differ by the full
   switching amplitude (2 M rho, ~1e2 N m).  What is determined by the dynamics, not by individual switches,
   is the *average* torque (the equivalent control).  Over a window of N samples the
   switching and singular terms of the law are time derivatives of the sliding-surface
   terms (eq. 7), so their window means telescope; what remains is bounded by

       |mean tau_C - mean tau_py| <= 2 M_max ( 2 (|edot|_C + |edot|_py) / (N dt) + |dphi| )

   with |edot| each run's own sliding band, |dphi| <= (2.4 |dqd| + 3.6 |dq|) / lambda_min(M)
   the change of M^-1 (v_u + v_d) between the two states (its Lipschitz constants from
   Section 4's v_u, v_d), and the factor 2 for the variation of M(q) and the ZOH within the
   window.  The test computes this bound from the data of each run and checks the window
   means against it, with N dt = 0.1 s.
"""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc

pytestmark = pytest.mark.slow


def _first_decision_divergence(c, py) -> int:
    differs = ((np.sign(c.sigma) != np.sign(py.sigma)).any(axis=1)
               | (np.sign(c.e) != np.sign(py.e)).any(axis=1))
    return int(np.argmax(differs)) if differs.any() else len(c.t)


def _first_error_zero_crossing(run) -> int:
    flips = (np.sign(run.e[1:]) != np.sign(run.e[:-1])).any(axis=1)
    return int(np.argmax(flips)) + 1 if flips.any() else len(run.t)


def _end_of_smooth_phase(c, py) -> int:
    return min(_first_error_zero_crossing(c), _first_error_zero_crossing(py))


def test_same_samples(paper_c, paper_python):
    assert paper_c.t.shape == paper_python.t.shape == (100001,)
    np.testing.assert_array_equal(paper_c.t, paper_python.t)
    np.testing.assert_array_equal(paper_c.q_des, paper_python.q_des)


def test_agreement_until_the_error_first_reaches_zero(paper_c, paper_python):
    c, py = paper_c, paper_python
    k = _end_of_smooth_phase(c, py)
    assert c.t[k] > 0.1, "the error reached zero implausibly early"
    assert _first_decision_divergence(c, py) >= k, "switching decisions differed before"
    s = slice(0, k)
    np.testing.assert_allclose(c.q[s], py.q[s], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.qd[s], py.qd[s], rtol=0, atol=1e-7)
    np.testing.assert_allclose(c.tau[s], py.tau[s], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(c.sigma[s], py.sigma[s], rtol=0, atol=1e-7)


def test_equivalent_control_agrees_afterwards(paper_c, paper_python):
    c, py = paper_c, paper_python
    k = _end_of_smooth_phase(c, py)
    window = int(round(0.1 / c.dt))
    n_win = (len(c.t) - k) // window
    assert n_win >= 50, "too little of the run left after the smooth phase"
    s = slice(k, k + n_win * window)
    mean_c = c.tau[s].reshape(n_win, window, 3).mean(axis=1)
    mean_py = py.tau[s].reshape(n_win, window, 3).mean(axis=1)

    masses = np.array([foptsmc.model.mass_matrix(q) for q in c.q[s][::window]])
    m_max = np.abs(masses).sum(axis=2).max()           # max row sum: |M x|_inf <= m_max |x|_inf
    lam_min = min(np.linalg.eigvalsh(m).min() for m in masses)
    edot_band = (np.abs(c.qd[s] - c.qd_des[s]).max() + np.abs(py.qd[s] - py.qd_des[s]).max())
    dphi = (2.4 * np.abs(c.qd[s] - py.qd[s]).max() + 3.6 * np.abs(c.q[s] - py.q[s]).max()) \
        / lam_min
    bound = 2 * m_max * (2 * edot_band / (window * c.dt) + dphi)
    worst = np.abs(mean_c - mean_py).max()
    assert worst <= bound, f"window-mean torque differs by {worst:.3g} N m > bound {bound:.3g}"
    # The bound is a real constraint, far below the single-sample switching amplitude.
    assert bound < 0.1 * np.abs(c.tau[s] - py.tau[s]).max()


def test_both_backends_meet_the_behaviour_bound(paper_c, paper_python):
    t1, t2 = foptsmc.predefined_time_bound()
    assert paper_c.max_abs_error_after(t1 + t2) < 1e-4
    assert paper_python.max_abs_error_after(t1 + t2) < 1e-4
