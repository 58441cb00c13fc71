"""Bad input gets a clear error naming what was wrong; nothing crashes or goes on silently."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc


@pytest.mark.parametrize("field,value,match", [
    ("a1", 0.0, "a1"), ("a2", -1.0, "a2"), ("a3", 0.0, "a3"), ("b1", -3.0, "b1"),
    ("b2", 0.0, "b2"), ("eta", 0.0, "eta"), ("eta", 1.0, "eta"), ("mu", 1.5, "mu"),
    ("alpha", 0.0, "alpha"), ("alpha", 1.0, "alpha"), ("phi1", -0.1, "phi1"),
    ("phi3", -1.0, "phi3"), ("e_min", -1e-9, "e_min"), ("a1", float("nan"), "a1"),
    ("b1", float("inf"), "b1"), ("eta", "0.3", "eta"), ("mu", None, "mu"),
])
def test_invalid_params(field, value, match):
    with pytest.raises(ValueError, match=match):
        foptsmc.FoPtSMCParams(**{field: value})


def test_params_are_validated_by_the_c_library_message():
    with pytest.raises(foptsmc.InvalidInputError, match=r"eta = 1\.2 must lie in \(0, 1\)"):
        foptsmc.FoPtSMCParams(eta=1.2)


@pytest.mark.parametrize("dt", [0.0, -1e-4, float("nan"), float("inf"), "x"])
def test_invalid_dt(dt):
    with pytest.raises(ValueError, match="dt"):
        foptsmc.Controller(dt=dt)
    with pytest.raises(ValueError, match="dt"):
        foptsmc.simulate(t_final=0.01, dt=dt)


def test_controller_bad_states():
    ctl = foptsmc.Controller()
    good = dict(q=[0.1, 0.2, 0.3], qd=[0, 0, 0])
    with pytest.raises(ValueError, match="q contains NaN or Inf"):
        ctl.step(0.0, [np.nan, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="qd contains NaN or Inf"):
        ctl.step(0.0, good["q"], [0, np.inf, 0])
    with pytest.raises(ValueError, match="qdd_des contains NaN or Inf"):
        ctl.step(0.0, good["q"], good["qd"], [0, 0, 0], [0, 0, 0], [0, -np.inf, 0])
    with pytest.raises(ValueError, match=r"q must have shape \(3,\)"):
        ctl.step(0.0, [0.1, 0.2], good["qd"])
    with pytest.raises(ValueError, match=r"qd must have shape \(3,\)"):
        ctl.step(0.0, good["q"], np.zeros((3, 1)))
    with pytest.raises(ValueError, match="t = nan"):
        ctl.step(float("nan"), good["q"], good["qd"])
    # None of the rejected calls advanced the controller: it equals a fresh one.
    fresh = foptsmc.Controller()
    np.testing.assert_array_equal(ctl.step(0.0, **good), fresh.step(0.0, **good))


def test_simulate_bad_arguments():
    with pytest.raises(ValueError, match="backend"):
        foptsmc.simulate(backend="matlab", t_final=0.01)
    with pytest.raises(ValueError, match="controller"):
        foptsmc.simulate(controller="pid", t_final=0.01)
    with pytest.raises(ValueError, match="q0"):
        foptsmc.simulate(t_final=0.01, q0=(0, np.nan, 0))
    with pytest.raises(ValueError, match="qd0"):
        foptsmc.simulate(t_final=0.01, qd0=(0, 0))
    with pytest.raises(ValueError, match="t_final"):
        foptsmc.simulate(t_final=-1.0)
    with pytest.raises(ValueError, match="substeps"):
        foptsmc.simulate(t_final=0.01, substeps=0)
    # A dict of parameters is accepted (issue 18); a parameter object of another law, or a
    # name the law does not have, is not.
    with pytest.raises(ValueError, match="params"):
        foptsmc.simulate(t_final=0.01, params=foptsmc.BaselineParams())
    with pytest.raises(ValueError, match="no parameter 'a9'"):
        foptsmc.simulate(t_final=0.01, params={"a9": 1})


def test_divergent_run_reports_numeric_error():
    """An initial state the arm cannot follow ends in a clear error, not in NaNs."""
    with pytest.raises(foptsmc.FoptsmcError) as info:
        foptsmc.simulate(t_final=1.0, qd0=(1e150, 0, 0))
    assert "not finite" in str(info.value)


# --- Issue "Hardening" (Python part): each reproducer is a regression test. ---------------

GOOD = dict(q=[0.1, 0.2, 0.3], qd=[0.0, 0.0, 0.0])
DESIRED = dict(q_des=[0.0, 0.0, 0.0], qd_des=[0.0, 0.0, 0.0], qdd_des=[0.0, 0.0, 0.0])


def _same_as_fresh(ctl):
    """The controller's state equals a fresh one's: its next torque is bit for bit a fresh
    controller's."""
    np.testing.assert_array_equal(ctl.step(0.0, **GOOD), foptsmc.Controller().step(0.0, **GOOD))


@pytest.mark.parametrize("q,qd,match", [
    (["-0.2"] * 3, [0.0, 0.0, 0.0], "q must be .*strings"),
    ([0.0, 0.0, 0.0], np.array(["1970-01-02"] * 3, dtype="M8[D]"), "qd must be .*datetimes"),
    (np.array([0.1 + 1e-3j, 0.0, 0.0]), [0.0, 0.0, 0.0], "q must be .*complex"),
    ([0.1 + 0j, 0.0, 0.0], [0.0, 0.0, 0.0], "q must be .*complex"),
    (np.ones((3, 1)), [0.0, 0.0, 0.0], r"q must have shape \(3,\), got shape \(3, 1\)"),
    ([True, 0.0, 0.0], [0.0, 0.0, 0.0], "q must be .*boolean"),
    ([10**400, 0, 0], [0, 0, 0], "q = .*too large for a float64"),
    ([0, 0, 0], [0, -10**5000, 0], "qd = .*too large for a float64"),
    (np.array([0, 0, 0], dtype=object), [0, 0, 0], "q must be .*objects"),
])
def test_controller_step_refuses_coercion(q, qd, match):
    ctl = foptsmc.Controller()
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        ctl.step(0.0, q, qd)
    _same_as_fresh(ctl)


@pytest.mark.parametrize("t", ["garbage", "0.5", True, None, 1j, float("inf"), float("nan"),
                               10**400, [0.0]])
def test_controller_step_checks_t_even_with_all_desired_values(t):
    ctl = foptsmc.Controller()
    with pytest.raises(foptsmc.InvalidInputError, match="t "):
        ctl.step(t, **GOOD, **DESIRED)
    _same_as_fresh(ctl)


def test_controller_step_accepts_numpy_and_int_t():
    ctl = foptsmc.Controller()
    a = ctl.step(np.float64(0.0), **GOOD)
    b = foptsmc.Controller().step(0, **GOOD)
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("dt", [True, False, "1e-4", b"1", 1j, None, [1e-4], 10**400])
def test_dt_must_be_a_real_number(dt):
    with pytest.raises(foptsmc.InvalidInputError, match="dt"):
        foptsmc.Controller(dt=dt)
    with pytest.raises(foptsmc.InvalidInputError, match="dt"):
        foptsmc.FractionalDerivative(0.5, dt)
    with pytest.raises(foptsmc.InvalidInputError, match="dt"):
        foptsmc.simulate(t_final=1e-3, dt=dt)


@pytest.mark.parametrize("option", [{"tolerance": 1e-8}, {"horizon": 10.0}])
def test_gl_refuses_soe_options(option):
    (name,) = option
    with pytest.raises(foptsmc.InvalidInputError, match=f"{name} is an option of method 'soe'"):
        foptsmc.FractionalDerivative(0.5, 1e-4, method="gl", **option)
    with pytest.raises(foptsmc.InvalidInputError, match=name):
        foptsmc.Controller(fractional={"method": "gl", **option})
    with pytest.raises(foptsmc.InvalidInputError, match=name):
        foptsmc.simulate(t_final=1e-3, fractional={"method": "gl", **option})
    foptsmc.FractionalDerivative(0.5, 1e-4, method="soe", **option)  # accepted for SOE


@pytest.mark.parametrize("fractional,match", [
    ({"meth": "gl"}, "unknown option"), ("gl", "must be a dict"), ({"method": 1}, "method"),
    ({"method": "gl", "memory": 10.5}, "memory"), ({"horizon": "10"}, "horizon"),
    ({"method": "gl", "memory": 10**400}, "memory"),
])
def test_fractional_option_dict_is_checked(fractional, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        foptsmc.Controller(fractional=fractional)


@pytest.mark.parametrize("kwargs,match", [
    (dict(order="0.5", dt=1e-4), "order"), (dict(order=True, dt=1e-4), "order"),
    (dict(order=0.5, dt=1e-4, channels=2.0), "channels"),
])
def test_fractional_create_refuses_coercion(kwargs, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        foptsmc.FractionalDerivative(**kwargs)


@pytest.mark.parametrize("x", ["1.0", 1j, True, [True, False], np.ones((2, 1)), [[1.0, 2.0]],
                               [10**400, 0], None])
def test_fractional_step_refuses_coercion_and_commits_nothing(x):
    d, twin = (foptsmc.FractionalDerivative(0.5, 1e-4, channels=2) for _ in range(2))
    d.step([1.0, 2.0]), twin.step([1.0, 2.0])
    with pytest.raises(foptsmc.InvalidInputError, match="x"):
        d.step(x)
    assert d.samples == twin.samples
    np.testing.assert_array_equal(d.step([0.5, 0.25]), twin.step([0.5, 0.25]))


@pytest.mark.parametrize("x", [np.array(["1", "2"]), np.ones(4) * 1j, [[True], [False]],
                               np.array(["1970-01-02"], dtype="M8[D]")])
def test_fractional_run_refuses_coercion(x):
    with pytest.raises(foptsmc.InvalidInputError, match="x"):
        foptsmc.FractionalDerivative(0.5, 1e-4).run(x)


def test_fractional_scalar_still_accepted_for_one_channel():
    d = foptsmc.FractionalDerivative(0.5, 1e-4)
    assert d.step(1.0).shape == (1,)
    assert d.step(np.float32(1.0)).shape == (1,)
    assert d.step([1.0]).shape == (1,)


def test_gl_history_too_large_is_invalid_input():
    with pytest.raises(foptsmc.InvalidInputError, match="MiB"):
        foptsmc.FractionalDerivative(0.5, 1e-4, channels=64, method="gl", memory=10**7)
    with pytest.raises(foptsmc.InvalidInputError, match="MiB"):
        foptsmc.Controller(fractional={"method": "gl", "memory": 10**7})


def test_past_horizon_property():
    d = foptsmc.FractionalDerivative(0.5, 1e-3, horizon=0.01)
    assert d.past_horizon is False
    assert foptsmc.FractionalDerivative(0.5, 1e-3, method="gl").past_horizon is False
    d.run(np.ones(100))
    if hasattr(foptsmc._ffi.lib, "fop_frac_past_horizon"):
        assert d.past_horizon is True


@pytest.mark.parametrize("field,value,match", [
    ("a1", 10**400, "a1 = .*too large"), ("b2", -10**400, "b2"), ("mu", True, "mu"),
    ("eta", 0.3 + 0j, "eta"), ("alpha", np.array(0.5), "alpha"), ("phi1", [0.1], "phi1"),
    ("a2", b"1", "a2"),
])
def test_params_fields_are_real_numbers(field, value, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        foptsmc.FoPtSMCParams(**{field: value})


@pytest.mark.parametrize("field,value", [("k1", 10**400), ("g1", "3"), ("alpha", False)])
def test_baseline_params_fields_are_real_numbers(field, value):
    with pytest.raises(foptsmc.InvalidInputError, match=field):
        foptsmc.BaselineParams(**{field: value})


def test_params_accept_numpy_scalars_and_ints():
    p = foptsmc.FoPtSMCParams(a1=np.float32(2.0), a2=3, b1=np.int64(4))
    assert (p.a1, p.a2, p.b1) == (2.0, 3.0, 4.0) and type(p.a2) is float


@pytest.mark.parametrize("T1,T2", [(5e-324, 1.0), (1.0, 5e-324), (10**400, 1.0), (1e-320, 1.0),
                                   ("1", 1.0), (True, 1.0), (1.0, float("nan"))])
def test_gains_for_settling_time_extremes(T1, T2):
    with pytest.raises(foptsmc.InvalidInputError, match="T1|T2"):
        foptsmc.gains_for_settling_time(T1, T2)


def test_gains_for_settling_time_other_arguments():
    with pytest.raises(foptsmc.InvalidInputError, match="a1 is set by"):
        foptsmc.gains_for_settling_time(1.0, 0.5, a1=3.0)
    with pytest.raises(foptsmc.InvalidInputError, match="unknown parameter"):
        foptsmc.gains_for_settling_time(1.0, 0.5, zeta=3.0)
    with pytest.raises(foptsmc.InvalidInputError, match="n = "):
        foptsmc.gains_for_settling_time(1.0, 0.5, n=2**40)
    with pytest.raises(foptsmc.InvalidInputError, match="n = "):
        foptsmc.predefined_time_bound(n=10**30)
    p = foptsmc.gains_for_settling_time(np.float64(1.0), 0.5, a3=2.0)
    assert p.a3 == 2.0


def test_step_with_huge_int_is_invalid_input_not_overflow():
    ctl = foptsmc.Controller()
    with pytest.raises(foptsmc.InvalidInputError, match="q = .*too large"):
        ctl.step(0, [10**400, 0, 0], [0, 0, 0])
    _same_as_fresh(ctl)


@pytest.mark.parametrize("substeps", [2**31, 2**31 - 1, 10001, 10**400, 2.0, True])
def test_simulate_substeps_limit(substeps):
    from foptsmc._ffi import lib
    with pytest.raises(foptsmc.InvalidInputError, match="substeps"):
        foptsmc.simulate(t_final=1e-4, substeps=substeps)
    assert foptsmc.simulate(t_final=1e-4, substeps=lib.FOP_MAX_SUBSTEPS).tau.shape == (2, 3)


def test_simulate_refuses_a_log_larger_than_the_cap(monkeypatch):
    with pytest.raises(foptsmc.InvalidInputError, match=r"TiB of memory.*FOPTSMC_MAX_LOG_BYTES"):
        foptsmc.simulate(t_final=1e8)
    with pytest.raises(foptsmc.InvalidInputError, match="TiB of memory"):
        foptsmc.simulate(t_final=1e8, backend="python")
    monkeypatch.setenv("FOPTSMC_MAX_LOG_BYTES", "10000")
    with pytest.raises(foptsmc.InvalidInputError, match="KiB of memory"):
        foptsmc.simulate(t_final=0.1)
    assert foptsmc.simulate(t_final=1e-3).t.shape == (11,)  # 11 x 22 x 8 bytes < 10000
    monkeypatch.setenv("FOPTSMC_MAX_LOG_BYTES", "lots")
    with pytest.raises(foptsmc.InvalidInputError, match="FOPTSMC_MAX_LOG_BYTES"):
        foptsmc.simulate(t_final=1e-3)


@pytest.mark.parametrize("kwargs,match", [
    (dict(q0=["0", "0", "0"]), "q0"), (dict(qd0=np.zeros((3, 1))), "qd0"),
    (dict(q0=[1j, 0, 0]), "q0"), (dict(qd0=[True, 0, 0]), "qd0"),
    (dict(q0=[10**400, 0, 0]), "q0"), (dict(t_final="1"), "t_final"),
    (dict(t_final=10**400), "t_final"), (dict(trajectory="paper"), "trajectory"),
    (dict(fractional=[1]), "fractional"),
])
def test_simulate_refuses_coercion(kwargs, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        foptsmc.simulate(t_final=kwargs.pop("t_final", 1e-3), **kwargs)


@pytest.mark.parametrize("backend", ["c", "python"])
def test_reference_and_c_fail_the_same_way(backend):
    with pytest.raises(foptsmc.FoptsmcError, match="non-finite torque") as info:
        foptsmc.simulate(backend=backend, t_final=1e-3, q0=[1e300] * 3)
    assert not isinstance(info.value, foptsmc.InvalidInputError)
    assert info.value.status == foptsmc._ffi.lib.FOP_ERR_NUMERIC


def test_reference_checks_the_integrated_state():
    with pytest.raises(foptsmc.FoptsmcError, match="not finite") as info:
        foptsmc.simulate(backend="python", t_final=1e-2, qd0=(1e150, 0, 0))
    assert info.value.status == foptsmc._ffi.lib.FOP_ERR_NUMERIC


def test_reference_plant_checks_positive_definite_mass_matrix():
    from foptsmc import reference

    def plant(t, q, qd, tau, p):
        return -np.eye(3), np.zeros(3)
    ref = reference.ReferencePlant({"plant": plant})
    with pytest.raises(foptsmc.FoptsmcError, match="not positive definite"):
        ref.acceleration(0.0, np.zeros(3), np.zeros(3), np.zeros(3))


@pytest.mark.parametrize("call,match", [
    (lambda: foptsmc.model.mass_matrix(["0", "0", "0"]), "q must be"),
    (lambda: foptsmc.model.gravity(np.zeros((3, 1))), r"q must have shape \(3,\)"),
    (lambda: foptsmc.model.coriolis_matrix([0, 0, 0], [1j, 0, 0]), "qd must be"),
    (lambda: foptsmc.model.mass_matrix([10**400, 0, 0]), "too large"),
    (lambda: foptsmc.model.paper_trajectory("1"), "t must be"),
    (lambda: foptsmc.model.paper_trajectory(True), "t must be"),
    (lambda: foptsmc.Robot.puma560().mass_matrix([True, False, True]), "q must be"),
    (lambda: foptsmc.Robot.puma560().bias([0, 0, 0], ["1", "2", "3"]), "qd must be"),
    (lambda: foptsmc.Robot.puma560().gravity(np.ones((1, 3))), r"q must have shape"),
])
def test_model_and_robot_refuse_coercion(call, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        call()


@pytest.mark.parametrize("call,match", [
    (lambda: foptsmc.Trajectory.sinusoid(["0", "1"], 1.0, 1.0), "center"),
    (lambda: foptsmc.Trajectory.sinusoid([0, 1], "1", 1.0), "amplitude"),
    (lambda: foptsmc.Trajectory.sinusoid([0, 1], 1.0, [1.0, 2.0, 3.0]), "omega"),
    (lambda: foptsmc.Trajectory.sinusoid([0, 1], 1.0, 1.0, phase=1j), "phase"),
    (lambda: foptsmc.Trajectory.sinusoid([0, 1], 1.0, 10**400), "omega"),
    (lambda: foptsmc.Trajectory.from_samples(["0", "1"], [0, 1]), "t must be"),
    (lambda: foptsmc.Trajectory.from_samples([0, 1], [1j, 0]), "q must be"),
    (lambda: foptsmc.Trajectory.from_samples([0, 1], [0, 1], qd=[True, False]), "qd must be"),
    (lambda: foptsmc.Trajectory.from_samples([0, 1e-300, 1], [0, 0, 0]), "too many"),
    (lambda: foptsmc.Trajectory.from_samples([0, 1e-9, 1e3], [0, 0, 0]), "memory"),
    (lambda: foptsmc.Trajectory.from_samples([-1e308, 1e308], [0, 0]), "spacing"),
    (lambda: foptsmc.Trajectory.paper().evaluate("1"), "t must be"),
    (lambda: foptsmc.Trajectory.paper().evaluate(None), "t must be"),
])
def test_trajectory_refuses_coercion(call, match):
    with pytest.raises(foptsmc.InvalidInputError, match=match):
        call()


def test_controller_trajectory_type_is_checked():
    with pytest.raises(foptsmc.InvalidInputError, match="trajectory"):
        foptsmc.Controller(trajectory="paper")
