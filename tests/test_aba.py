"""Forward dynamics of URDF arms by the articulated-body algorithm (symbolic/aba.py, issue 23):
Pinocchio's aba as the oracle, the model's own M^-1 (tau - h), joint terms, the two plant
forms, and the closed loop against the plant that forms M and solves."""
from __future__ import annotations

import dataclasses
import pathlib
import sys
import types

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

import foptsmc
from foptsmc import reference, robots
from foptsmc.simulate import prepare
from foptsmc.symbolic import aba, functions, puma560, urdf, variants

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from test_urdf import AWKWARD  # noqa: E402  (a non-unit, an oblique axis, fixed branches)

DATA = pathlib.Path(__file__).resolve().parent / "data"
#: Relative error bound of the issue: ABA and the references differ by rounding only.
TOL = 1e-12
N_STATES = 40

CASES = {"ur5": lambda: str(robots.path("ur5")), "panda": lambda: str(robots.path("panda")),
         "two_link": lambda: str(DATA / "two_link.urdf"), "awkward": lambda: AWKWARD}


def _pin_model(case):
    source = CASES[case]()
    return pin.buildModelFromXML(source) if case == "awkward" else pin.buildModelFromUrdf(source)


def _rel(a, b):
    a, b = np.asarray(a, float).ravel(), np.asarray(b, float).ravel()
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def _states(model, seed):
    rng = np.random.default_rng(seed)
    lo = np.maximum(np.array(model.position_lower), -np.pi)
    hi = np.minimum(np.array(model.position_upper), np.pi)
    for _ in range(N_STATES):
        yield (rng.uniform(lo, hi), rng.uniform(-3.0, 3.0, model.n),
               rng.uniform(-60.0, 60.0, model.n))


def _fd(model):
    q, qd, tau = (ca.SX.sym(s, model.n) for s in ("q", "qd", "tau"))
    return ca.Function("fd", [q, qd, tau], [model.forward_dynamics(q, qd, tau)])


def _solve(model):
    q, qd, tau = (ca.SX.sym(s, model.n) for s in ("q", "qd", "tau"))
    mh = ca.Function("mh", [q, qd], [model.mass(q), model.bias(q, qd)])

    def solve(qv, qdv, tv, armature=0.0, extra=0.0):
        m, h = (np.asarray(x) for x in mh(qv, qdv))
        return np.linalg.solve(m + np.diag(np.broadcast_to(armature, len(qv))),
                               tv + extra - h.ravel())
    return solve


@pytest.mark.parametrize("case", sorted(CASES))
def test_forward_dynamics_against_pinocchio_aba(case):
    loaded = urdf.load(CASES[case]())
    # Pinocchio's aba has no joint damping or friction (the file's <dynamics> terms): the
    # rigid arm against it, the loaded model (with them) against its own M and h
    model = loaded.rigid if loaded.rigid is not None else loaded
    pmodel = _pin_model(case)
    data = pmodel.createData()
    fd, solve = _fd(model), _solve(model)
    fd_loaded, solve_loaded = _fd(loaded), _solve(loaded)
    worst = np.zeros(2)
    for q, qd, tau in _states(model, seed=len(case)):
        ref = pin.aba(pmodel, data, pin.integrate(pmodel, pin.neutral(pmodel), q), qd, tau)
        got = fd(q, qd, tau)
        worst = np.maximum(worst, [_rel(got, ref), max(
            _rel(got, solve(q, qd, tau)),
            _rel(fd_loaded(q, qd, tau), solve_loaded(q, qd, tau)))])
    print(f"{case}: ABA vs pinocchio.aba {worst[0]:.2e}, vs M^-1 (tau - h) {worst[1]:.2e}")
    assert np.all(worst <= TOL), worst


def test_joint_terms_enter_as_documented():
    """armature adds to M's diagonal (as Pinocchio's Model.armature), a joint torque to tau:
    the few lines that take the joint terms of "Real arms" once RobotModel has them."""
    loaded = urdf.load(CASES["panda"]())
    model = loaded.rigid if loaded.rigid is not None else loaded  # without the file's terms
    captured = {}
    real = aba.forward_dynamics

    def spy(kin_dyn, gravity, *args, **kwargs):
        captured["kd"], captured["g"] = kin_dyn, gravity
        return real(kin_dyn, gravity, *args, **kwargs)

    try:
        aba.forward_dynamics = spy
        urdf.load(CASES["panda"]())
    finally:
        aba.forward_dynamics = real
    n = model.n
    armature = np.linspace(0.1, 0.4, n)
    damping = np.linspace(0.5, 2.0, n)
    q, qd, tau = (ca.SX.sym(s, n) for s in ("q", "qd", "tau"))
    fd = ca.Function("fd", [q, qd, tau], [aba.forward_dynamics(
        captured["kd"], captured["g"], q, qd, tau, armature=armature,
        joint_torque=-ca.DM(damping) * qd)])
    pmodel = _pin_model("panda")
    pmodel.armature = armature
    data = pmodel.createData()
    solve = _solve(model)
    worst = np.zeros(2)
    for qv, qdv, tv in _states(model, seed=3):
        got = fd(qv, qdv, tv)
        worst = np.maximum(worst, [
            _rel(got, solve(qv, qdv, tv, armature, -damping * qdv)),
            _rel(got, pin.aba(pmodel, data, qv, qdv, tv - damping * qdv))])
    assert np.all(worst <= TOL), worst
    # and without them it is the plain arm again (the terms do enter)
    plain = _fd(model)
    assert _rel(fd(qv, qdv, tv), plain(qv, qdv, tv)) > 1e-3


def test_plant_forms():
    """URDF arms generate qdd (no solve in C); the PUMA keeps (M, force), whose
    reproduction must not change."""
    ur5 = urdf.load(CASES["ur5"]())
    fns = functions.robot_functions(ur5, "t_")
    assert fns["plant"].n_out() == 1 and fns["plant"].name_out() == ["qdd"]
    assert fns["plant"].sparsity_out(0).is_dense() and fns["plant"].size1_out(0) == ur5.n
    puma = functions.puma560_functions()["plant"]
    assert puma.name_out() == ["M", "force"]
    assert puma560.model().forward_dynamics is None


@pytest.mark.parametrize("mass_scale,disturbed", [(1.0, True), (1.3, False), (0.8, True)])
def test_forward_plant_keeps_the_uncertainty_terms_and_the_scale(mass_scale, disturbed):
    """qdd = ABA with tau + s d equals M^-1 (tau + s d - h) of the (M, force) form, for plant
    variants (a disturbance d, scaled inertia) and disturbance scales s."""
    base = urdf.load(CASES["ur5"]())
    dist = (lambda t, q, qd: ca.vertcat(*[3.0 * ca.sin(2 * t + k) + qd[k] for k in
                                          range(base.n)])) if disturbed else None
    model = variants.plant_variant(base, "var", disturbance=dist, mass_scale=mass_scale)
    new = functions.robot_functions(model, "n_")["plant"]
    old = functions.robot_functions(dataclasses.replace(model, forward_dynamics=None),
                                    "o_")["plant"]
    assert new.n_out() == 1 and old.n_out() == 2
    rng = np.random.default_rng(11)
    worst = 0.0
    for q, qd, tau in _states(base, seed=5):
        for scale in (0.0, 1.0, 2.5):
            t = rng.uniform(0, 5)
            m, force = old(t, q, qd, tau, [scale])
            worst = max(worst, _rel(new(t, q, qd, tau, [scale]),
                                    np.linalg.solve(np.asarray(m), np.asarray(force).ravel())))
    assert worst <= TOL, worst


def test_c_plant_acceleration_is_the_forward_dynamics():
    """The C plant of a URDF arm evaluates the generated qdd (fop_plant_acceleration) and
    agrees with the solve of M qdd = tau - h."""
    robot = foptsmc.Robot.ur5()
    solve = _solve(robot.model)
    from foptsmc._ffi import ffi, lib
    out = ffi.new("fop_plant **")
    assert lib.fop_plant_create_for(robot._ptr, out) == 0
    plant = ffi.gc(out[0], lib.fop_plant_destroy)
    qdd = np.zeros(robot.n)
    for q, qd, tau in _states(urdf.load(CASES["ur5"]()), seed=9):
        q, qd, tau = (np.ascontiguousarray(v) for v in (q, qd, tau))
        status = lib.fop_plant_acceleration(
            plant, ffi.cast("double *", q.ctypes.data), ffi.cast("double *", qd.ctypes.data),
            ffi.cast("double *", tau.ctypes.data), ffi.cast("double *", qdd.ctypes.data))
        assert status == 0
        assert _rel(qdd, solve(q, qd, tau)) <= TOL


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_closed_loop_against_todays_plant(name):
    """The C loop with the forward-dynamics plant against the Python reference whose plant
    forms M and solves (today's plant, (M, force)), by the argument of test_c_vs_python.py:
    the same decisions and rounding-level agreement until the error first crosses zero."""
    from test_c_vs_python import _end_of_smooth_phase, _first_decision_divergence

    robot = foptsmc.Robot.builtin(name)
    model = robot.model
    old = types.SimpleNamespace(functions=functions.robot_functions(
        dataclasses.replace(model, forward_dynamics=None), f"old_{name}_"))
    assert old.functions["plant"].n_out() == 2
    t_final = 0.4
    c = foptsmc.simulate(robot=robot, t_final=t_final)
    sc = prepare(1e-4, t_final, None, None, 1, robot, None)
    py = reference.simulate("foptsmc", foptsmc.FoPtSMCParams(), sc.dt, sc.steps, sc.q0, sc.qd0,
                            robot=robot, trajectory=sc.trajectory.reference_evaluator(),
                            io=sc.io, plant_robot=old)
    k = _end_of_smooth_phase(c, types.SimpleNamespace(**py))
    assert c.t[k - 1] > 0.05
    assert _first_decision_divergence(c, types.SimpleNamespace(**py)) >= k
    s = slice(0, k)
    np.testing.assert_allclose(c.q[s], py["q"][s], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c.qd[s], py["qd"][s], rtol=0, atol=1e-7)
    np.testing.assert_allclose(c.tau[s], py["tau"][s], rtol=1e-6, atol=1e-6)


def test_side_by_side_benchmark_builds_and_prints(monkeypatch):
    """Smoke run of the benchmark's C++ program (bindings/foptsmc/pinocchio_bench) without
    Pinocchio (whose build takes minutes): it builds against the package's libfoptsmc, times
    the UR5's generated parts on the same states and says which plant form it met; and
    foptsmc bench's section skips in one line without Pinocchio."""
    from foptsmc import bench_pinocchio

    exe = bench_pinocchio.build(None)  # cached beside the robot packages
    r = bench_pinocchio.run_robot(exe, None, "ur5", states=64)
    assert r["robot"] == "ur5" and r["n"] == 6 and r["plant_form"] == "qdd"
    parts = r["median_ns"]
    assert set(parts) == {"generated_inverse_dynamics", "generated_mass_bias",
                          "generated_plant_eval", "generated_plant_step"}
    assert all(v > 0 for v in parts.values()) and r["ratios"] == {}
    monkeypatch.setattr(bench_pinocchio, "pinocchio_prefix",
                        lambda: (None, "Pinocchio is not installed"))
    skipped = bench_pinocchio.run(progress=False)
    assert skipped == {"skipped": "Pinocchio is not installed"}
    assert bench_pinocchio.to_markdown(skipped) == [
        "Pinocchio side by side: skipped (Pinocchio is not installed)."]


@pytest.mark.parametrize("mass_scale", [1.0, 1.7])
def test_forward_dynamics_with_the_models_joint_terms(mass_scale):
    """A model with armature, damping and friction (symbolic.robot.with_joint_terms) and a
    plant variant of it with scaled inertia: its generated forward dynamics is
    (M + diag(a))^-1 (tau - h - d qd - f tanh(qd / v_s)) of its own M and h."""
    from foptsmc.symbolic.robot import with_joint_terms

    base = urdf.load(CASES["panda"]())
    n = base.n
    model = with_joint_terms(base, armature=np.linspace(0.1, 0.3, n),
                             damping=np.linspace(0.5, 1.5, n), friction=0.8)
    if mass_scale != 1.0:
        model = variants.plant_variant(model, "scaled", mass_scale=mass_scale)
    assert model.forward_dynamics is not None and model.has_joint_terms()
    fd, solve = _fd(model), _solve(model)
    worst = max(_rel(fd(q, qd, tau), solve(q, qd, tau)) for q, qd, tau in _states(base, 13))
    assert worst <= TOL, worst
    rigid = _fd(base)
    q, qd, tau = next(_states(base, 14))
    assert _rel(fd(q, qd, tau), rigid(q, qd, tau)) > 1e-3  # the terms do enter
