"""Arm files as downloaded (issue 27): MuJoCo Menagerie's arms (dynamics-only copies in
foptsmc/robots/zoo/) read by the model as MuJoCo reads them, taken by the plant without
edits, and the laws' results on a subset that has servo actuators, gravcomp, a gripper and
a light wrist, at 10 kHz and 1 kHz."""
import pathlib

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("casadi")

import foptsmc  # noqa: E402
from foptsmc import zoo  # noqa: E402
from foptsmc.mujoco_plant import plant_model  # noqa: E402
from foptsmc.symbolic import mjcf_file  # noqa: E402

pytestmark = pytest.mark.xdist_group("zoo")

ARMS = zoo.arms()
GRAVCOMP_XML = """
<mujoco model="gc">
  <option timestep="1e-4"/>
  <worldbody>
    <body name="l1" gravcomp="0.5">
      <joint name="j1" axis="0 0 1" damping="0.1" armature="0.01"/>
      <inertial pos="0.1 0 0.05" mass="2" diaginertia="0.01 0.02 0.03"/>
      <body name="l2" pos="0.3 0 0" gravcomp="1" quat="0.9 0.1 0.3 0">
        <joint name="j2" axis="0 1 0"/>
        <inertial pos="0.15 0 0" mass="1" diaginertia="0.005 0.006 0.007"/>
        <body name="l3" pos="0.3 0 0" gravcomp="0.25">
          <joint name="j3" axis="0 0.6 0.8"/>
          <inertial pos="0.1 0.02 0" quat="1 0.2 0 0.1" mass="0.5"
                    diaginertia="0.001 0.002 0.003"/>
          <body name="finger" pos="0.1 0 0">
            <joint name="slide" type="slide" axis="1 0 0"/>
            <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="m1" joint="j1" gear="10" ctrlrange="-2 2" ctrllimited="true"/>
    <position name="p2" joint="j2" kp="100" forcerange="-30 30"/>
    <general name="g3" joint="j3" gainprm="50" biastype="affine" biasprm="0 -50 -5"
             forcerange="-20 20" gear="2"/>
    <position name="grip" joint="slide" kp="10"/>
  </actuator>
  <keyframe><key name="home" qpos="0.1 0.2 0.3 0" ctrl="0 0.2 0.3 0"/></keyframe>
</mujoco>
"""


def _full_mass(m, d):
    """M of MuJoCo (mj_fullM's arguments changed in MuJoCo 4: the range is tested)."""
    full = np.zeros((m.nv, m.nv))
    try:
        mujoco.mj_fullM(m, d, full)
    except TypeError:
        mujoco.mj_fullM(m, full, d.qM)
    return full


@pytest.fixture(scope="module")
def gc_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("gc") / "gc.xml"
    path.write_text(GRAVCOMP_XML)
    return path


def test_the_zoo_has_every_fixed_base_arm_with_its_licence():
    folders = {p.parent for p in ARMS.values()}
    assert len(ARMS) >= 12, sorted(ARMS)
    for folder in folders:  # the upstream text, or a note naming the licence (README)
        note = folder / "LICENSE-NOTE.md"
        assert (folder / "LICENSE").is_file() or (
            note.is_file() and "SPDX-License-Identifier: " in note.read_text()), folder.name
    for name, path in ARMS.items():
        head = path.read_text()[:600]
        assert "Dynamics-only copy of mujoco_menagerie/" in head, name


@pytest.mark.parametrize("name", sorted(ARMS))
def test_every_zoo_arm_is_read_or_refused_with_the_fix(name):
    """Model and plant read each file as downloaded: the arm's chain, the fingers welded,
    the servos named; or a refusal naming the element and what to do."""
    path = ARMS[name]
    try:
        m, arm = mjcf_file.read_arm(path)
    except mjcf_file.MJCFError as exc:
        assert any(w in str(exc) for w in ("remove", "choose", "give", "set", "fix")), exc
        return
    assert len(arm.chain) >= 2
    # every actuator on the chain is a motor or a servo, every other one is removed
    assert len(arm.actuators) + len(arm.dropped_actuators) == m.nu
    model, arm2, acts, ctrl = plant_model(path)
    assert model.njnt == model.nv == len(arm.chain)
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt)]
    assert tuple(names) == arm.chain
    for i, a in enumerate(acts):  # only motors remain, each on its joint
        if a >= 0:
            assert model.actuator_trnid[a][0] == i and ctrl[i] != 0
    assert model.nu == sum(a >= 0 for a in acts)
    assert model.nkey == 0


def test_effort_limits_come_from_actuators_and_joints(gc_file):
    _, arm = mjcf_file.read_arm(gc_file)
    # motor: ctrlrange 2 x gear 10; servo: forcerange 30 x gear 1; general: 20 x gear 2
    assert arm.limits == (20.0, 30.0, 40.0)
    assert arm.limit_source == ("actuator m1 ctrlrange x gain x gear",
                                "actuator p2 forcerange x gear",
                                "actuator g3 forcerange x gear")
    text = GRAVCOMP_XML.replace('<joint name="j2" axis="0 1 0"/>',
                                '<joint name="j2" axis="0 1 0" actuatorfrcrange="-12 15"/>')
    _, arm = mjcf_file.read_arm(text)
    assert arm.limits[1] == 12.0 and arm.limit_source[1] == "joint j2 actuatorfrcrange"
    assert arm.welded == ("slide",) and arm.dropped_actuators == ("grip",)
    assert arm.servos_off == ("p2", "g3") and [a.name for a in arm.actuators
                                               if a.kind == "motor"] == ["m1"]
    gen3 = foptsmc.Robot.from_mjcf(ARMS["gen3"])
    assert gen3.torque_limit == (105.0,) * 4 + (52.0,) * 3
    assert all("forcerange" in s for s in gen3.torque_limit_source)


def test_gravcomp_is_modelled_as_mujoco_applies_it(gc_file):
    """M, h (with gravcomp as MuJoCo's qfrc_gravcomp), the inverse and the forward dynamics
    against MuJoCo at random states, to 1e-10."""
    robot = foptsmc.Robot.from_mjcf(gc_file, friction=0.0)
    m = mujoco.MjModel.from_xml_path(str(gc_file))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    model = robot.model
    import casadi as ca
    q_s, qd_s, a_s = (ca.SX.sym(k, 3) for k in ("q", "qd", "a"))
    f_id = ca.Function("id", [q_s, qd_s, a_s], [model.inverse_dynamics(q_s, qd_s, a_s)])
    f_fd = ca.Function("fd", [q_s, qd_s, a_s], [model.forward_dynamics(q_s, qd_s, a_s)])
    for _ in range(20):
        q, qd, tau = rng.uniform(-1.5, 1.5, 3), rng.uniform(-2, 2, 3), rng.uniform(-5, 5, 3)
        d.qpos[:] = [*q, 0.0]
        d.qvel[:] = [*qd, 0.0]
        d.qfrc_applied[:] = [*tau, 0.0]
        d.ctrl[:] = 0.0
        mujoco.mj_forward(m, d)
        full = _full_mass(m, d)
        damping = np.array([0.1 * qd[0], 0.0, 0.0])
        h_mj = d.qfrc_bias[:3] - d.qfrc_gravcomp[:3] + damping
        assert np.abs(d.qfrc_gravcomp[:3]).max() > 0.1  # gravcomp acts here
        assert np.abs(robot.mass_matrix(q) - full[:3, :3]).max() < 1e-10
        assert np.abs(robot.bias(q, qd) - h_mj).max() < 1e-10
        acc = rng.uniform(-3, 3, 3)
        assert np.abs(np.array(f_id(q, qd, acc)).ravel()
                      - (full[:3, :3] @ acc + h_mj)).max() < 1e-10
        # MuJoCo's qacc with the slide welded: solve its own equations on the chain
        qacc = np.linalg.solve(full[:3, :3], tau - h_mj)
        assert np.abs(np.array(f_fd(q, qd, tau)).ravel() - qacc).max() < 1e-9


def test_plant_switches_servos_off_and_drives_motors(gc_file):
    """The file's position servos at ctrl = 0 would pull the arm to 0: the plant's model has
    none, the motor is driven with ctrl = tau / gear, and the finger is welded."""
    model, arm, acts, ctrl = plant_model(gc_file)
    assert model.nu == 1 and acts == [0, -1, -1] and ctrl == [0.1, 0.0, 0.0]
    robot = foptsmc.Robot.from_mjcf(gc_file, friction=0.0)
    q = np.array([0.4, -0.3, 0.5])
    g = robot.bias(q, np.zeros(3))  # gravity with gravcomp, plus zero damping at rest
    d = mujoco.MjData(model)
    d.qpos[:] = q
    d.ctrl[0] = g[0] * ctrl[0]
    d.qfrc_applied[1:] = g[1:]
    for _ in range(1000):  # 0.1 s holding the pose with the model's own gravity torque
        mujoco.mj_step(model, d)
    assert np.abs(d.qpos - q).max() < 1e-6
    raw = mujoco.MjModel.from_xml_path(str(gc_file))  # the file with its servos
    d = mujoco.MjData(raw)
    d.qpos[:3] = q
    d.qfrc_applied[:3] = g
    d.ctrl[0] = g[0] * ctrl[0]
    for _ in range(1000):
        mujoco.mj_step(raw, d)
    assert np.abs(d.qpos[:3] - q).max() > 1e-3  # the servos pull it away


def test_friction_term_is_stable_for_light_joints_and_checked_at_create():
    """symbolic.robot "Stability of the friction term": v_s per joint so that dt f / (m v_s)
    <= 1 for dt <= 1 ms; a user's v_s that breaks it is refused at create."""
    from foptsmc import friction
    robot = foptsmc.Robot.from_mjcf(ARMS["xarm7_nohand"])
    for dt in (1e-4, 1e-3):
        r = friction.ratios(robot, dt)
        assert r is not None and max(r) <= 1.0 + 1e-12
    foptsmc.Controller(robot=robot, dt=1e-3, law="foptsmc_tde_hybrid")
    old = foptsmc.Robot.from_mjcf(ARMS["xarm7_nohand"], friction_velocity=0.01)
    with pytest.raises(foptsmc.InvalidInputError, match="joint.*unstable at dt.*friction_velocity"):
        foptsmc.Controller(robot=old, dt=1e-4, law="foptsmc_tde_hybrid")
    with pytest.raises(foptsmc.InvalidInputError, match="friction_velocity"):
        foptsmc.Robot.from_mjcf(ARMS["xarm7_nohand"], friction_velocity=-1.0)


def test_refusals_name_the_element_and_the_remedy(tmp_path):
    cases = {
        'stiffness="5"': ("spring", '<joint name="j2" axis="0 1 0" stiffness="5"/>'),
        'ref': ("reference angle", '<joint name="j2" axis="0 1 0" ref="0.1"/>'),
        'nan': ("not a finite number", '<joint name="j2" axis="0 1 0" damping="nan"/>'),
        'agc': ("actuatorgravcomp", '<joint name="j2" axis="0 1 0" actuatorgravcomp="true"/>'),
    }
    for key, (words, joint) in cases.items():
        text = GRAVCOMP_XML.replace('<joint name="j2" axis="0 1 0"/>', joint)
        with pytest.raises(mjcf_file.MJCFError, match=words):
            mjcf_file.read_arm(text)
    coupled = GRAVCOMP_XML.replace("</actuator>", "</actuator><equality><joint joint1=\"j1\" "
                                   "joint2=\"j2\"/></equality>")
    with pytest.raises(mjcf_file.MJCFError, match="equality constraint.*remove"):
        mjcf_file.read_arm(coupled)
    bad_step = GRAVCOMP_XML.replace('timestep="1e-4"', 'timestep="-1e-4"')
    with pytest.raises(foptsmc.InvalidInputError):
        foptsmc.Robot.from_mjcf(bad_step)


def test_a_spatial_tendon_is_refused_only_when_it_spans_the_arms_links(tmp_path):
    """Inside one rigid link once the fingers are welded (a gripper's): constant length,
    removed with the fingers in the plant; across links moved by different chain joints:
    refused, naming it."""
    inside = GRAVCOMP_XML.replace(
        '<body name="finger" pos="0.1 0 0">',
        '<body name="finger" pos="0.1 0 0"><site name="a"/><site name="b" pos="0.01 0 0"/>'
    ).replace("</actuator>", '</actuator><tendon><spatial name="tin"><site site="a"/>'
              '<site site="b"/></spatial></tendon>')
    _, arm = mjcf_file.read_arm(inside)
    assert arm.welded == ("slide",)
    path = tmp_path / "inside.xml"
    path.write_text(inside)
    model, *_ = plant_model(path)
    assert model.ntendon == 0 and model.njnt == 3
    across = inside.replace('<joint name="j1" axis="0 0 1" damping="0.1" armature="0.01"/>',
                            '<joint name="j1" axis="0 0 1" damping="0.1" armature="0.01"/>'
                            '<site name="c"/>').replace('<site site="b"/></spatial>',
                                                        '<site site="b"/><site site="c"/>'
                                                        '</spatial>')
    with pytest.raises(mjcf_file.MJCFError, match="tendon 'tin' couples chain joints"):
        mjcf_file.read_arm(across)


def test_variant_adds_friction_and_puts_the_payload_on_the_chain(tmp_path):
    from foptsmc.mujoco_variant import write_variant
    path = ARMS["vx300s"]
    out = write_variant(path, tmp_path, frictionloss=1.0, payload=1.0)
    raw, var = (mujoco.MjModel.from_xml_path(str(p)) for p in (path, out))
    assert np.allclose(var.dof_frictionloss, raw.dof_frictionloss + 1.0)
    b = mujoco.mj_name2id(var, mujoco.mjtObj.mjOBJ_BODY, "foptsmc_payload")
    parent = var.body_parentid[b]
    hinges = [j for j in range(var.njnt) if var.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    assert parent == var.jnt_bodyid[hinges[-1]]  # the wrist, not a finger


#: The CI subset: servo actuators (all three), gravcomp and a gripper (piper, vx300s has a
#: gripper too), a light wrist (xarm7: joint 7's inertia 1.4e-4 kg m^2).
SUBSET = ("xarm7_nohand", "piper", "gen3")


@pytest.fixture(scope="module")
def subset_rows():
    return zoo.table(SUBSET, laws=("foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid"))["rows"]


@pytest.mark.slow
@pytest.mark.parametrize("rate", (10000, 1000))
@pytest.mark.parametrize("arm", SUBSET)
def test_zoo_subset_unknown_dynamics_law_holds(subset_rows, arm, rate):
    """The target: TDE or the hybrid holds |e| < 1e-4 rad after 1 s + T1 + T2, monitor held,
    command within the file's limits, files as downloaded, defaults for every parameter."""
    best = zoo.best_tde(subset_rows, arm, rate)
    assert best is not None
    assert best["max_abs_e_after"] < zoo.TARGET, best
    assert best["held"] is True, best
    # within the file's limits over the task (the smooth start's first samples are clamped
    # by the loop; the monitor counts them and judges from t0)
    assert best["peak_command_over_limit_task"] <= 1.0 + 1e-9, best
    assert best["saturated_after_t0"] == 0, best


@pytest.mark.slow
def test_zoo_subset_never_a_false_held(subset_rows):
    """No run is called held with |e| > 1e-3 rad after T1 + T2 (the paper's law misses on
    every one of these arms), nor with its command over the limits in the task."""
    assert any(r["law"] == "foptsmc" for r in subset_rows)
    for r in subset_rows:
        if r["held"]:
            assert r["max_abs_e_after"] is not None and r["max_abs_e_after"] <= 1e-3, r
            assert r["peak_command_over_limit_task"] is None or \
                r["peak_command_over_limit_task"] <= 1.0 + 1e-9, r
            assert r["saturated_after_t0"] == 0, r
        if r["peak_command_over_limit_task"] is not None and \
                r["peak_command_over_limit_task"] > 1.0 + 1e-9:
            assert not r["held"] and "saturated" in r["failed"], r
