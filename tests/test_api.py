"""Public API: shapes, determinism, the controller step against the loop, versions."""
from __future__ import annotations

import numpy as np

import foptsmc
from foptsmc._ffi import ffi, lib


def test_versions():
    assert ffi.string(lib.fop_version()).decode() == foptsmc.__version__
    import casadi
    assert ffi.string(lib.fop_generated_casadi_version()).decode() == casadi.__version__


def test_simulate_shapes_and_determinism():
    a = foptsmc.simulate(t_final=0.2)
    b = foptsmc.simulate(t_final=0.2)
    assert a.t.shape == (2001,)
    for name in ("q", "qd", "q_des", "qd_des", "e", "tau", "sigma"):
        assert getattr(a, name).shape == (2001, 3)
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    np.testing.assert_array_equal(a.e, a.q - a.q_des)
    np.testing.assert_array_equal(a.q[0], [-0.2, -0.2, -0.2])


def test_controller_step_equals_loop():
    """Stepping the Python-facing controller by hand on the loop's logged states gives the
    loop's torques bit for bit (same C step, same fractional memory)."""
    run = foptsmc.simulate(t_final=0.05)
    ctl = foptsmc.Controller()
    for k in range(len(run.t)):
        tau = ctl.step(run.t[k], run.q[k], run.qd[k])
        np.testing.assert_array_equal(tau, run.tau[k])
    ctl.reset()
    np.testing.assert_array_equal(ctl.step(0.0, run.q[0], run.qd[0]), run.tau[0])


def test_user_trajectory():
    ctl = foptsmc.Controller()
    tau = ctl.step(0.0, [0.1, 0.0, 0.0], [0, 0, 0], q_des=[0.1, 0, 0], qd_des=[0, 0, 0],
                   qdd_des=[0, 0, 0])
    assert tau.shape == (3,) and np.all(np.isfinite(tau))
    # At rest on the target the torque is the gravity torque plus the switching terms,
    # which vanish where sign(e) = sign(sigma) = 0.
    np.testing.assert_allclose(tau, foptsmc.model.gravity([0.1, 0, 0]), atol=1e-9)


def test_gl_engine_option_runs():
    run = foptsmc.simulate(t_final=0.2, fractional={"method": "gl", "memory": 500})
    assert np.all(np.isfinite(run.tau))
