"""Robots from an MJCF (issue 19, item 2): Robot.from_mjcf against MuJoCo's own mj_fullM,
qfrc_bias and qfrc_passive, and against Pinocchio where a URDF of the same arm exists."""
from __future__ import annotations

import pathlib

import numpy as np
import pytest

import foptsmc

mujoco = pytest.importorskip("mujoco")
pin = pytest.importorskip("pinocchio")

from foptsmc.symbolic import mjcf  # noqa: E402

ARMS = {name: foptsmc.robots.mjcf_path(name) for name in ("panda", "ur5e")}
DATA = ARMS["panda"].parent
TOL = 1e-10


def _rel(a, b):
    return np.linalg.norm(np.ravel(a) - np.ravel(b)) / max(np.linalg.norm(np.ravel(b)), 1e-300)


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_generated_c_matches_mujoco(arm):
    """M (armature included), the rigid bias C qd + G and the damping torque of the compiled
    robot at 50 random states against MuJoCo's mj_fullM, qfrc_bias and qfrc_passive."""
    path = ARMS[arm]
    robot = foptsmc.Robot.from_mjcf(path)
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    assert robot.n == m.nv and robot.name == arm
    assert robot.joint_names == tuple(
        mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt))
    np.testing.assert_array_equal(robot.armature, m.dof_armature)
    np.testing.assert_array_equal(robot.damping, m.dof_damping)
    assert robot.friction == (0.0,) * robot.n  # Menagerie's arms have no frictionloss
    np.testing.assert_array_equal(robot.position_lower, m.jnt_range[:, 0])
    np.testing.assert_array_equal(robot.torque_limit, m.jnt_actfrcrange[:, 1])
    np.testing.assert_array_equal(robot.home, m.key_qpos[0])
    assert robot.mjcf_options["timestep"] == m.opt.timestep
    rng = np.random.default_rng(11)
    worst = np.zeros(3)
    for _ in range(50):
        q, qd = rng.uniform(-2.5, 2.5, robot.n), rng.uniform(-3, 3, robot.n)
        d.qpos[:], d.qvel[:] = q, qd
        mujoco.mj_forward(m, d)
        full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, full)
        h = robot.bias(q, qd)
        worst = np.maximum(worst, [
            _rel(robot.mass_matrix(q), full),
            _rel(h - np.array(robot.damping) * qd, d.qfrc_bias),  # MuJoCo: C qd + G only
            _rel(h - d.qfrc_bias, -d.qfrc_passive)])              # the damping torque
    print(f"{arm}: M {worst[0]:.1e}, qfrc_bias {worst[1]:.1e}, qfrc_passive {worst[2]:.1e}")
    assert np.all(worst <= TOL), worst


@pytest.mark.parametrize("arm", ["ur5", "panda"])
def test_same_arm_from_mujoco_and_from_the_urdf_against_pinocchio(arm):
    """MuJoCo compiles URDF too: the shipped URDF through MuJoCo's compiler and
    Robot.from_mjcf against Pinocchio on the same file (M, h with the file's damping)."""
    path = foptsmc.robots.path(arm)
    robot = foptsmc.Robot.from_mjcf(path, name=f"{arm}_via_mujoco")
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    assert robot.joint_names == tuple(model.names[1:])
    np.testing.assert_array_equal(robot.damping, model.damping)
    rng = np.random.default_rng(12)
    worst = np.zeros(2)
    for _ in range(30):
        q, qd = rng.uniform(-2, 2, robot.n), rng.uniform(-2, 2, robot.n)
        qp = pin.integrate(model, pin.neutral(model), q)
        full = pin.crba(model, data, qp)
        full = np.triu(full) + np.triu(full, 1).T
        h_pin = pin.nonLinearEffects(model, data, qp, qd) + model.damping * qd
        worst = np.maximum(worst, [_rel(robot.mass_matrix(q), full),
                                   _rel(robot.bias(q, qd), h_pin)])
    assert np.all(worst <= TOL), worst


GRIPPER = """<mujoco model="arm with gripper">
  <compiler angle="radian"/>
  <worldbody>
    <body name="l1" pos="0 0 0.1">
      <joint name="j1" axis="0 0 1" damping="0.5" armature="0.02" frictionloss="0.3"/>
      <inertial mass="1" pos="0.1 0 0" diaginertia="0.01 0.02 0.02"/>
      <body name="l2" pos="0.2 0 0" euler="1.5707963267948966 0 0">
        <joint name="j2" axis="0 1 0" pos="0.01 0 0" range="-2 2"/>
        <inertial mass="0.5" pos="0.1 0.01 0" quat="0.9 0.1 0.2 0.3" diaginertia="0.003 0.004 0.005"/>
        <body name="finger" pos="0.2 0 0">
          <joint name="slide" type="slide" axis="1 0 0" range="0 0.04"/>
          <inertial mass="0.1" pos="0 0 0" diaginertia="1e-4 1e-4 1e-4"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def test_joint_offsets_rotated_inertias_and_a_locked_slide():
    """A joint away from its body's origin (pos), a rotated principal inertia (quat), an
    Euler-angle frame and a gripper slide outside the chain (locked at 0, its mass kept)."""
    model = mjcf.load(GRIPPER)
    assert model.joint_names == ("j1", "j2")
    assert (model.armature, model.damping, model.friction) == ((0.02, 0.0), (0.5, 0.0),
                                                               (0.3, 0.0))
    assert model.position_lower[0] == -np.inf and model.position_upper[1] == 2.0
    import casadi as ca
    q, qd = ca.SX.sym("q", 2), ca.SX.sym("qd", 2)
    f_m = ca.Function("M", [q], [model.mass(q)])
    f_h = ca.Function("h", [q, qd], [model.rigid.bias(q, qd)])
    m = mujoco.MjModel.from_xml_string(GRIPPER)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(5)
    for _ in range(20):
        qv, qdv = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2)
        d.qpos[:] = [*qv, 0.0]
        d.qvel[:] = [*qdv, 0.0]
        mujoco.mj_forward(m, d)
        full = np.zeros((3, 3))
        mujoco.mj_fullM(m, d, full)
        assert _rel(np.array(f_m(qv)), full[:2, :2]) <= TOL
        assert _rel(np.array(f_h(qv, qdv)).ravel(), d.qfrc_bias[:2]) <= TOL


@pytest.mark.parametrize("text, message", [
    ('<mujoco><worldbody><body><freejoint/><inertial mass="1" pos="0 0 0" '
     'diaginertia="1 1 1"/></body></worldbody></mujoco>', "free joint"),
    ('<mujoco><worldbody><body><joint name="a"/><joint name="b"/><inertial mass="1" '
     'pos="0 0 0" diaginertia="1 1 1"/></body></worldbody></mujoco>', "more than one joint"),
    ('<mujoco><worldbody><body><joint name="a" type="slide"/><inertial mass="1" '
     'pos="0 0 0" diaginertia="1 1 1"/></body></worldbody></mujoco>', "no hinge joint"),
    ('<mujoco><worldbody><body><joint name="a" stiffness="3"/><inertial mass="1" '
     'pos="0 0 0" diaginertia="1 1 1"/></body></worldbody></mujoco>', "spring"),
    ('<mujoco><worldbody><body><joint name="a" ref="0.3"/><inertial mass="1" '
     'pos="0 0 0" diaginertia="1 1 1"/></body></worldbody></mujoco>', "reference angle"),
    ('<mujoco><option gravity="0 0 -9.8"/><worldbody><body><joint name="a"/><inertial '
     'mass="1" pos="0 0 0" diaginertia="1 1 1"/></body></worldbody></mujoco>', "gravity"),
    ('<mujoco><worldbody><body><joint name="a"/></body></wor', "could not compile"),
])
def test_unsupported_mjcf_is_refused_by_name(text, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes MUJOCO_LOG.TXT into the working folder
    with pytest.raises(mjcf.MJCFError, match=message):
        mjcf.load(text)
    with pytest.raises(foptsmc.InvalidInputError, match=message):
        foptsmc.Robot.from_mjcf(text)


def test_bad_choice_of_joints_and_missing_file():
    with pytest.raises(foptsmc.InvalidInputError, match="joint 'nope' is not in the MJCF"):
        foptsmc.Robot.from_mjcf(ARMS["panda"], joints=["joint1", "nope"])
    with pytest.raises(foptsmc.InvalidInputError, match="joint 'slide' is not a hinge"):
        foptsmc.Robot.from_mjcf(GRIPPER, joints=["j1", "slide"])
    with pytest.raises(foptsmc.InvalidInputError, match="does not exist"):
        foptsmc.Robot.from_mjcf(DATA / "missing.xml")
    with pytest.raises(foptsmc.InvalidInputError, match="damping has 2 values for 7"):
        foptsmc.Robot.from_mjcf(ARMS["panda"], damping=[1, 2])
