"""The generated FoPtSMC law in C equals its CasADi form; predefined-time bounds."""
from __future__ import annotations

import math

import numpy as np
import pytest

import foptsmc
from foptsmc.symbolic import functions

RNG = np.random.default_rng(7)
DT = 1e-4


def fused_law():
    """The law of eq. (10) with sigma of eq. (6) as ONE CasADi function, built here from
    symbolic/foptsmc_law.py (the C library ships only its two halves)."""
    import casadi as ca
    from foptsmc.symbolic import foptsmc_law, puma560
    syms = [ca.SX.sym(name, 3) for name in ("q", "qd", "q_des", "qd_des", "qdd_des", "da",
                                            "d1a")]
    p, k = foptsmc_law.param_symbols()
    tau, sigma = foptsmc_law.control_law(puma560.model(), *syms, k)
    return ca.Function("foptsmc_fused", syms + [p], [tau, sigma])


def halves():
    """The generated halves (what the C step calls), with the law interface's inputs."""
    surface, torque = (functions.get(name) for name in ("foptsmc_surface", "foptsmc_torque"))

    def run(q, qd, q_des, qd_des, qdd_des, da, d1a, p):
        stage = (q, qd, q_des, qd_des, qdd_des, da, d1a, np.zeros(0), p, DT)
        sigma, powers = surface(*stage)
        tau, _, _ = torque(*stage, sigma, powers)
        return tau, sigma
    return run


@pytest.mark.parametrize("trial", range(10))
def test_first_step_matches_casadi_law(trial):
    """On a fresh controller the fractional inputs are known exactly: the first GL sample
    gives D^alpha sign(e) = dt^-alpha sign(e) and D^(1+alpha) sign(e) = dt^-(1+alpha) sign(e)."""
    params = foptsmc.FoPtSMCParams(
        a1=RNG.uniform(1, 10), a2=RNG.uniform(1, 10), a3=RNG.uniform(1e-4, 1e-2),
        b1=RNG.uniform(5, 50), b2=RNG.uniform(5, 50), eta=RNG.uniform(0.1, 0.9),
        mu=RNG.uniform(0.05, 0.9), alpha=RNG.uniform(0.01, 0.9), e_min=[0.0, 1e-6][trial % 2])
    dt = 1e-4
    q, qd = RNG.uniform(-1, 1, 3), RNG.uniform(-1, 1, 3)
    q_des, qd_des, qdd_des = RNG.uniform(-1, 1, 3), RNG.uniform(-1, 1, 3), RNG.uniform(-1, 1, 3)
    ctl = foptsmc.Controller(params, dt=dt)
    tau_c = ctl.step(0.0, q, qd, q_des, qd_des, qdd_des)
    sign_e = np.sign(q - q_des)
    da = dt ** -params.alpha * sign_e
    tau, sigma = fused_law()(q, qd, q_des, qd_des, qdd_des, da, da / dt,
                             params.law_vector())
    np.testing.assert_allclose(tau_c, np.asarray(tau).ravel(), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(ctl.sigma, np.asarray(sigma).ravel(), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("layers", [(0.0, 0.0), (1e-2, 1e-4)])
def test_the_two_halves_are_the_law_bit_for_bit(layers):
    """foptsmc_surface then foptsmc_torque (what the C step calls) give the fused law of
    eq. (10) (built in this test from symbolic/) sigma and tau exactly: the same operations
    on the same values, including e = 0, sigma = 0 and the e_min floor."""
    law = fused_law()
    surface, torque = (functions.get(name) for name in ("foptsmc_surface", "foptsmc_torque"))
    rng = np.random.default_rng(11)
    for trial in range(200):
        params = foptsmc.FoPtSMCParams(e_min=[0.0, 1e-6, 1e-2][trial % 3],
                                       boundary_layer=layers[0], error_layer=layers[1])
        p = params.law_vector()
        q, qd, qdd_des = (rng.uniform(-2, 2, 3) for _ in range(3))
        q_des = q - rng.choice([0.0, 1e-9, 1e-3, 0.5], 3) * rng.choice([-1.0, 1.0], 3)
        qd_des = qd - rng.uniform(-1, 1, 3)
        da, d1a = rng.uniform(-50, 50, 3), rng.uniform(-1e4, 1e4, 3)
        if trial % 7 == 0:  # sigma = 0 exactly on joint 0: e = edot = D^alpha = 0
            q_des[0], qd_des[0], da[0] = q[0], qd[0], 0.0
        tau, sigma = (np.asarray(v).ravel() for v in law(q, qd, q_des, qd_des, qdd_des, da,
                                                         d1a, p))
        stage = (q, qd, q_des, qd_des, qdd_des, da, d1a, np.zeros(0), p, DT)
        sigma2, powers = surface(*stage)
        tau2 = np.asarray(torque(*stage, sigma2, powers)[0]).ravel()
        assert np.array_equal(np.asarray(sigma2).ravel(), sigma), trial
        assert np.array_equal(tau2, tau), trial
        assert np.all(np.isfinite(tau))


def test_singular_term_rule_at_zero_error():
    """e = 0 exactly: the paper's rule (e_min = 0) drops |e|^(-eta/2) edot; a floor keeps it
    finite at e_min^(-eta/2) edot."""
    law = halves()
    z = np.zeros(3)
    qd = np.array([0.3, -0.2, 0.1])
    paper = foptsmc.FoPtSMCParams(e_min=0.0)
    floored = foptsmc.FoPtSMCParams(e_min=1e-8)
    tau0, _ = law(z, qd, z, z, z, z, z, paper.law_vector())
    tau1, _ = law(z, qd, z, z, z, z, z, floored.law_vector())
    assert np.all(np.isfinite(np.asarray(tau0)))
    m = foptsmc.model.mass_matrix(z)
    extra = -m @ (floored.a2 * (1 - floored.eta / 2) * 1e-8 ** (-floored.eta / 2) * qd)
    np.testing.assert_allclose(np.asarray(tau1).ravel() - np.asarray(tau0).ravel(), extra,
                               rtol=1e-10)


def test_predefined_time_bound_values():
    """foptsmc-notes.md: T1 = 1.8187 s, T2 = 1.0617 s for Table 1, n = 3."""
    t1, t2 = foptsmc.predefined_time_bound()
    assert t1 == pytest.approx(1.8187, abs=5e-5)
    assert t2 == pytest.approx(1.0617, abs=5e-5)
    p = foptsmc.FoPtSMCParams()
    assert t1 == pytest.approx(math.pi / (p.eta * math.sqrt(p.a1 * p.a2 * 3 ** (-p.eta / 4))))


def test_c_predefined_time_bound_equals_python():
    """The C API's bound comes from the same symbolic expression, through generated code."""
    from foptsmc._ffi import ffi, lib

    for n in (1, 3, 6):
        p = foptsmc.FoPtSMCParams(a1=3.0, a2=7.0, b1=12.0, b2=40.0, eta=0.45, mu=0.2)
        t1, t2 = ffi.new("double *"), ffi.new("double *")
        assert lib.fop_foptsmc_predefined_time_bound(p.to_c(), n, t1, t2) == lib.FOP_OK
        assert (t1[0], t2[0]) == pytest.approx(foptsmc.predefined_time_bound(p, n), rel=1e-14)
    assert lib.fop_foptsmc_predefined_time_bound(foptsmc.FoPtSMCParams().to_c(), 0, t1, t2) \
        == lib.FOP_ERR_PARAM
