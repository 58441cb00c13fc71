"""FoPtSMC with time-delay estimation (issue 20): laws foptsmc_tde and foptsmc_tde_hybrid,
the applied-torque hook, and the target runs on MuJoCo plants with dry friction and a
payload the controller does not know."""
import math

import numpy as np
import pytest

import foptsmc
from foptsmc import Controller, Robot, Trajectory, laws, mbar
from foptsmc.errors import InvalidInputError

TDE = ("foptsmc_tde", "foptsmc_tde_hybrid")


def test_listed_with_their_tables():
    table = laws()
    for name in TDE:
        assert name in table
    rows = {r.name: r for r in foptsmc.Law.builtin("foptsmc_tde").table(Robot.puma560())}
    assert rows["m_bar"].size == 3 and rows["m_bar"].default == 0.0
    assert {"tau_max", "v_max", "v_horizon", "accel_filter", "alpha"} <= set(rows)
    hybrid = {r.name for r in foptsmc.Law.builtin("foptsmc_tde_hybrid").table(Robot.puma560())}
    assert "m_bar" not in hybrid and "accel_filter" in hybrid


@pytest.mark.parametrize("law", TDE)
def test_tracks_the_paper_scenario_on_its_own_plant(law):
    """PUMA 560, Table 1 gains, the paper's plant (with its v_u + v_d, unknown to TDE):
    within the predefined time like the paper's law."""
    run = foptsmc.simulate(controller=law, t_final=4.0)
    t1, t2 = foptsmc.predefined_time_bound()
    assert run.max_abs_error_after(t1 + t2) < 1e-4


def test_m_bar_zero_means_the_scaled_home_inertia():
    """m_bar = 0 (default) is m_bar_scale diag(M(home)): the same run as giving it."""
    robot = Robot.puma560()
    d = np.diag(robot.mass_matrix(robot.home))
    a = foptsmc.simulate(controller="foptsmc_tde", t_final=0.2, params={"m_bar_scale": 0.5})
    b = foptsmc.simulate(controller="foptsmc_tde", t_final=0.2,
                         params={"m_bar": list(0.5 * d)})
    np.testing.assert_allclose(a.tau, b.tau, rtol=1e-12, atol=1e-9)


def test_applied_torque_enters_the_estimate():
    """With a torque limit that clips, the law's state holds the applied torque (the loop
    tells it), and the C loop agrees with the Python reference, which does the same."""
    kw = dict(controller="foptsmc_tde", t_final=0.05, torque_limit=[40.0, 60.0, 20.0])
    c = foptsmc.simulate(**kw)
    assert np.any(c.saturation > 0)
    py = foptsmc.simulate(backend="python", **kw)
    np.testing.assert_allclose(c.tau_command, py.tau_command, rtol=1e-9, atol=1e-7)
    # The C controller alone: after a step whose command the caller clips and reports,
    # the first n state values are the reported torque.
    ctl = Controller(law="foptsmc_tde")
    q_des, qd_des, qdd_des = Trajectory.paper().evaluate(0.0)
    tau = ctl.step(0.0, q_des - 0.2, np.zeros(3), q_des, qd_des, qdd_des)
    assert np.array_equal(ctl.state[:3], tau)
    clipped = np.clip(tau, -1.0, 1.0)
    ctl.set_applied_torque(clipped)
    assert np.array_equal(ctl.state[:3], clipped)
    with pytest.raises(InvalidInputError, match="NaN or Inf"):
        ctl.set_applied_torque([0.0, math.nan, 0.0])
    assert np.array_equal(ctl.state[:3], clipped)
    # Other laws ignore it.
    paper = Controller()
    paper.step(0.0, q_des - 0.2, np.zeros(3), q_des, qd_des, qdd_des)
    paper.set_applied_torque(clipped)
    assert paper.state.size == 0


# --- On physics the project did not write: MuJoCo's Menagerie arms, with 1 N m of dry
# friction on every joint and a 1 kg payload on the last link, both unknown to the
# controller.  FoPtSMC + TDE and the paper's law use the project's URDF of the arm (no joint
# terms; for the UR5e, the UR5's rigid bodies); the hybrid keeps a model, the MJCF's own
# (rigid bodies, armature, damping: not the friction, not the payload).  Each starts with a
# smooth start (1 s) from 0.2 rad off the task's start.

ARMS = {  # MJCF, effort limits (N m), payload position in the last link, task amplitude
    "panda": ("panda", [87.0] * 4 + [12.0] * 3, (0.0, 0.0, 0.107), 0.3),
    "ur5": ("ur5e", [150.0] * 3 + [28.0] * 3, (0.0, 0.1, 0.0), 0.2),
}
BLEND = 1.0


@pytest.fixture(scope="module")
def mujoco_runs(tmp_path_factory):
    pytest.importorskip("mujoco")
    from foptsmc.mujoco_variant import write_variant

    out = {}
    for arm, (mjcf, limit, payload_pos, amplitude) in ARMS.items():
        path = foptsmc.robots.mjcf_path(mjcf)
        urdf = Robot.builtin(arm)
        own = Robot.from_mjcf(path)
        folder = tmp_path_factory.mktemp(arm)
        plants = {}
        for model in (urdf, own):  # the same plant file, its joints named as the model's
            plants[model.joint_names] = foptsmc.MujocoPlant(write_variant(
                path, folder, frictionloss=1.0, payload=1.0, payload_pos=payload_pos,
                joint_names=model.joint_names), timestep=1e-4)
        home = np.array(urdf.home)
        # M_bar by the tool, on the controller's own model, over the task's box.
        rep = mbar.admissible_mbar(urdf, box=(home - 0.5, home + 0.5), samples=300)
        t1, t2 = foptsmc.predefined_time_bound(n=urdf.n)
        t_check = BLEND + t1 + t2
        for law, model, params in (("foptsmc", urdf, None),
                                   ("foptsmc_tde", urdf, {"m_bar": list(rep.m_bar)}),
                                   ("foptsmc_tde_hybrid", own, None),
                                   # TDE's default M_bar (per joint, from the model at create)
                                   ("default foptsmc_tde", urdf, None),
                                   ("default foptsmc_tde", own, None)):
            task = Trajectory.around(model, amplitude=amplitude)
            q0 = task.evaluate(0.0)[0] - 0.2
            run = foptsmc.simulate(controller=law.split()[-1], params=params, robot=model,
                                   plant=plants[model.joint_names],
                                   trajectory=task.smooth_start(q0, BLEND),
                                   t_final=t_check + 0.2, torque_limit=limit)
            out[arm, law if law != "default foptsmc_tde" else (law, model is own)] = \
                (run, t_check, limit)
    return out


@pytest.mark.parametrize("arm", ARMS)
@pytest.mark.parametrize("law", TDE)
def test_tde_settles_on_mujoco_with_unknown_friction_and_payload(mujoco_runs, arm, law):
    run, t_check, limit = mujoco_runs[arm, law]
    assert run.max_abs_error_after(t_check) < 1e-4
    assert np.all(np.abs(run.tau_command) <= np.array(limit)), \
        "with a smooth start the command stays within the effort limits"


@pytest.mark.parametrize("arm", ARMS)
def test_the_paper_law_misses_the_same_runs_and_the_monitor_says_so(mujoco_runs, arm):
    run, t_check, _ = mujoco_runs[arm, "foptsmc"]
    assert run.max_abs_error_after(t_check) > 1e-3
    assert run.guarantee is not None and not run.guarantee.held


@pytest.mark.parametrize("arm", ARMS)
@pytest.mark.parametrize("law", TDE)
def test_the_monitor_reports_the_tde_runs_as_held(mujoco_runs, arm, law):
    """The TDE laws share the paper's surface and reaching law: the monitor reports them
    (issue 20) and, on the runs that meet the target, says held."""
    run, _, _ = mujoco_runs[arm, law]
    assert run.guarantee is not None and run.guarantee_reason is None
    assert run.guarantee.held and all(run.guarantee.band_held)


@pytest.mark.parametrize("arm", ARMS)
@pytest.mark.parametrize("own", [False, True], ids=["urdf", "mjcf"])
def test_tde_with_its_default_m_bar_settles_on_mujoco(mujoco_runs, arm, own):
    """No M_bar given: the per-joint default of foptsmc.mbar.default_mbar (issue 27, item
    4), computed at create from the controller's model (the URDF, or the MJCF's own model,
    on which the first default 0.25 diag(M(home)) misses the Panda by 0.2 rad:
    docs/unknown-dynamics.md), settles within the limits and the run reports it."""
    run, t_check, limit = mujoco_runs[arm, ("default foptsmc_tde", own)]
    assert run.max_abs_error_after(t_check) < 1e-4
    assert np.all(np.abs(run.tau_command) <= np.array(limit))
    assert run.guarantee.held
    used = run.options["m_bar"]
    assert used["contraction"] < 1 and len(used["k"]) == len(limit)
