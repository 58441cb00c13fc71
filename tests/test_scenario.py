"""A real arm's scenario (issue: torque limits, boundary layers, disturbances and model
error, measurement noise, long runs): each option in C against the Python reference, each
changing what it should, defaults changing nothing, bad values refused."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import foptsmc
from foptsmc.loop_io import LoopIO, SplitMix64

PUMA_LIMIT = np.array(foptsmc.Robot.puma560().torque_limit)


def _total_variation(run, t0=3.0, joint=1):
    m = run.t >= t0
    return float(np.abs(np.diff(run.tau[m, joint])).sum() / (run.t[m][-1] - run.t[m][0]))


def _band(run, t0=3.0):
    return run.max_abs_error_after(t0)


def _c_vs_reference(t_final=0.05, **kw):
    """C and reference runs of the same options agree to the smooth-phase bounds of
    tests/test_c_vs_python.py (the error does not cross zero in 0.05 s)."""
    c = foptsmc.simulate(t_final=t_final, **kw)
    py = foptsmc.simulate(t_final=t_final, backend="python", **kw)
    assert np.array_equal(c.t, py.t)
    assert np.abs(c.q - py.q).max() < 1e-9
    assert np.abs(c.qd - py.qd).max() < 1e-7
    for a, b in ((c.tau, py.tau), (c.tau_command, py.tau_command)):
        assert np.abs(a - b).max() <= 1e-6 * np.abs(b).max()
    np.testing.assert_array_equal(c.saturation, py.saturation)
    return c, py


# --- defaults --------------------------------------------------------------------------
def test_defaults_are_the_paper_loop_bit_for_bit():
    a = foptsmc.simulate(t_final=1.0)
    b = foptsmc.simulate(t_final=1.0, torque_limit=np.inf, disturbance_scale=1.0,
                         noise_std=0.0, quantization=0.0, log_every=1,
                         params=foptsmc.FoPtSMCParams(boundary_layer=0.0, error_layer=0.0))
    for name in ("q", "qd", "tau", "sigma", "tau_command"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.tau, a.tau_command)
    assert a.seed is None and np.all(a.saturation == 0)


# --- torque limits ---------------------------------------------------------------------
def test_torque_limits_clip_the_applied_torque_and_report_saturation():
    run = foptsmc.simulate(t_final=2.0, torque_limit=PUMA_LIMIT)
    assert np.all(np.abs(run.tau) <= PUMA_LIMIT)
    assert np.abs(run.tau_command[:, 1]).max() > 5 * PUMA_LIMIT[1]
    over = np.abs(run.tau_command) > PUMA_LIMIT
    np.testing.assert_array_equal(run.tau[over], np.sign(run.tau_command[over])
                                  * np.broadcast_to(PUMA_LIMIT, run.tau.shape)[over])
    np.testing.assert_array_equal(run.saturation, over.mean(axis=0))
    assert np.all(run.saturation > 0)
    # practice.md: with clipping the paper's run still settles, later (0.444 s vs 0.381 s).
    free = foptsmc.simulate(t_final=2.0)
    from foptsmc.metrics import settling_time
    assert settling_time(run.t, run.e, 1e-3) > settling_time(free.t, free.e, 1e-3)


def test_torque_limits_c_vs_reference():
    _c_vs_reference(torque_limit=PUMA_LIMIT)


# --- boundary layers -------------------------------------------------------------------
def test_boundary_layers_cut_total_variation_by_orders_of_magnitude():
    paper = foptsmc.simulate(t_final=5.0)
    smooth = foptsmc.simulate(t_final=5.0, params=foptsmc.FoPtSMCParams(
        boundary_layer=1e-2, error_layer=1e-4))
    tv_paper, tv_smooth = _total_variation(paper), _total_variation(smooth)
    assert tv_smooth < 1e-3 * tv_paper, (tv_paper, tv_smooth)
    # ... at the price of a band instead of convergence to ~0: larger, but of the layer's order
    assert _band(paper) < _band(smooth) < 1e-3


def test_boundary_layer_alone_trades_band_for_variation():
    runs = [foptsmc.simulate(t_final=5.0, params=foptsmc.FoPtSMCParams(boundary_layer=phi))
            for phi in (1e-3, 1e-2, 1e-1)]
    tvs = [_total_variation(r) for r in runs]
    bands = [_band(r) for r in runs]
    assert tvs[0] > tvs[1] > tvs[2]
    assert bands[0] < bands[1] < bands[2]


@pytest.mark.parametrize("layers", [(1e-2, 0.0), (0.0, 1e-4), (1e-2, 1e-4)])
def test_boundary_layers_c_vs_reference(layers):
    _c_vs_reference(params=foptsmc.FoPtSMCParams(boundary_layer=layers[0],
                                                 error_layer=layers[1]))


def test_boundary_layer_parameters_are_checked():
    for bad in (-1e-3, float("nan"), float("inf")):
        with pytest.raises(foptsmc.InvalidInputError, match="boundary_layer"):
            foptsmc.FoPtSMCParams(boundary_layer=bad)
        with pytest.raises(foptsmc.InvalidInputError, match="error_layer"):
            foptsmc.FoPtSMCParams(error_layer=bad)


# --- disturbances and model error ------------------------------------------------------
def test_a_larger_disturbance_scale_gives_a_larger_error_band():
    bands = [_band(foptsmc.simulate(t_final=4.0, disturbance_scale=s)) for s in (0.0, 1.0, 20.0)]
    assert bands[2] > 100 * bands[1]
    # practice.md: at x20 the phi bound is violated and the error never settles to 1e-3
    assert bands[2] > 1e-3


def test_disturbance_scale_c_vs_reference():
    _c_vs_reference(disturbance_scale=5.0)


def test_user_disturbance_and_mass_scale_generated_into_the_plant():
    puma = foptsmc.Robot.puma560()
    heavy = puma.variant(mass_scale=1.3,
                         disturbance=lambda t, q, qd: ca.vertcat(30 * ca.sin(5 * t),
                                                                 -20 * qd[1], 10 + 0 * t))
    q = np.array([0.3, -0.4, 0.5])
    np.testing.assert_allclose(heavy.mass_matrix(q), 1.3 * puma.mass_matrix(q), rtol=1e-15)
    np.testing.assert_allclose(heavy.gravity(q), 1.3 * puma.gravity(q), rtol=1e-15)
    nominal = foptsmc.simulate(t_final=3.0)
    mismatched = foptsmc.simulate(t_final=3.0, plant=heavy)
    assert mismatched.plant == heavy.name and nominal.plant == "puma560"
    assert _band(mismatched, 2.5) > 10 * _band(nominal, 2.5)
    _c_vs_reference(plant=heavy)
    # the scale multiplies the user's disturbance too: 0 leaves only the heavier arm
    no_d = foptsmc.simulate(t_final=0.05, plant=heavy, disturbance_scale=0.0)
    with_d = foptsmc.simulate(t_final=0.05, plant=heavy)
    assert not np.array_equal(no_d.q, with_d.q)


def test_payload_matches_pinocchio():
    pin = pytest.importorskip("pinocchio")
    ur5 = foptsmc.Robot.ur5()
    mass, offset = 4.0, (0.02, -0.01, 0.12)
    loaded = ur5.variant(payload=(mass, offset))
    model = pin.buildModelFromUrdf(str(foptsmc.robots.path("ur5")))
    jid = model.getJointId(ur5.joint_names[-1])
    frame = model.frames[model.getFrameId(_last_link(ur5))]
    # the payload sits in the last link's frame: placement relative to the joint
    lever = frame.placement.act(np.array(offset))
    model.inertias[jid] = model.inertias[jid] + pin.Inertia(mass, lever, np.zeros((3, 3)))
    data = model.createData()
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, qd = rng.uniform(-2, 2, 6), rng.uniform(-1, 1, 6)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        np.testing.assert_allclose(loaded.mass_matrix(q), m, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(loaded.bias(q, qd), pin.rnea(model, data, q, qd,
                                                                np.zeros(6)), atol=1e-9)
    assert not np.allclose(loaded.gravity(ur5.home), ur5.gravity(ur5.home))


def _last_link(robot):
    import xml.etree.ElementTree as ET
    tree = ET.parse(str(foptsmc.robots.path(robot.name)))
    for j in tree.getroot().iter("joint"):
        if j.get("name") == robot.joint_names[-1]:
            return j.find("child").get("link")
    raise AssertionError("no last link")


def test_bad_variants_are_refused():
    puma = foptsmc.Robot.puma560()
    with pytest.raises(foptsmc.InvalidInputError, match="payload needs a URDF"):
        puma.variant(payload=(1.0, (0, 0, 0)))
    with pytest.raises(foptsmc.InvalidInputError, match="3 values"):
        puma.variant(disturbance=lambda t, q, qd: ca.vertcat(t, t))
    with pytest.raises(foptsmc.InvalidInputError, match="other symbols"):
        x = ca.SX.sym("x")
        puma.variant(disturbance=lambda t, q, qd: x * q)
    with pytest.raises(foptsmc.InvalidInputError, match="mass_scale"):
        puma.variant(mass_scale=0.0)
    with pytest.raises(foptsmc.InvalidInputError, match="joints"):
        foptsmc.simulate(t_final=0.01, plant=foptsmc.Robot.ur5())


# --- measurement noise and quantisation ------------------------------------------------
def test_noise_seeds_reproduce_bit_for_bit():
    kw = dict(t_final=0.5, noise_std=(1e-4, 1e-2))
    a = foptsmc.simulate(seed=5, **kw)
    b = foptsmc.simulate(seed=5, **kw)
    c = foptsmc.simulate(seed=6, **kw)
    assert a.seed == 5 and np.array_equal(a.tau, b.tau) and np.array_equal(a.q, b.q)
    assert not np.array_equal(a.tau, c.tau)
    drawn = foptsmc.simulate(**kw)  # no seed: one is drawn and recorded
    again = foptsmc.simulate(seed=drawn.seed, **kw)
    assert isinstance(drawn.seed, int) and np.array_equal(drawn.tau, again.tau)


def test_noise_and_quantisation_c_vs_reference():
    # The noise enters the measured state at 1e-4 rad / 1e-2 rad/s: any difference in the
    # generated normals would show up far above the agreement bounds.
    _c_vs_reference(noise_std=(1e-4, 1e-2), quantization=1e-5, seed=123,
                    torque_limit=PUMA_LIMIT)


def test_noise_widens_the_error_band():
    clean = foptsmc.simulate(t_final=4.0)
    noisy = foptsmc.simulate(t_final=4.0, noise_std=(1e-5, 1e-3), seed=1)
    coarse = foptsmc.simulate(t_final=4.0, quantization=1e-4)
    assert _band(noisy) > 10 * _band(clean)
    assert _band(coarse) > 10 * _band(clean)


def test_generator_is_splitmix64_box_muller():
    # splitmix64's published first outputs for seed 0 (Vigna's reference implementation)
    g = SplitMix64(0)
    assert [g.next() for _ in range(3)] == [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4,
                                            0x06C45D188009454F]
    z = SplitMix64(7).normals(20000)
    assert abs(z.mean()) < 0.03 and abs(z.std() - 1) < 0.03


@pytest.mark.parametrize("kwargs, match", [
    ({"torque_limit": [1.0, -2.0, 3.0]}, "torque_limit"),
    ({"torque_limit": [1.0, np.nan, 3.0]}, "torque_limit"),
    ({"torque_limit": [1.0, 2.0]}, "torque_limit"),
    ({"noise_std": -1e-3}, "noise_std"),
    ({"noise_std": (1e-3, np.inf)}, "noise_std"),
    ({"noise_std": "loud"}, "noise_std"),
    ({"quantization": -1.0}, "quantization"),
    ({"noise_std": 1e-3, "seed": -1}, "seed"),
    ({"noise_std": 1e-3, "seed": 2**64}, "seed"),
    ({"noise_std": 1e-3, "seed": 1.5}, "seed"),
    ({"log_every": 0}, "log_every"),
    ({"log_every": 2.0}, "log_every"),
    ({"disturbance_scale": np.nan}, "disturbance_scale"),
])
def test_bad_options_are_refused(kwargs, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        foptsmc.simulate(t_final=0.01, **kwargs)


# --- long runs -------------------------------------------------------------------------
def test_log_every_decimates_bit_for_bit():
    full = foptsmc.simulate(t_final=1.0, torque_limit=PUMA_LIMIT)
    dec = foptsmc.simulate(t_final=1.0, torque_limit=PUMA_LIMIT, log_every=9)
    for name in ("t", "q", "qd", "tau", "tau_command", "sigma"):
        assert np.array_equal(getattr(dec, name), getattr(full, name)[::9]), name
    np.testing.assert_array_equal(dec.saturation, full.saturation)
    py = foptsmc.simulate(t_final=0.02, backend="python", log_every=9)
    assert np.array_equal(py.t, full.t[:201:9])


def test_loop_in_chunks_equals_one_run():
    kw = dict(t_final=1.0, torque_limit=PUMA_LIMIT, noise_std=(1e-5, 1e-3), seed=3,
              log_every=4)
    whole = foptsmc.simulate(**kw)
    loop = foptsmc.Loop(**kw)
    chunks = []
    while not loop.done:
        chunks.append(loop.advance(1237))
    assert len(chunks) == 9 and loop.position == loop.length == 10001
    for name in ("t", "q", "tau", "tau_command"):
        assert np.array_equal(np.concatenate([getattr(c, name) for c in chunks]),
                              getattr(whole, name)), name
    t, q, qd = loop.state()
    assert t == pytest.approx(1.0) and np.array_equal(q, whole.q[-1])
    counts = sum(c.saturation * min(1237, 10001 - 1237 * i) for i, c in enumerate(chunks))
    np.testing.assert_allclose(counts / 10001, whole.saturation, rtol=1e-12)
    assert loop.advance(100).t.size == 0


def test_long_run_in_bounded_memory():
    """100 s at 10 kHz (10^6 samples) in 10 chunks, logging every 1000th sample: the logs
    hold 1001 samples, and the controller keeps tracking."""
    loop = foptsmc.Loop(t_final=100.0, log_every=1000, torque_limit=PUMA_LIMIT)
    tail = None
    while not loop.done:
        tail = loop.advance(100_000)
        assert tail.t.size <= 100
    assert loop.length == 1_000_001
    assert np.abs(tail.e).max() < 1e-4


def test_loop_io_options_are_validated_once():
    io = LoopIO.from_options(3, torque_limit=100.0, noise_std=(0.0, 1e-3), seed=1)
    np.testing.assert_array_equal(io.torque_limit, [100.0] * 3)
    assert io.noisy and io.seed == 1 and io.quantum_q is None
    assert LoopIO.from_options(3).seed is None


# --- refusals and behaviours found by a new-user probe ---------------------------------
def test_disturbance_scale_needs_uncertainty_terms_to_scale():
    with pytest.raises(foptsmc.InvalidInputError, match="no uncertainty terms"):
        foptsmc.simulate(robot="ur5", t_final=0.01, disturbance_scale=5.0)
    ur5 = foptsmc.Robot.ur5()
    shaken = ur5.variant(disturbance=lambda t, q, qd: 5 * ca.sin(3 * t) * ca.DM.ones(6))
    a = foptsmc.simulate(robot=ur5, plant=shaken, t_final=0.05)
    b = foptsmc.simulate(robot=ur5, plant=shaken, t_final=0.05, disturbance_scale=3.0)
    assert not np.array_equal(a.q, b.q)


def test_zero_dimensional_arrays_and_robot_limits_are_accepted():
    a = foptsmc.simulate(t_final=0.02, torque_limit=np.array(100.0), noise_std=np.array(1e-5),
                         seed=1, quantization=np.array(1e-6))
    assert a.options["torque_limit"] == [100.0] * 3
    b = foptsmc.simulate(t_final=0.02, torque_limit="robot")
    assert b.options["torque_limit"] == list(PUMA_LIMIT)
    with pytest.raises(foptsmc.InvalidInputError, match="'robot'"):
        foptsmc.simulate(t_final=0.02, torque_limit="max")


def test_a_pair_of_noise_stds_is_a_tuple_and_the_message_says_so():
    with pytest.raises(foptsmc.InvalidInputError, match="tuple"):
        foptsmc.simulate(t_final=0.01, noise_std=[1e-5, 1e-3])


def test_encoder_resolution_below_a_picoradian_is_refused_in_python_and_c():
    with pytest.raises(foptsmc.InvalidInputError, match="quantization"):
        foptsmc.simulate(t_final=0.01, quantization=1e-320)


def test_one_c_call_is_capped_and_points_to_loop(monkeypatch):
    with pytest.raises(foptsmc.InvalidInputError, match="foptsmc.Loop"):
        foptsmc.simulate(t_final=1e7, log_every=10**6)
    monkeypatch.setenv("FOPTSMC_MAX_RUN_STEPS", "100")
    with pytest.raises(foptsmc.InvalidInputError, match="cap of 100"):
        foptsmc.simulate(t_final=0.1)
    foptsmc.Loop(t_final=0.1).advance(10)  # chunks are not capped


def test_a_failed_loop_says_so_and_is_done():
    loop = foptsmc.Loop(t_final=0.01, noise_std=1e300, seed=1)
    with pytest.raises(foptsmc.FoptsmcError, match="non-finite"):
        loop.advance(10)
    assert loop.failed and loop.done
    with pytest.raises(foptsmc.FoptsmcError, match="failed earlier") as err:
        loop.advance(10)
    assert not isinstance(err.value, foptsmc.InvalidInputError)


def test_variant_inputs_are_checked():
    puma = foptsmc.Robot.puma560()
    for bad, match in ((dict(mass_scale="1.2"), "mass_scale"), (dict(mass_scale=True), "mass_scale"),
                       (dict(name=5), "name"), (dict(name="puma560"), "taken"),
                       (dict(name="ur5"), "taken"),
                       (dict(disturbance=lambda t, q, qd: "x"), "CasADi expression")):
        with pytest.raises(foptsmc.InvalidInputError, match=match):
            puma.variant(**bad)
    with pytest.raises(foptsmc.InvalidInputError, match="payload mass"):
        foptsmc.Robot.ur5().variant(payload=("5", (0, 0, 0)))
    # a row or a list is an n-vector too, and a PUMA variant keeps the paper's trajectory
    row = puma.variant(disturbance=lambda t, q, qd: ca.horzcat(ca.sin(t), 0, 0))
    listed = puma.variant(disturbance=lambda t, q, qd: [ca.sin(t), 0, 0])
    assert row.name == listed.name and row.default_trajectory().kind == "paper"
    foptsmc.simulate(t_final=0.01, plant=row)


def test_budget_refuses_boundary_layers():
    from foptsmc import budget
    with pytest.raises(foptsmc.InvalidInputError, match="boundary_layer"):
        budget.shortest_time_for_budget(params=foptsmc.FoPtSMCParams(boundary_layer=0.1))


def test_run_data_file_holds_the_scenario(tmp_path):
    import json
    from foptsmc import cli
    assert cli.main(["run", "--t-final", "0.05", "--torque-limit", "robot", "--noise-std",
                     "1e-5", "1e-3", "--out", str(tmp_path)]) == 0
    data = np.load(next(tmp_path.glob("*.npz")))
    scenario = json.loads(str(data["scenario"]))
    assert isinstance(scenario["seed"], int) and scenario["torque_limit"] == list(PUMA_LIMIT)
    assert data["tau_command"].shape == data["tau"].shape and data["saturation"].shape == (3,)
    rerun = foptsmc.simulate(t_final=0.05, torque_limit="robot", noise_std=(1e-5, 1e-3),
                             seed=scenario["seed"])
    assert np.array_equal(rerun.tau, data["tau"])
