"""The comparison controller (a restatement of ref. 31): generated C vs CasADi, C loop vs
the Python reference, convergence on the paper's scenario, parameter validation."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc
from foptsmc.symbolic import functions

RNG = np.random.default_rng(31)


@pytest.mark.parametrize("trial", range(8))
def test_first_step_matches_casadi_law(trial):
    """Fresh controller: D^alpha sign(s) = dt^-alpha sign(s) (first GL sample), khat = 0."""
    g2 = RNG.uniform(1.1, 1.9)
    p = foptsmc.BaselineParams(k1=RNG.uniform(0.5, 2), k2=RNG.uniform(0.05, 0.5), g2=g2,
                               g1=g2 + RNG.uniform(0.05, 1.0), kappa0=RNG.uniform(0, 2),
                               kappa1=RNG.uniform(1, 20), rho_a=RNG.uniform(0, 10),
                               alpha=RNG.uniform(0.01, 0.9))
    dt = 1e-4
    q, qd, q_des, qd_des, qdd_des = (RNG.uniform(-1, 1, 3) for _ in range(5))
    ctl = foptsmc.Controller(p, dt=dt, controller="baseline")
    tau_c = ctl.step(0.0, q, qd, q_des, qd_des, qdd_des)
    khat = np.zeros(3)
    sign_s = np.asarray(functions.get("baseline_signal")(q, qd, q_des, qd_des, qdd_des, khat,
                                                          p.law_vector())).ravel()
    tau, s, _ = functions.get("baseline_torque")(q, qd, q_des, qd_des, qdd_des,
                                                 dt ** -p.alpha * sign_s, np.zeros(3), khat,
                                                 p.law_vector(), dt, np.zeros(3), np.zeros(0))
    np.testing.assert_allclose(tau_c, np.asarray(tau).ravel(), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(ctl.sigma, np.asarray(s).ravel(), rtol=1e-12, atol=1e-12)


def test_c_loop_matches_python_reference_in_the_smooth_phase():
    """Until s first crosses zero in some joint (in either run) sign(s) is constant and the
    loop is a smooth map in both backends; the runs then agree to rounding amplified by the
    step count (see test_c_vs_python.py for the argument), well under these bounds."""
    c = foptsmc.simulate("baseline", backend="c", t_final=0.3)
    py = foptsmc.simulate("baseline", backend="python", t_final=0.3)

    def first_s_flip(run):
        flips = (np.sign(run.sigma[1:]) != np.sign(run.sigma[:-1])).any(axis=1)
        return int(np.argmax(flips)) + 1 if flips.any() else len(run.t)

    k = min(first_s_flip(c), first_s_flip(py))
    assert k > 100
    np.testing.assert_allclose(c.q[:k], py.q[:k], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.tau[:k], py.tau[:k], rtol=1e-6, atol=1e-6)


def test_converges_on_the_paper_scenario():
    run = foptsmc.simulate("baseline", t_final=10.0)
    t1, t2 = foptsmc.predefined_time_bound()
    assert run.max_abs_error_after(t1 + t2) < 1e-4
    assert np.abs(run.e[0]).max() == pytest.approx(0.2)


@pytest.mark.parametrize("field,value,match", [
    ("k1", 0.0, "k1"), ("k2", -1.0, "k2"), ("g2", 1.0, "g2"), ("g2", 2.0, "g2"),
    ("g1", 1.4, "g1"), ("kappa0", -0.1, "kappa0"), ("kappa1", 0.0, "kappa1"),
    ("rho_a", -1.0, "rho_a"), ("alpha", 1.0, "alpha"), ("k1", float("nan"), "k1"),
])
def test_invalid_baseline_params(field, value, match):
    with pytest.raises(ValueError, match=match):
        foptsmc.BaselineParams(**{field: value})


def test_params_type_must_match_controller():
    with pytest.raises(ValueError, match="BaselineParams"):
        foptsmc.Controller(foptsmc.FoPtSMCParams(), controller="baseline")
    with pytest.raises(ValueError, match="FoPtSMCParams"):
        foptsmc.simulate("foptsmc", t_final=0.01, params=foptsmc.BaselineParams())
