"""The guarantee monitor (issues 27 and 28, docs/monitor.md): the C ``fop_monitor`` that
every loop feeds against the offline verdict from the full log, the window from the task's
start, saturation in the verdict, the labels, the measured state, a user's own loop."""
import numpy as np
import pytest

import foptsmc
from foptsmc import guarantee

LAWS = ("foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid")
T1, T2 = foptsmc.predefined_time_bound()
BLEND = 0.5


def _run(law, smooth, limit, **kw):
    robot = foptsmc.Robot.puma560()
    task = robot.default_trajectory()
    trajectory = task.smooth_start(task.evaluate(0.0)[0] - 0.2, BLEND) if smooth else task
    t0 = BLEND if smooth else 0.0
    return foptsmc.simulate(controller=law, trajectory=trajectory, torque_limit=limit,
                            t_final=t0 + T1 + T2 + 0.1, **kw)


@pytest.fixture(scope="module")
def runs():
    return {(law, smooth, limit): _run(law, smooth, limit)
            for law in LAWS for smooth in (False, True) for limit in (None, 60.0)}


@pytest.mark.parametrize("limit", (None, 60.0))
@pytest.mark.parametrize("smooth", (False, True))
@pytest.mark.parametrize("law", LAWS)
def test_c_monitor_equals_the_verdict_from_the_full_log(runs, law, smooth, limit):
    run = runs[law, smooth, limit]
    robot = foptsmc.Robot.puma560()
    offline = guarantee.from_log(run, robot, run.params)
    assert run.guarantee == offline  # every field: figures, flags, labels
    assert run.guarantee.t0 == (BLEND if smooth else 0.0) == run.task_start
    # The chunked loop's monitor accumulates to the same verdict.
    traj = robot.default_trajectory()
    if smooth:
        traj = traj.smooth_start(traj.evaluate(0.0)[0] - 0.2, BLEND)
    loop = foptsmc.Loop(controller=law, trajectory=traj, torque_limit=limit,
                        t_final=run.t[-1], log_every=1000)
    while not loop.done:
        loop.advance(9999)
    assert loop.guarantee == run.guarantee


def test_the_paper_scenario_holds_as_before(runs):
    g = runs["foptsmc", False, None].guarantee
    assert g.held and g.failed == () and g.reasons == 0 and g.message == "held"
    assert g.t0 == 0.0 and g.t_band == T1 + T2 and g.t_sigma == T2
    # A crossing, not a start on the surface: e(0) = 0.2 rad.
    assert not any(g.on_surface_from_t0) and all(0 < at < T2 for at in g.sigma_reached_at)
    assert g.abs_e_t0 == pytest.approx((0.2, 0.2, 0.2))
    assert all(s <= g.layer_tolerance * g.sigma_layer for s in g.max_abs_sigma_after)
    assert g.torque_limit is None and g.peak_command_over_limit is None


@pytest.mark.parametrize("law", LAWS)
def test_a_smooth_start_is_on_the_surface_from_t0_and_the_window_starts_there(runs, law):
    g = runs[law, True, None].guarantee
    assert g.held, g.lines()
    assert all(g.on_surface_from_t0) and g.sigma_reached_at == (BLEND,) * 3
    assert g.t_band == BLEND + T1 + T2 and g.t_sigma == BLEND + T2
    assert all(e < g.band for e in g.abs_e_t0)
    assert any("on the surface from t0" in line for line in g.lines())


@pytest.mark.parametrize("smooth", (False, True))
@pytest.mark.parametrize("law", LAWS)
def test_saturation_after_t0_is_not_held_and_counted(runs, law, smooth):
    """60 N m is below the shoulder's gravity load: the error still settles, and before
    the monitor counted saturation this run was "held"."""
    run = runs[law, smooth, 60.0]
    g = run.guarantee
    assert all(g.band_held), "the error settles all the same"
    assert not g.held and "saturated" in g.failed and "saturated" in g.joint_failed[1]
    steps = len(run.t)
    assert g.saturated_total == tuple(int(round(s * steps)) for s in run.saturation)
    after = run.t >= g.t0
    assert g.saturated_samples == tuple(
        int(v) for v in (np.abs(run.tau_command[after]) > 60.0).sum(axis=0))
    assert g.peak_command_over_limit[1] == pytest.approx(
        np.abs(run.tau_command[after, 1]).max() / 60.0)
    assert g.peak_command_over_limit[1] > 1.0
    assert g.message.startswith("not held: saturated (") and "joint2" in g.message


def test_the_c_message_is_the_python_message(runs):
    for run in runs.values():
        m = foptsmc.guarantee.Monitor(foptsmc.Controller(law=run.controller,
                                                         params=run.params))
        assert m.message() == "not held: too short"
    run = runs["foptsmc", True, 60.0]
    ctl = foptsmc.Controller(law="foptsmc", params=run.params)
    m = ctl.monitor(t0=BLEND, torque_limit=60.0)
    for k in range(len(run.t)):
        m.update(run.t[k], run.q[k], run.qd[k], run.q_des[k], run.qd_des[k], run.sigma[k],
                 run.tau_command[k], run.tau[k])
    assert m.guarantee() == run.guarantee  # a user's loop, fed the same samples
    assert m.message() == run.guarantee.message == "not held: saturated (joint2)"


def test_labels_and_diverged_after_a_smooth_start():
    """e(t0) = 0: a residual above the band is "band missed"; only one beyond
    DIVERGED_BANDS bands is "diverged"; sigma outside its tolerance after T2 "left layer"."""
    ctl = foptsmc.Controller()
    layer = guarantee.settings(ctl.params, ctl.robot, ctl.dt)[2]
    verdicts = {}
    for name, residual, sigma_after in (("small", 5 * guarantee.BAND, 0.0),
                                        ("large", 2 * guarantee.DIVERGED_BANDS
                                         * guarantee.BAND, 0.0),
                                        ("sigma", 0.0, 3 * layer)):
        m = guarantee.Monitor(ctl, t0=BLEND)
        for t in np.arange(0.0, BLEND + T1 + T2 + 0.2, 1e-3):
            e = residual if t >= BLEND + T1 + T2 else 0.0
            s = sigma_after if t >= BLEND + T2 else 0.0
            m.update(t, [e, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [s, 0, 0], [1, 1, 1])
        verdicts[name] = m.guarantee()
    assert verdicts["small"].failed == ("band missed",)
    assert verdicts["small"].joint_failed == (("band missed",), (), ())
    assert verdicts["large"].failed == ("band missed", "diverged")
    assert verdicts["sigma"].failed == ("left layer",)
    assert not verdicts["sigma"].sigma_stayed[0] and verdicts["sigma"].sigma_stayed[1]
    assert "left layer" in "\n".join(verdicts["sigma"].lines())


def test_the_monitor_sees_what_the_controller_measured():
    """With measurement noise the C monitor is fed the noisy state (what a real loop
    sees); the log, and so from_log, holds the plant's exact state."""
    run = _run("foptsmc", True, None, noise_std=(2e-5, 0.0), seed=3)
    offline = guarantee.from_log(run, foptsmc.Robot.puma560(), run.params)
    seen, exact = np.array(run.guarantee.max_abs_e_after), np.array(offline.max_abs_e_after)
    assert np.all(seen > 10 * exact) and np.all(seen < 10 * 2e-5)


def test_too_short_and_other_laws():
    run = foptsmc.simulate(t_final=0.5)
    assert not run.guarantee.held and run.guarantee.failed == ("too short",)
    assert run.guarantee.message == "not held: too short"
    with pytest.raises(ValueError, match="predefined"):
        foptsmc.Controller(law="computed_torque").monitor()


def test_a_controllers_monitor_takes_its_smooth_start():
    robot = foptsmc.Robot.puma560()
    task = robot.default_trajectory()
    ctl = foptsmc.Controller(trajectory=task.smooth_start(task.evaluate(0.0)[0] - 0.2, 0.3))
    m = ctl.monitor()
    assert m.guarantee().t0 == 0.3 and m.guarantee().t_band == 0.3 + T1 + T2


@pytest.mark.parametrize("law", LAWS)
def test_the_mujoco_loop_feeds_the_same_monitor(law):
    """The MuJoCo plant runs through the same loop core: its monitor equals the verdict from
    the full log too (UR5e with its own model, a smooth start, the arm's effort limits)."""
    pytest.importorskip("mujoco")
    path = foptsmc.robots.mjcf_path("ur5e")
    robot = foptsmc.Robot.from_mjcf(path)
    task = foptsmc.Trajectory.around(robot, amplitude=0.2)
    t1, t2 = foptsmc.predefined_time_bound(n=robot.n)
    run = foptsmc.simulate(controller=law, robot=robot,
                           plant=foptsmc.MujocoPlant(path, timestep=1e-4),
                           trajectory=task.smooth_start(task.evaluate(0.0)[0] - 0.2, 0.3),
                           torque_limit="robot", t_final=0.3 + t1 + t2 + 0.05)
    assert run.guarantee.t0 == 0.3
    assert run.guarantee == guarantee.from_log(run, robot, run.params)


def test_the_monitored_laws_are_the_ones_c_declares_a_bound_for():
    names = tuple(foptsmc.laws())
    assert tuple(n for n in names if guarantee.declares_bound(n)) == guarantee.MONITORED
    assert not guarantee.declares_bound("no_such_law")
