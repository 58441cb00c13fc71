"""Bring your own law: examples/pd_gravity_law.py, a law in a file outside the package, runs
in C on any robot through the same generation and cache as URDF robots."""
from __future__ import annotations

import pathlib

import numpy as np
import pytest

import foptsmc
from foptsmc.errors import InvalidInputError

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "pd_gravity_law.py"


@pytest.fixture(scope="module")
def law():
    return foptsmc.Law.from_file(EXAMPLE)


def test_user_law_on_the_puma(law):
    robot = foptsmc.Robot.puma560()
    ctl = foptsmc.Controller(law=law, params={"kp": 150.0, "kd": [10.0, 20.0, 30.0]})
    q, qd, q_des = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.0, -0.1]), np.zeros(3)
    tau = ctl.step(0.0, q, qd, q_des, np.zeros(3), np.zeros(3))
    expected = robot.gravity(q) - 150.0 * q - np.array([10.0, 20.0, 30.0]) * qd
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)
    c = foptsmc.simulate(controller=law, t_final=0.05)
    py = foptsmc.simulate(controller=law, backend="python", t_final=0.05)
    np.testing.assert_allclose(c.tau, py.tau, rtol=1e-9, atol=1e-9)
    assert c.controller == "pd_gravity"


def test_user_law_on_a_urdf_robot(law):
    robot = foptsmc.Robot.ur5()
    res = foptsmc.simulate(controller=law, robot=robot, t_final=0.2,
                           params={"kp": 400.0, "kd": 40.0})
    assert res.tau.shape == (2001, 6) and np.all(np.isfinite(res.tau))
    q = np.asarray(robot.home)
    ctl = foptsmc.Controller(law=law, robot=robot)
    tau = ctl.step(0.0, q, np.zeros(6), q, np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(tau, robot.gravity(q), rtol=1e-12, atol=1e-9)


def test_bad_law_files_are_refused(tmp_path):
    with pytest.raises(InvalidInputError, match="does not exist"):
        foptsmc.Law.from_file(tmp_path / "missing.py")
    bad = tmp_path / "bad.py"
    bad.write_text("LAW = 3\n")
    with pytest.raises(InvalidInputError, match="must define LAW"):
        foptsmc.Law.from_file(bad)
