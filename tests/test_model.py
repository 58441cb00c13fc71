"""PUMA 560 model (AKB 1986): reference values, structure, and generated C vs CasADi."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from foptsmc import model
from foptsmc.symbolic import functions, puma560

RNG = np.random.default_rng(20261213)
STATES = [(RNG.uniform(-np.pi, np.pi, 3), RNG.uniform(-3, 3, 3)) for _ in range(25)]


def akb_velocity_terms(q, qd):
    """AKB's explicit h(q, qd) (b112, b113, ... of puma560-akb.md): an independent oracle
    for C qd, which the product derives from M by Christoffel symbols."""
    I = puma560.I
    s2, c2, s3, c3 = np.sin(q[1]), np.cos(q[1]), np.sin(q[2]), np.cos(q[2])
    s23, c23 = np.sin(q[1] + q[2]), np.cos(q[1] + q[2])
    s223, c223 = np.sin(2 * q[1] + q[2]), np.cos(2 * q[1] + q[2])
    b112 = (2 * (-I[3] * s2 * c2 + I[5] * c223 + I[7] * s23 * c23 - I[12] * s223
                 + 2 * I[15] * s23 * c23 + I[16] * c223 + I[21] * s23 * c23
                 + I[22] * (1 - 2 * s23**2)) + I[10] * (1 - 2 * s23**2)
            + I[11] * (1 - 2 * s2**2))
    b113 = (2 * (I[5] * c2 * c23 + I[7] * s23 * c23 - I[12] * c2 * s23 + 2 * I[15] * s23 * c23
                 + I[16] * c2 * c23 + I[21] * s23 * c23 + I[22] * (1 - 2 * s23**2))
            + I[10] * (1 - 2 * s23**2))
    b123 = 2 * (-I[8] * s23 + I[13] * c23 + I[18] * s23)
    b223 = 2 * (-I[12] * s3 + I[5] * c3 + I[16] * c3)
    c12 = I[4] * c2 - I[8] * s23 - I[9] * s2 + I[13] * c23 + I[18] * s23
    c13, c21, c23_, c31 = b123 / 2, -b112 / 2, b223 / 2, -b113 / 2
    c32 = -c23_
    return np.array([
        b112 * qd[0] * qd[1] + b113 * qd[0] * qd[2] + b123 * qd[1] * qd[2]
        + c12 * qd[1] ** 2 + c13 * qd[2] ** 2,
        b223 * qd[1] * qd[2] + c21 * qd[0] ** 2 + c23_ * qd[2] ** 2,
        c31 * qd[0] ** 2 + c32 * qd[1] ** 2,
    ])


def test_reference_values_at_zero():
    np.testing.assert_allclose(model.mass_matrix([0, 0, 0]), [
        [3.928, -0.110631, -0.134431],
        [-0.110631, 6.7735, 0.3245],
        [-0.134431, 0.3245, 1.1625]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.gravity([0, 0, 0]), [0, -36.951, 0.249], atol=1e-12)
    h = model.coriolis_matrix([0, 0, 0], [1, 1, 1]) @ np.ones(3)
    np.testing.assert_allclose(h, [2.110768, 0.764288, -0.735772], atol=1e-6)


@pytest.mark.parametrize("q,qd", STATES)
def test_coriolis_matches_akb_explicit_terms(q, qd):
    np.testing.assert_allclose(model.coriolis_matrix(q, qd) @ qd, akb_velocity_terms(q, qd),
                               rtol=1e-12, atol=1e-12)


def _mdot_minus_2c():
    q, qd = ca.SX.sym("q", 3), ca.SX.sym("qd", 3)
    m = puma560.mass_matrix(q)
    mdot = ca.reshape(ca.mtimes(ca.jacobian(ca.vec(m), q), qd), 3, 3)
    return ca.Function("n", [q, qd], [mdot - 2 * puma560.coriolis_matrix(q, qd)])


@pytest.mark.parametrize("q,qd", STATES)
def test_mass_spd_and_skew_symmetry(q, qd):
    m = model.mass_matrix(q)
    np.testing.assert_allclose(m, m.T, rtol=0, atol=0)
    assert np.linalg.eigvalsh(m).min() > 0.5
    n = np.asarray(_mdot_minus_2c()(q, qd))
    np.testing.assert_allclose(n + n.T, 0, atol=1e-12)


def test_gravity_is_a_gradient():
    """G = dU/dq: its Jacobian is symmetric and G1 = 0 (the base axis is vertical)."""
    q = ca.SX.sym("q", 3)
    jac = ca.Function("j", [q], [ca.jacobian(puma560.gravity(q), q)])
    for q0, _ in STATES:
        j = np.asarray(jac(q0))
        np.testing.assert_allclose(j, j.T, atol=1e-12)
        assert model.gravity(q0)[0] == 0.0


@pytest.mark.parametrize("q,qd", STATES[:10])
def test_generated_c_equals_casadi(q, qd):
    rel = dict(rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(model.mass_matrix(q), np.asarray(functions.get("mass")(q)), **rel)
    np.testing.assert_allclose(model.coriolis_matrix(q, qd),
                               np.asarray(functions.get("coriolis")(q, qd)), **rel)
    np.testing.assert_allclose(model.gravity(q), np.asarray(functions.get("gravity")(q)).ravel(),
                               **rel)


def test_bad_model_input():
    with pytest.raises(ValueError, match="shape"):
        model.mass_matrix([0, 0])
    with pytest.raises(ValueError, match="NaN"):
        model.gravity([0, np.nan, 0])
    with pytest.raises(ValueError, match="qd"):
        model.coriolis_matrix([0, 0, 0], [[1, 2, 3]])
