"""computed_torque: tau = M(q) (qdd_d - kd edot - kp e) + h, a law of one file and one
registry line (symbolic/laws/computed_torque.py)."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc
from foptsmc.errors import InvalidInputError

RNG = np.random.default_rng(18)


def oracle(robot, q, qd, q_des, qd_des, qdd_des, kp, kd):
    """The law assembled here from the C robot's M(q) and h(q, qd)."""
    e, edot = q - q_des, qd - qd_des
    return robot.mass_matrix(q) @ (qdd_des - kd * edot - kp * e) + robot.bias(q, qd)


@pytest.mark.parametrize("trial", range(5))
def test_step_is_the_computed_torque_law(trial):
    robot = foptsmc.Robot.puma560()
    kp = RNG.uniform(10, 900, 3) if trial % 2 else float(RNG.uniform(10, 900))
    kd = float(RNG.uniform(2, 60))
    ctl = foptsmc.Controller(law="computed_torque", params={"kp": kp, "kd": kd})
    q, qd, q_des, qd_des, qdd_des = (RNG.uniform(-1, 1, 3) for _ in range(5))
    tau = ctl.step(0.0, q, qd, q_des, qd_des, qdd_des)
    np.testing.assert_allclose(tau, oracle(robot, q, qd, q_des, qd_des, qdd_des, kp, kd),
                               rtol=1e-12, atol=1e-9)


def test_exact_model_gives_the_linear_error_dynamics():
    """Without the plant's uncertainty the closed loop is e'' + kd e' + kp e = 0 per joint
    (up to the zero-order hold): kd = 2 sqrt(kp) gives e(t) = (e0 + (e0' + w e0) t) e^(-w t)."""
    kp, kd = 400.0, 40.0
    res = foptsmc.simulate(controller="computed_torque", params={"kp": kp, "kd": kd},
                           t_final=1.0, disturbance_scale=0.0)
    w = np.sqrt(kp)
    e0, v0 = res.e[0], res.qd[0] - res.qd_des[0]
    t = res.t[:, None]
    expected = (e0 + (v0 + w * e0) * t) * np.exp(-w * t)
    assert np.abs(res.e - expected).max() < 2e-4  # ZOH over 1e-4 s: O(dt) of |e0| = 0.2
    assert np.abs(res.e[-1]).max() < 1e-6


def test_c_loop_matches_the_python_reference():
    c = foptsmc.simulate("computed_torque", backend="c", t_final=0.05)
    py = foptsmc.simulate("computed_torque", backend="python", t_final=0.05)
    np.testing.assert_allclose(c.tau, py.tau, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(c.q, py.q, rtol=0, atol=1e-12)


def test_per_joint_parameters_and_set_params():
    ctl = foptsmc.Controller(law="computed_torque", params={"kp": [100.0, 200.0, 300.0]})
    assert ctl.params["kp"] == [100.0, 200.0, 300.0]
    with pytest.raises(InvalidInputError, match=r"kp\[1\] = -2 must be > 0"):
        ctl.set_params(kp=[1.0, -2.0, 3.0])
    with pytest.raises(InvalidInputError, match="takes 1 or 3 values"):
        ctl.set_params(kd=[1.0, 2.0])
    assert ctl.params["kp"] == [100.0, 200.0, 300.0]
    ctl.set_params(kp=50.0)  # a scalar for every joint
    robot = foptsmc.Robot.puma560()
    q, qd, z = np.array([0.1, -0.2, 0.3]), np.zeros(3), np.zeros(3)
    np.testing.assert_allclose(ctl.step(0.0, q, qd, z, z, z),
                               oracle(robot, q, qd, z, z, z, 50.0, 40.0), rtol=1e-12)


def test_table_and_no_channels():
    info = foptsmc.laws()["computed_torque"]
    assert info["channels"] == 0 and info["state"] == 0
    rows = {r.name: r for r in info["params"]}
    assert rows["kp"].per_joint and rows["kp"].default == 400.0 and rows["kd"].default == 40.0
