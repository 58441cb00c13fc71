"""Joint terms (armature, viscous damping, Coulomb friction) in the model, the law and the
plant (issue 19, item 1): symbolic/robot.py's with_joint_terms, the URDF's
<dynamics damping friction>, the overrides of Robot.from_urdf and Robot.variant."""
from __future__ import annotations

import math
import pathlib

import casadi as ca
import numpy as np
import pytest

import foptsmc
from foptsmc.symbolic import functions, puma560, urdf
from foptsmc.symbolic.robot import FRICTION_VELOCITY, with_joint_terms

DATA = pathlib.Path(__file__).resolve().parent / "data"
TWO_LINK = DATA / "two_link.urdf"


def _mh(model):
    q, qd, a = (ca.SX.sym(s, model.n) for s in ("q", "qd", "a"))
    return (ca.Function("M", [q], [model.mass(q)]), ca.Function("h", [q, qd], [model.bias(q, qd)]),
            ca.Function("id", [q, qd, a], [model.inverse_dynamics(q, qd, a)]))


def test_terms_enter_m_h_and_the_newton_euler_torque():
    rigid = urdf.load(TWO_LINK)
    arm, damp, fric = (0.05, 0.2), (1.5, 0.7), (0.3, 2.0)
    model = with_joint_terms(rigid, armature=arm, damping=damp, friction=fric)
    assert model.rigid is rigid and (model.armature, model.damping, model.friction) == (
        arm, damp, fric)
    m0, h0, id0 = _mh(rigid)
    m1, h1, id1 = _mh(model)
    rng = np.random.default_rng(4)
    for _ in range(20):
        q, qd, a = rng.uniform(-2, 2, 2), rng.uniform(-0.05, 0.05, 2), rng.uniform(-9, 9, 2)
        np.testing.assert_allclose(np.array(m1(q)), np.array(m0(q)) + np.diag(arm),
                                   rtol=1e-14, atol=1e-14)
        joint = np.array(damp) * qd + np.array(fric) * np.tanh(qd / FRICTION_VELOCITY)
        np.testing.assert_allclose(np.array(h1(q, qd)).ravel(),
                                   np.array(h0(q, qd)).ravel() + joint, rtol=1e-13, atol=1e-13)
        # the laws' torque (Newton-Euler + joint terms) is M a + h of the same model
        np.testing.assert_allclose(np.array(id1(q, qd, a)).ravel(),
                                   (np.array(m1(q)) @ a) + np.array(h1(q, qd)).ravel(),
                                   rtol=1e-12, atol=1e-12)


def test_urdf_dynamics_are_read_and_overridden():
    text = TWO_LINK.read_text().replace(
        '<limit lower="-3.14159265358979" upper="3.14159265358979" effort="50" velocity="4"/>',
        '<limit lower="-3.14159265358979" upper="3.14159265358979" effort="50" velocity="4"/>'
        '<dynamics damping="10" friction="1"/>')
    assert "<dynamics" in text
    model = urdf.load(text)
    assert model.damping == (10.0, 0.0) and model.friction == (1.0, 0.0)
    assert model.armature is None
    over = urdf.load(text, damping=2.0, armature=[0.1, 0.2])
    assert over.damping == (2.0, 2.0) and over.friction == (1.0, 0.0)
    assert over.armature == (0.1, 0.2)
    with pytest.raises(urdf.URDFError, match="joint 'joint1' <dynamics>: damping"):
        urdf.load(text.replace('damping="10"', 'damping="-1"'))
    with pytest.raises(urdf.URDFError, match="friction.*not a number"):
        urdf.load(text.replace('friction="1"', 'friction="abc"'))


@pytest.mark.parametrize("kwargs, message", [
    ({"damping": -1.0}, "damping of joint 0 is -1.0"),
    ({"armature": [0.1]}, "armature has 1 values for 2 joints"),
    ({"friction": float("nan")}, "friction of joint 0 is nan"),
    ({"damping": "1"}, "damping = '1' must be a number"),
    ({"armature": [0.1, True]}, "must be a number"),
])
def test_bad_joint_terms_are_refused_by_name(kwargs, message):
    with pytest.raises(ValueError, match=message):
        with_joint_terms(urdf.load(TWO_LINK), **kwargs)
    with pytest.raises(foptsmc.InvalidInputError, match=message.split(" of joint")[0]):
        foptsmc.Robot.from_urdf(TWO_LINK, **kwargs)


def test_puma_keeps_no_joint_terms_and_its_functions():
    """The paper's model: no joint terms, and with_joint_terms without terms changes none of
    its generated functions (the reproduction stays bit-identical)."""
    base = puma560.model()
    assert not base.has_joint_terms() and base.rigid is None
    same = with_joint_terms(base)
    ref = functions.robot_functions(base, "fopgen_")
    new = functions.robot_functions(same, "fopgen_")
    for key in ref:
        assert ref[key].serialize() == new[key].serialize(), key
    assert foptsmc.Robot.puma560().armature == (0.0, 0.0, 0.0)


def test_generated_c_has_the_terms_and_a_variant_differs():
    robot = foptsmc.Robot.from_urdf(TWO_LINK, armature=0.05, damping=[1.5, 0.7],
                                    friction=0.3)
    rigid = foptsmc.Robot.from_urdf(TWO_LINK)
    assert robot.armature == (0.05, 0.05) and robot.damping == (1.5, 0.7)
    q, qd = np.array([0.3, -0.8]), np.array([0.4, -0.02])
    np.testing.assert_allclose(robot.mass_matrix(q), rigid.mass_matrix(q) + 0.05 * np.eye(2),
                               rtol=1e-14, atol=1e-15)
    joint = np.array([1.5, 0.7]) * qd + 0.3 * np.tanh(qd / FRICTION_VELOCITY)
    np.testing.assert_allclose(robot.bias(q, qd), rigid.bias(q, qd) + joint, rtol=1e-13)
    plant = robot.variant(damping=0.0, friction=[0.0, 1.0])
    assert plant.damping == (0.0, 0.0) and plant.friction == (0.0, 1.0)
    assert plant.armature == (0.05, 0.05)  # kept from the model
    np.testing.assert_allclose(
        plant.bias(q, qd), rigid.bias(q, qd) + [0.0, math.tanh(qd[1] / FRICTION_VELOCITY)],
        rtol=1e-13)
    with pytest.raises(foptsmc.InvalidInputError, match="damping has 3 values for 2 joints"):
        robot.variant(damping=[1, 2, 3])


def _first_error_zero_crossing(run) -> int:
    flips = (np.sign(run.e[1:]) != np.sign(run.e[:-1])).any(axis=1)
    return int(np.argmax(flips)) + 1 if flips.any() else len(run.t)


def test_c_loop_matches_the_python_reference_with_joint_terms():
    """The C loop against the Python reference on an arm with all three joint terms, by the
    argument of tests/test_c_vs_python.py (part 1): until the error first crosses zero the
    sampled loop has bounded sensitivity, so the runs agree to amplified rounding; the same
    bounds as there."""
    robot = foptsmc.Robot.from_urdf(TWO_LINK, armature=0.05, damping=[1.5, 0.7],
                                    friction=[0.3, 0.2])
    runs = [foptsmc.simulate(robot=robot, t_final=0.3, backend=b) for b in ("c", "python")]
    c, py = runs
    k = min(_first_error_zero_crossing(c), _first_error_zero_crossing(py))
    assert c.t[k - 1] > 0.05, "the error reached zero implausibly early"
    s = slice(0, k)
    assert (np.sign(c.sigma[s]) == np.sign(py.sigma[s])).all()
    np.testing.assert_allclose(c.q[s], py.q[s], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.qd[s], py.qd[s], rtol=0, atol=1e-7)
    np.testing.assert_allclose(c.tau[s], py.tau[s], rtol=1e-6, atol=1e-6)


def test_controller_that_knows_the_terms_tracks_and_one_that_does_not_is_worse():
    """The law's model with the plant's joint terms settles like the rigid case; the same
    plant under a controller without them (the situation of a Menagerie arm) tracks worse."""
    knows = foptsmc.Robot.from_urdf(TWO_LINK, armature=0.05, damping=[3.0, 2.0])
    blind = foptsmc.Robot.from_urdf(TWO_LINK)
    plant = blind.variant(armature=0.05, damping=[3.0, 2.0])
    t1, t2 = foptsmc.predefined_time_bound()
    good = foptsmc.simulate(robot=knows, t_final=t1 + t2 + 0.5)
    bad = foptsmc.simulate(robot=blind, plant=plant, t_final=t1 + t2 + 0.5)
    assert good.max_abs_error_after(t1 + t2) < 1e-4
    assert bad.max_abs_error_after(t1 + t2) > 10 * good.max_abs_error_after(t1 + t2)


def test_monitor_in_c_equals_the_same_verdict_from_the_python_log():
    """The C monitor against guarantee.from_log on the same run's full log; a plant whose
    joint terms the controller does not know is reported as not held."""
    from foptsmc import guarantee
    knows = foptsmc.Robot.from_urdf(TWO_LINK, armature=0.05, damping=[3.0, 2.0])
    blind = foptsmc.Robot.from_urdf(TWO_LINK)
    plant = blind.variant(armature=0.05, damping=[3.0, 2.0])
    t1, t2 = foptsmc.predefined_time_bound(n=2)
    good = foptsmc.simulate(robot=knows, t_final=t1 + t2 + 0.2)
    assert good.guarantee == guarantee.from_log(good, knows, good.params)
    assert good.guarantee.held
    bad = foptsmc.simulate(robot=blind, plant=plant, t_final=t1 + t2 + 0.2)
    assert not bad.guarantee.held
    assert bad.guarantee == guarantee.from_log(bad, blind, bad.params)
