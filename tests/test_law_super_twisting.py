"""super_twisting: second-order sliding on the paper's fractional surface (eq. 6), a law of
one file and one registry line (symbolic/laws/super_twisting.py)."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc

RNG = np.random.default_rng(2)


def oracle_first_step(robot, p, dt, q, qd, q_des, qd_des, qdd_des):
    """The law on a fresh controller, assembled here: D^alpha sign(e) = dt^-alpha sign(e),
    D^(1+alpha) sign(e) = dt^-(1+alpha) sign(e) (first GL sample), v = 0."""
    e, edot = q - q_des, qd - qd_des
    a1, a2, a3, eta, alpha, k1 = (p[k] for k in ("a1", "a2", "a3", "eta", "alpha", "k1"))
    s, ae = np.sign(e), np.abs(e)
    da = dt ** -alpha * s
    sigma = a1 * ae ** (1 + eta / 2) * s + a2 * ae ** (1 - eta / 2) * s + a3 * da + edot
    singular = np.where(ae > 0, ae ** (-eta / 2), 0.0)
    bracket = (qdd_des - a1 * (1 + eta / 2) * ae ** (eta / 2) * edot
               - a2 * (1 - eta / 2) * singular * edot - a3 * da / dt
               - k1 * np.sqrt(np.abs(sigma)) * np.sign(sigma))
    return robot.mass_matrix(q) @ bracket + robot.bias(q, qd), sigma


@pytest.mark.parametrize("trial", range(5))
def test_first_step_is_the_super_twisting_law(trial):
    robot = foptsmc.Robot.puma560()
    p = {"a1": RNG.uniform(1, 10), "a2": RNG.uniform(1, 10), "a3": RNG.uniform(1e-4, 1e-2),
         "eta": RNG.uniform(0.1, 0.9), "alpha": RNG.uniform(0.01, 0.9),
         "k1": RNG.uniform(1, 30), "k2": RNG.uniform(1, 30)}
    ctl = foptsmc.Controller(law="super_twisting", params=p)
    q, qd, q_des, qd_des, qdd_des = (RNG.uniform(-1, 1, 3) for _ in range(5))
    tau = ctl.step(0.0, q, qd, q_des, qd_des, qdd_des)
    tau_o, sigma_o = oracle_first_step(robot, p, 1e-4, q, qd, q_des, qd_des, qdd_des)
    np.testing.assert_allclose(ctl.sigma, sigma_o, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(tau, tau_o, rtol=1e-9, atol=1e-8)
    # The state v integrates -k2 sign(sigma) (forward Euler at the controller rate).
    np.testing.assert_allclose(ctl.state, -1e-4 * p["k2"] * np.sign(sigma_o), rtol=1e-15)


def test_paper_scenario_converges_and_chatters_less():
    """Table 1's scenario: the error converges (second-order sliding: sigma -> 0) with less
    chattering than FoPtSMC (total variation of tau); with error_layer = 1e-4 (sat(e / eps)
    as the engine's input, which removes the D^(1+alpha) sign(e) impulses) the torque is
    smooth -- its total variation a small fraction of FoPtSMC's -- and the error stays at the
    1e-6 rad level (measured: 3e-9 rad; FoPtSMC with the same layer: 6e-6 rad and its
    chattering, from rho sign(sigma), essentially unchanged)."""
    fo = foptsmc.simulate("foptsmc", t_final=10.0)
    st = foptsmc.simulate("super_twisting", t_final=10.0)
    smooth = foptsmc.simulate("super_twisting", t_final=10.0, params={"error_layer": 1e-4})
    late = st.t >= 5.0

    def tv(r):
        return np.abs(np.diff(r.tau, axis=0)).sum(axis=0)
    assert np.abs(st.e[late]).max() < 1e-6
    assert np.abs(st.sigma[late]).max() < 1e-2
    assert np.all(tv(st) < 0.5 * tv(fo))
    assert np.abs(smooth.e[late]).max() < 1e-6
    assert np.all(tv(smooth) < 1e-2 * tv(fo))


def test_c_loop_matches_the_python_reference():
    c = foptsmc.simulate("super_twisting", backend="c", t_final=0.02)
    py = foptsmc.simulate("super_twisting", backend="python", t_final=0.02)
    np.testing.assert_allclose(c.tau, py.tau, rtol=1e-7, atol=1e-7)


def test_gains_meet_the_documented_condition():
    """Moreno & Osorio (2012): k2 > L and k1^2 >= 4 L (k2 + L) / (k2 - L), with L = 2.5
    rad/s^3 the bound on |d'| measured on the paper's scenario (module docstring)."""
    rows = {r.name: r.default for r in foptsmc.laws()["super_twisting"]["params"]}
    L = 2.5
    assert rows["k2"] > L and rows["k1"] ** 2 >= 4 * L * (rows["k2"] + L) / (rows["k2"] - L)
