"""URDF-derived models (symbolic.urdf): Pinocchio as the oracle, a closed-form two-link arm,
the shipped robot files, and the loader's error messages."""
from __future__ import annotations

import importlib.util
import math
import pathlib
import sys

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
try:
    from foptsmc.symbolic import urdf
except ImportError:  # installed package older than symbolic/urdf.py: use the source tree
    if str(REPO) not in sys.path:
        sys.path.insert(0, str(REPO))
    from symbolic import urdf
DATA = pathlib.Path(__file__).resolve().parent / "data"


def _robots_module():
    try:
        from foptsmc import robots
        return robots
    except ImportError:  # installed package has no robots subpackage yet
        init = REPO / "bindings" / "foptsmc" / "robots" / "__init__.py"
        spec = importlib.util.spec_from_file_location("foptsmc_robots_src", init,
                                                      submodule_search_locations=[])
        module = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = module  # importlib.resources finds it by name
        spec.loader.exec_module(module)
        return module


robots = _robots_module()
N_STATES = 50
TOL_ORACLE = 1e-10
TOL_CLOSED_FORM = 1e-12


def _functions(model):
    q, qd = ca.SX.sym("q", model.n), ca.SX.sym("qd", model.n)
    M, h, G = model.mass(q), model.bias(q, qd), model.gravity(q)
    for expr in (M, h, G):
        assert isinstance(expr, ca.SX)
    return (ca.Function("M", [q], [M]), ca.Function("h", [q, qd], [h]),
            ca.Function("G", [q], [G]))


def _states(model, seed):
    rng = np.random.default_rng(seed)
    lo = np.maximum(np.array(model.position_lower), -np.pi)
    hi = np.minimum(np.array(model.position_upper), np.pi)
    return [(rng.uniform(lo, hi), rng.uniform(-2.0, 2.0, model.n)) for _ in range(N_STATES)]


def _rel(a, b):
    return np.linalg.norm(np.asarray(a, float).ravel() - np.asarray(b, float).ravel()) \
        / np.linalg.norm(np.asarray(b, float).ravel())


def _pin_joint_torque(pmodel, qd):
    """The joint terms Pinocchio reads from the URDF's <dynamics damping friction> (which
    its rnea/nonLinearEffects leave out), in the model's form d qd + f tanh(qd / v_s)."""
    from symbolic.robot import FRICTION_VELOCITY
    qd = np.asarray(qd, float)
    return pmodel.damping * qd + pmodel.friction * np.tanh(qd / FRICTION_VELOCITY)


def _pin_terms(pmodel, q, qd):
    """M (with Pinocchio's armature), h (with the file's joint terms) and G."""
    data = pmodel.createData()
    # continuous joints are (cos, sin) pairs in Pinocchio's q: map the angles onto it
    q = pin.integrate(pmodel, pin.neutral(pmodel), np.asarray(q, float))
    M = pin.crba(pmodel, data, q)
    M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle only
    M = M + np.diag(pmodel.armature)
    h = pin.nonLinearEffects(pmodel, data, q, qd) + _pin_joint_torque(pmodel, qd)
    G = pin.computeGeneralizedGravity(pmodel, data, q)
    return M, h, G


def _max_errors(model, pmodel, seed):
    fM, fh, fG = _functions(model)
    errors = np.zeros(3)
    for q, qd in _states(model, seed):
        M, h, G = _pin_terms(pmodel, q, qd)
        errors = np.maximum(errors, [_rel(fM(q), M), _rel(fh(q, qd), h), _rel(fG(q), G)])
    return errors


# -- the shipped robots and the two-link arm against Pinocchio ----------------------------

CASES = {
    "ur5": lambda: robots.path("ur5"),
    "panda": lambda: robots.path("panda"),
    "two_link": lambda: DATA / "two_link.urdf",
}
SEEDS = {"ur5": 5, "panda": 7, "two_link": 2}


@pytest.mark.parametrize("case", sorted(CASES))
def test_against_pinocchio(case):
    path = CASES[case]()
    model = urdf.load(path)
    pmodel = pin.buildModelFromUrdf(str(path))
    assert pmodel.nv == model.n
    assert tuple(pmodel.names[1:]) == model.joint_names
    assert np.allclose(pmodel.gravity.linear, urdf.GRAVITY)
    errors = _max_errors(model, pmodel, seed=SEEDS[case])
    print(f"{case}: max relative error M {errors[0]:.2e}  h {errors[1]:.2e}  G {errors[2]:.2e}")
    assert np.all(errors <= TOL_ORACLE), errors


@pytest.mark.parametrize("case", sorted(CASES))
def test_inverse_dynamics_against_pinocchio_rnea(case):
    """The laws' torque M(q) a + h(q, qd) by one Newton-Euler pass (symbolic/rnea.py)
    equals Pinocchio's RNEA and the model's own M a + h."""
    path = CASES[case]()
    model = urdf.load(path)
    pmodel = pin.buildModelFromUrdf(str(path))
    data = pmodel.createData()
    q, qd, a = (ca.SX.sym(s, model.n) for s in ("q", "qd", "a"))
    f_id = ca.Function("id", [q, qd, a], [model.inverse_dynamics(q, qd, a)])
    f_ma = ca.Function("ma", [q, qd, a], [ca.mtimes(model.mass(q), a) + model.bias(q, qd)])
    rng = np.random.default_rng(SEEDS[case] + 100)
    worst = np.zeros(2)
    for qv, qdv in _states(model, SEEDS[case] + 100):
        av = rng.uniform(-20.0, 20.0, model.n)
        tau_pin = pin.rnea(pmodel, data, pin.integrate(pmodel, pin.neutral(pmodel), qv), qdv,
                           av) + pmodel.armature * av + _pin_joint_torque(pmodel, qdv)
        tau = f_id(qv, qdv, av)
        worst = np.maximum(worst, [_rel(tau, tau_pin), _rel(tau, f_ma(qv, qdv, av))])
    print(f"{case}: ID vs pinocchio.rnea {worst[0]:.2e}, vs M a + h {worst[1]:.2e}")
    assert np.all(worst <= TOL_ORACLE), worst


AWKWARD = """<robot name="awkward">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.05 -0.02 0.1" rpy="0.3 -0.2 0.7"/><mass value="2.5"/>
    <inertia ixx="0.03" ixy="0.002" ixz="-0.001" iyy="0.02" iyz="0.003" izz="0.04"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.2 0.01 0" rpy="1.5707963267948966 0 0"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="tool"><inertial><origin xyz="0 0 0.05"/><mass value="0.4"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="side"><inertial><mass value="0.7"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <link name="c"><inertial><origin xyz="0.1 0 0.02"/><mass value="0.9"/>
    <inertia ixx="0.004" ixy="0.0005" ixz="0" iyy="0.005" iyz="0" izz="0.003"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.4"/><axis xyz="0 0 2"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.1 0.05 0.2" rpy="-1.5707963267948966 0.1 0"/><axis xyz="1 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="side_mount" type="fixed"><parent link="b"/><child link="side"/>
    <origin xyz="0.1 -0.1 0" rpy="0 0.5 0"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0.4 0 0" rpy="0 0 -1.5707963267948966"/><axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="2"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="c"/><child link="tool"/>
    <origin xyz="0.2 0 0" rpy="0.2 0.3 0.1"/></joint>
</robot>"""


def test_inverse_dynamics_of_awkward_geometry_against_pinocchio():
    """A non-unit axis (0 0 2), an oblique one (1 1 0), a negative coordinate axis, rotated
    joint and inertial origins (right angles among them), a fixed side branch and a fixed
    tool: the Newton-Euler pass, M and h against Pinocchio (which reads axes as unit)."""
    model = urdf.load(AWKWARD)
    pmodel = pin.buildModelFromXML(AWKWARD)
    assert pmodel.nv == model.n == 3
    data = pmodel.createData()
    q, qd, a = (ca.SX.sym(s, 3) for s in ("q", "qd", "a"))
    f_id = ca.Function("id", [q, qd, a], [model.inverse_dynamics(q, qd, a)])
    fM, fh, _ = _functions(model)
    rng = np.random.default_rng(21)
    worst = np.zeros(3)
    for _ in range(30):
        qv, qdv, av = rng.uniform(-2, 2, 3), rng.uniform(-3, 3, 3), rng.uniform(-20, 20, 3)
        qp = pin.integrate(pmodel, pin.neutral(pmodel), qv)
        M, h, _ = _pin_terms(pmodel, qv, qdv)
        worst = np.maximum(worst, [_rel(f_id(qv, qdv, av), pin.rnea(pmodel, data, qp, qdv, av)),
                                   _rel(fM(qv), M), _rel(fh(qv, qdv), h)])
    print(f"awkward: ID {worst[0]:.2e}, M {worst[1]:.2e}, h {worst[2]:.2e}")
    assert np.all(worst <= TOL_ORACLE), worst


def test_inverse_dynamics_is_cheaper_than_forming_the_mass_matrix():
    """What the Newton-Euler pass is for (issue 11): the Panda's torque expression needs far
    fewer operations than M(q) a + h(q, qd) with M formed."""
    model = urdf.load(robots.path("panda"))
    q, qd, a = (ca.SX.sym(s, model.n) for s in ("q", "qd", "a"))
    ops_id = ca.Function("id", [q, qd, a], [ca.cse(model.inverse_dynamics(q, qd, a))])
    ops_ma = ca.Function("ma", [q, qd, a],
                         [ca.cse(ca.mtimes(model.mass(q), a) + model.bias(q, qd))])
    print(f"panda: {ops_id.n_instructions()} instructions (Newton-Euler) vs "
          f"{ops_ma.n_instructions()} (M a + h)")
    assert ops_id.n_instructions() < 0.5 * ops_ma.n_instructions()


def test_right_angles_are_exact(monkeypatch):
    """URDF right angles (rpy = the double nearest pi/2, cosine 6.1e-17) become exact
    rotations: fewer operations, the same dynamics to rounding level."""
    path = robots.path("panda")

    def built():
        model = urdf.load(path)
        q, qd = ca.SX.sym("q", model.n), ca.SX.sym("qd", model.n)
        return ca.Function("mh", [q, qd], [ca.cse(ca.vertcat(ca.vec(model.mass(q)),
                                                             model.bias(q, qd)))])

    snapped = built()
    monkeypatch.setattr(urdf, "RIGHT_ANGLE_SNAP", 0.0)  # nothing is within 0 of 0: no snap
    raw = built()
    print(f"panda M and h: {snapped.n_instructions()} operations, "
          f"{raw.n_instructions()} without exact right angles")
    assert snapped.n_instructions() < 0.8 * raw.n_instructions()
    rng = np.random.default_rng(3)
    for _ in range(20):
        qv, qdv = rng.uniform(-2, 2, 7), rng.uniform(-2, 2, 7)
        assert _rel(snapped(qv, qdv), raw(qv, qdv)) < 1e-14


@pytest.mark.parametrize("name", sorted(robots.BUILTIN))
def test_builtin_robots(name):
    entry = robots.BUILTIN[name]
    path = robots.path(name)
    assert path.is_file() and path.name == entry["file"]
    model = urdf.load(path, name=name, home=entry["home"])
    assert model.name == name and model.n == entry["n"]
    assert model.torque_limit == entry["torque_limit"]
    assert model.home_pose() == tuple(entry["home"])
    assert all(lo < v < hi for v, lo, hi in
               zip(entry["home"], model.position_lower, model.position_upper))
    assert model.velocity_limit is not None
    assert model.source == str(path)
    assert urdf.load(path).name == name  # <robot name> is already a C identifier
    assert np.all(np.linalg.eigvalsh(np.array(_functions(model)[0](entry["home"]))) > 0)
    with pytest.raises(KeyError, match="puma"):
        robots.path("puma")


def test_panda_has_no_fingers_but_keeps_the_hand():
    body = robots.path("panda").read_text().split("-->", 1)[1]  # after the header comment
    assert "prismatic" not in body and "finger" not in body
    assert 'name="panda_hand"' in body and 'type="fixed"' in body


# -- the closed-form two-link arm -----------------------------------------------------------

L1, LC1, M1, I1 = 0.5, 0.25, 2.0, 0.02
LC2, M2, I2 = 0.2, 1.0, 0.01
G0 = 9.81


def two_link_closed_form(q, qd):
    """Textbook planar two-link arm (e.g. Spong, Hutchinson & Vidyasagar, sec. 7.3), angles
    from the horizontal, gravity down, I_i about the centre of mass of link i."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    m11 = M1 * LC1**2 + I1 + M2 * (L1**2 + LC2**2 + 2 * L1 * LC2 * c2) + I2
    m12 = M2 * (LC2**2 + L1 * LC2 * c2) + I2
    m22 = M2 * LC2**2 + I2
    M = np.array([[m11, m12], [m12, m22]])
    hh = M2 * L1 * LC2 * s2
    C = np.array([[-hh * qd[1], -hh * (qd[0] + qd[1])], [hh * qd[0], 0.0]])
    G = np.array([(M1 * LC1 + M2 * L1) * G0 * math.cos(q[0])
                  + M2 * LC2 * G0 * math.cos(q[0] + q[1]),
                  M2 * LC2 * G0 * math.cos(q[0] + q[1])])
    return M, C, G


def test_two_link_closed_form():
    model = urdf.load(DATA / "two_link.urdf")
    assert model.name == "two_link_planar"
    assert model.joint_names == ("joint1", "joint2")
    assert model.torque_limit == (50.0, 30.0) and model.velocity_limit == (4.0, 5.0)
    assert model.position_upper[1] == math.inf and model.position_lower[1] == -math.inf
    assert model.coriolis is None and model.home_pose() == (0.0, 0.0)
    fM, fh, fG = _functions(model)
    worst = np.zeros(3)
    for q, qd in _states(model, seed=7):
        M, C, G = two_link_closed_form(q, qd)
        worst = np.maximum(worst, [_rel(fM(q), M), _rel(fh(q, qd), C @ qd + G),
                                   _rel(fG(q), G)])
    print(f"two-link closed form: max relative error M {worst[0]:.2e}  h {worst[1]:.2e}  "
          f"G {worst[2]:.2e}")
    assert np.all(worst <= TOL_CLOSED_FORM), worst


def test_text_input_and_chain_selection():
    text = (DATA / "two_link.urdf").read_text()
    for source in (text, text.encode()):
        model = urdf.load(source, name="arm")
        assert model.source == "URDF text" and model.name == "arm"
    # root/tip and explicit joints give the same chain as the default
    assert urdf.load(text, root="world", tip="tool").joint_names == ("joint1", "joint2")
    assert urdf.load(text, tip="link2").joint_names == ("joint1", "joint2")
    one = urdf.load(text, joints=["joint1"])  # joint2 locked at 0: one rigid link
    assert one.n == 1
    q = np.array([0.3])
    M, _, G = two_link_closed_form([0.3, 0.0], [0.0, 0.0])
    fM, _, fG = _functions(one)
    assert abs(float(fM(q)) - M[0, 0]) < 1e-12 and abs(float(fG(q)) - G[0]) < 1e-12


# -- a prismatic gripper off the chain is locked, and its mass kept -------------------------

GRIPPER_ARM = """<?xml version="1.0"?>
<robot name="arm_with_gripper">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="2"/>
  </joint>
  <link name="a1">
    <inertial><origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/><mass value="3"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0.002" iyy="0.04" iyz="0.003" izz="0.02"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="a1"/><child link="a2"/>
    <origin xyz="0.05 0 0.2" rpy="1.2 0 0"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-2" upper="2" effort="30" velocity="2"/>
  </joint>
  <link name="a2">
    <inertial><origin xyz="0.2 0.01 0" rpy="0 0.4 0"/><mass value="2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="a2"/><child link="a3"/>
    <origin xyz="0.4 0 0" rpy="0 -0.5 0"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="3"/>
  </joint>
  <link name="a3">
    <inertial><origin xyz="0.1 0 0.02" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="a3"/><child link="hand"/><origin xyz="0.2 0 0" rpy="0 0 0.7"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0.03 0 0" rpy="0 0 0"/><mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="finger_joint" type="prismatic">
    <parent link="hand"/><child link="finger"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="100" velocity="0.2"/>
  </joint>
  <link name="finger">
    <inertial><origin xyz="0.02 0.05 0" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
</robot>
"""


def test_prismatic_gripper_off_the_chain_is_locked_with_its_mass():
    with pytest.raises(urdf.URDFError, match="finger_joint"):
        urdf.load(GRIPPER_ARM)  # default chain: all movable joints, finger included
    model = urdf.load(GRIPPER_ARM, joints=["j1", "j2", "j3"])
    assert model.joint_names == ("j1", "j2", "j3")
    assert urdf.load(GRIPPER_ARM, tip="hand").joint_names == ("j1", "j2", "j3")
    full = pin.buildModelFromXML(GRIPPER_ARM)
    locked = pin.buildReducedModel(full, [full.getJointId("finger_joint")],
                                   pin.neutral(full))
    assert locked.nv == 3
    errors = _max_errors(model, locked, seed=3)
    print(f"gripper arm: max relative error M {errors[0]:.2e}  h {errors[1]:.2e}  "
          f"G {errors[2]:.2e}")
    assert np.all(errors <= TOL_ORACLE), errors
    # ... and the finger's 0.5 kg is really in it: without the finger the model differs
    no_finger = GRIPPER_ARM.split('  <joint name="finger_joint"')[0] + "</robot>\n"
    q = np.array([0.4, -0.7, 1.1])
    g_with = np.array(_functions(model)[2](q)).ravel()
    g_without = np.array(_functions(urdf.load(no_finger))[2](q)).ravel()
    assert _rel(g_with, g_without) > 1e-2


# -- errors name what is wrong ------------------------------------------------------------

def _arm(extra_joints="", extra_links="", j2_type="revolute", j2_child="l2", j2_parent="l1",
         l2_inertial=True, l1_inertial=True):
    inertial = ('<inertial><origin xyz="0.1 0 0"/><mass value="1"/>'
                '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>'
                '</inertial>')
    return f"""<robot name="arm">
  <link name="base"/>
  <link name="l1">{inertial if l1_inertial else ""}</link>
  <link name="l2">{inertial if l2_inertial else ""}</link>
  {extra_links}
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="{j2_type}"><parent link="{j2_parent}"/><child link="{j2_child}"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  {extra_joints}
</robot>"""


BRANCHES = _arm(
    extra_links='<link name="left">{0}</link><link name="right">{0}</link>'.format(
        '<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" '
        'iyz="0" izz="0.01"/></inertial>'),
    extra_joints="""
  <joint name="left_j" type="revolute"><parent link="l2"/><child link="left"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="right_j" type="revolute"><parent link="l2"/><child link="right"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>""")


@pytest.mark.parametrize("text, kwargs, words", [
    (_arm(j2_type="prismatic"), {}, ["j2", "prismatic", "only revolute"]),
    (_arm(j2_type="floating"), {}, ["j2", "floating"]),
    (_arm(j2_type="planar"), {"joints": ["j1", "j2"]}, ["j2", "planar"]),
    (_arm(j2_type="gimbal"), {}, ["j2", "gimbal"]),
    (_arm(extra_joints='<joint name="j3" type="fixed"><parent link="l2"/>'
                       '<child link="l1"/></joint>'), {}, ["l1", "two parents", "j3"]),
    (_arm(j2_parent="l2", j2_child="l2"), {}, ["loop"]),
    (_arm(j2_child="ghost"), {}, ["j2", "ghost"]),
    (_arm(j2_parent="phantom"), {}, ["j2", "phantom"]),
    (_arm(), {"joints": ["j1", "nope"]}, ["nope", "not in the URDF"]),
    (_arm(), {"joints": ["j2", "j1"]}, ["root to tip", "j1", "j2"]),
    (_arm(), {"root": "nowhere", "tip": "l2"}, ["nowhere"]),
    (_arm(), {"tip": "nowhere"}, ["nowhere"]),
    (_arm(), {"root": "l2", "tip": "l1"}, ["l1", "not below", "l2"]),
    (_arm(extra_links='<link name="orphan"/>'), {}, ["several root", "orphan"]),
    (BRANCHES, {}, ["not one serial chain", "joints="]),
    (BRANCHES, {"joints": ["j1", "left_j", "right_j"]}, ["left_j", "right_j",
                                                       "not one serial chain"]),
    (_arm(l2_inertial=False), {}, ["singular", "j2"]),
    (_arm(l1_inertial=False, l2_inertial=False), {}, ["singular", "j1"]),
    (_arm().replace('<mass value="1"/>', '<mass value="-1"/>', 1), {}, ["l1", "mass"]),
    (_arm().replace('ixx="0.01"', 'ixx="-0.5"', 1), {}, ["l1", "positive semi-definite"]),
    (_arm().replace('effort="10"', 'effort="ten"', 1), {}, ["j1", "effort", "ten"]),
    (_arm()[:-20], {}, ["malformed URDF XML"]),
    ("<robt></robt>", {}, ["not a URDF", "robt"]),
    (_arm(), {"name": "Bad Name"}, ["Bad Name", "C identifier"]),
    (_arm(), {"home": (0.0, 4.0)}, ["home", "j2"]),
])
def test_errors_name_the_problem(text, kwargs, words):
    with pytest.raises(urdf.URDFError) as info:
        urdf.load(text, **kwargs)
    message = str(info.value)
    for word in words:
        assert word in message, (word, message)


def test_missing_file_and_bad_type():
    with pytest.raises(urdf.URDFError, match="no_such.urdf"):
        urdf.load(DATA / "no_such.urdf")
    with pytest.raises(urdf.URDFError, match="path or URDF XML text"):
        urdf.load(42)
    assert issubclass(urdf.URDFError, ValueError)
