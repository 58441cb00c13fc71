"""MuJoCo as the plant (issue 19, items 3 and 6): the closed loop in C, this project's
controller -> qfrc_applied -> mj_step, against the Menagerie Panda and UR5e."""
from __future__ import annotations

import pathlib

import numpy as np
import pytest

import foptsmc

mujoco = pytest.importorskip("mujoco")

ARMS = {name: foptsmc.robots.mjcf_path(name) for name in ("panda", "ur5e")}
DATA = ARMS["panda"].parent
DT = 1e-4


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_mjcf_model_meets_the_bound_on_mujoco_and_the_rigid_one_does_not(arm):
    """The MJCF's own model (joint terms included) settles on MuJoCo to |e| < 1e-4 rad
    after T1 + T2; the same rigid bodies without armature and damping (what a URDF without
    joint terms gives) stay far outside that band."""
    path = ARMS[arm]
    plant = foptsmc.MujocoPlant(path, timestep=DT)
    t1, t2 = foptsmc.predefined_time_bound()
    t_final = t1 + t2 + 0.3
    run = foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(path), plant=plant, t_final=t_final)
    info = run.options["mujoco"]
    assert info["timestep"] == DT and info["steps_per_sample"] == 1
    assert info["integrator"] == plant.integrator
    assert run.plant == f"mujoco:{path.name}"
    assert run.max_abs_error_after(t1 + t2) < 1e-4
    rigid = foptsmc.Robot.from_mjcf(path, armature=0.0, damping=0.0, name=f"{arm}_rigid")
    bad = foptsmc.simulate(robot=rigid, plant=plant, t_final=t_final)
    assert bad.max_abs_error_after(t1 + t2) > 1e-3


def test_c_loop_equals_mujocos_python_loop():
    """The C loop against the same loop written in Python (Controller.step, qfrc_applied,
    mujoco.mj_step): the same C controller and the same MuJoCo, so the same samples, bit
    for bit, over a short run."""
    path = ARMS["panda"]
    robot = foptsmc.Robot.from_mjcf(path)
    run = foptsmc.simulate(robot=robot, plant=foptsmc.MujocoPlant(path, timestep=DT),
                           t_final=0.05)
    trajectory = robot.default_trajectory()
    ctl = foptsmc.Controller(dt=DT, robot=robot, trajectory=trajectory)
    m = mujoco.MjModel.from_xml_path(str(path))
    m.opt.timestep = DT
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = run.q[0], run.qd[0]
    mujoco.mj_forward(m, d)
    for k in range(len(run.t)):
        np.testing.assert_array_equal(d.qpos, run.q[k])
        np.testing.assert_array_equal(d.qvel, run.qd[k])
        tau = ctl.step(k * DT, d.qpos.copy(), d.qvel.copy())
        np.testing.assert_array_equal(tau, run.tau[k])
        d.qfrc_applied[:] = tau
        mujoco.mj_step(m, d)


def test_loop_options_and_chunks_on_mujoco():
    """Torque limits, decimated logs and chunks (foptsmc.Loop) on the MuJoCo plant: the
    chunked, decimated run is the full run's samples, bit for bit; limits clip."""
    path = ARMS["ur5e"]
    robot = foptsmc.Robot.from_mjcf(path)
    plant = foptsmc.MujocoPlant(path, timestep=DT)
    kw = dict(robot=robot, plant=plant, t_final=0.2, torque_limit="robot")
    full = foptsmc.simulate(**kw)
    assert np.all(np.abs(full.tau) <= np.array(robot.torque_limit))
    assert full.saturation.max() > 0  # the start transient saturates
    loop = foptsmc.Loop(log_every=10, **kw)
    parts = [loop.advance(700), loop.advance(10_000)]
    assert loop.done and parts[0].options["mujoco"]["file"] == str(path)
    q = np.concatenate([p.q for p in parts])
    np.testing.assert_array_equal(q, full.q[::10])
    noisy = foptsmc.simulate(noise_std=1e-4, seed=3, **kw)
    again = foptsmc.simulate(noise_std=1e-4, seed=3, **kw)
    np.testing.assert_array_equal(noisy.q, again.q)
    assert not np.array_equal(noisy.q, full.q)


def test_joint_names_and_order_are_checked(tmp_path):
    panda = foptsmc.Robot.panda()  # panda_joint1..7: not the Menagerie file's joint1..7
    plant = foptsmc.MujocoPlant(ARMS["panda"], timestep=DT)
    with pytest.raises(foptsmc.InvalidInputError,
                       match="joint 0 'panda_joint1' is not in the MuJoCo model"):
        foptsmc.simulate(robot=panda, plant=plant, t_final=0.01)
    text = ARMS["ur5e"].read_text()
    swapped = text.replace('name="wrist_1_joint"', 'name="tmp"').replace(
        'name="wrist_2_joint"', 'name="wrist_1_joint"').replace('name="tmp"',
                                                                'name="wrist_2_joint"')
    (tmp_path / "ur5e.xml").write_text(swapped)
    with pytest.raises(foptsmc.InvalidInputError, match="joint order differs"):
        foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(ARMS["ur5e"]),
                         plant=foptsmc.MujocoPlant(tmp_path / "ur5e.xml", timestep=DT),
                         t_final=0.01)
    with pytest.raises(foptsmc.InvalidInputError, match="has 7 joints .*has 6"):
        foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(ARMS["ur5e"]), plant=plant,
                         t_final=0.01)
    with pytest.raises(foptsmc.InvalidInputError, match="not a whole number of the MuJoCo"):
        foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(ARMS["panda"]),
                         plant=foptsmc.MujocoPlant(ARMS["panda"]), t_final=0.01)
    with pytest.raises(foptsmc.InvalidInputError, match="does not exist"):
        foptsmc.MujocoPlant(tmp_path / "missing.xml")
    with pytest.raises(foptsmc.InvalidInputError, match="C only"):
        foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(ARMS["panda"]), plant=plant,
                         t_final=0.01, backend="python")


def test_monitor_reports_the_guarantee_on_mujoco():
    """The monitor: the MJCF's own model on MuJoCo held; the same rigid bodies without joint
    terms (the URDF situation) not held, named per joint; the offline lumped uncertainty
    shows why (above rho on the distal joints) and sizes phi1."""
    from foptsmc import guarantee
    path = ARMS["panda"]
    plant = foptsmc.MujocoPlant(path, timestep=DT)
    t1, t2 = foptsmc.predefined_time_bound()
    own = foptsmc.simulate(robot=foptsmc.Robot.from_mjcf(path), plant=plant,
                           t_final=t1 + t2 + 0.2)
    assert own.guarantee.held and all(own.guarantee.band_held)
    assert max(own.guarantee.sigma_reached_at) < t2
    rigid = foptsmc.Robot.from_mjcf(path, armature=0.0, damping=0.0, name="panda_rigid")
    bad = foptsmc.simulate(robot=rigid, plant=plant, t_final=t1 + t2 + 0.2)
    g = bad.guarantee
    assert not g.held and not g.band_held[6]
    assert any("band missed" in line for line in g.lines())
    np.testing.assert_allclose(g.max_abs_e_after, [
        np.abs(bad.e[bad.t >= g.t_band, i]).max() for i in range(7)], rtol=0, atol=0)
    u_bad = guarantee.realised_uncertainty(bad, rigid)
    u_own = guarantee.realised_uncertainty(own, foptsmc.Robot.from_mjcf(path))
    assert u_bad["fraction_above"][6] > 0.5 and u_own["fraction_above"].max() == 0.0
    assert u_bad["phi1_needed"] > 10 * foptsmc.FoPtSMCParams().phi1


def test_chunked_monitor_equals_the_single_run():
    path = ARMS["ur5e"]
    kw = dict(robot=foptsmc.Robot.from_mjcf(path),
              plant=foptsmc.MujocoPlant(path, timestep=DT), t_final=3.0)
    whole = foptsmc.simulate(**kw).guarantee
    loop = foptsmc.Loop(log_every=50, **kw)
    while not loop.done:
        loop.advance(4000)
    assert loop.guarantee == whole


def test_reproduce_engine_section(tmp_path):
    """foptsmc reproduce's independent-engine section: a row per arm x model x plant; on
    MuJoCo the model without joint terms is not held, the MJCF's own is."""
    from foptsmc import real_arms
    files = real_arms.write(tmp_path)
    text = (tmp_path / "real_arms.md").read_text()
    assert [f.name for f in files] == ["real_arms.md", "real_arms.json"]
    rows = [line for line in text.splitlines() if line.startswith("| Panda")]
    assert len(rows) == 4
    assert "MuJoCo | never" in rows[1] and "NOT held (joint5, joint6, joint7)" in rows[1]
    assert "MuJoCo | 0.37" in rows[3] and rows[3].endswith("| held |")
