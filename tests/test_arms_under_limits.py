"""Item 3 of issue 20 measured: arms under their own effort limits, the paper's law against
the limit-respecting options (bounded reaching, speed protection) on the project's plant
(foptsmc.arms_under_limits; the table in docs/unknown-dynamics.md).  The TALOS tests need
example-robot-data (not shipped: licence) and skip without it."""
import numpy as np
import pytest

import foptsmc
from foptsmc import arms_under_limits as study

pytestmark = pytest.mark.slow  # about 10 closed loops of 4-10 s at 10 kHz, and compiles

SAFE = "bounded + speed"


def _measure(robot, law, offset, t_final):
    return study.row("", robot, law, offset, study.run(robot, law, offset, t_final))


def test_shipped_xarm7_is_the_upstream_file_without_meshes():
    path = foptsmc.robots.path("xarm7")
    text = path.read_text()
    assert "<visual" not in text and "<collision" not in text and "package://" not in text
    robot = foptsmc.Robot.builtin("xarm7")
    assert robot.n == 7 and robot.torque_limit == (50.0, 50.0, 30.0, 30.0, 30.0, 20.0, 20.0)
    assert robot.velocity_limit == (3.14,) * 7
    licence = (path.parent / "LICENSE-xarm-ros2").read_text()
    assert "UFACTORY" in licence and "Neither the name of the copyright holder" in licence


@pytest.mark.parametrize("offset", [0.2, 2.0])
def test_rigid_xarm7_paper_law_diverges_and_the_limit_options_settle(offset):
    robot = study.xarm7(rigid=True)
    paper = _measure(robot, "paper", offset, 4.0)
    assert paper["final_abs_e"] > 10.0 and paper["max_speed_over_limit"] > 10.0
    # Which joints a divergence flags is chaotic: a last-bit change of the plant (the ABA's
    # own sin/cos, within 1 ulp of libm) turned 7 of 7 into 6 of 7 from 2 rad; the claim
    # is that the run diverged (the lines above and below), not on which joints.
    assert paper["held"] is False and len(paper["diverged_joints"]) >= robot.n // 2 + 1
    safe = _measure(robot, SAFE, offset, 4.0)
    assert safe["final_abs_e"] < 1e-6 and safe["settling_s"] is not None
    assert safe["max_speed_over_limit"] < 1.1
    assert safe["peak_command_over_limit"] < 1.5
    assert not safe["diverged_joints"]


def test_xarm7_with_its_joint_terms_paper_law_misses_and_bounded_reaching_settles():
    """Issue 27 item 3 changed the first half of this test.  The paper's law used to miss
    here (> 0.1 rad, diverged joints, > 1.5x the velocity limits): not the law's fault but
    its friction term's, f tanh(qd / 0.01) on light joints, unstable at this dt
    (dt f / (m v_s) up to 5.9 > 2).  That configuration is now refused at create, and with
    the per-joint v_s that a URDF robot gets by default the paper's law settles."""
    unstable = foptsmc.Robot.from_urdf(foptsmc.robots.path("xarm7"), name="xarm7_vs001",
                                       friction_velocity=0.01)
    with pytest.raises(foptsmc.InvalidInputError, match="unstable at dt"):
        foptsmc.Controller(robot=unstable, dt=1e-4)
    robot = study.xarm7()
    paper = _measure(robot, "paper", 0.2, study.T_FINAL)
    assert paper["final_abs_e"] < 1e-6 and not paper["diverged_joints"]
    safe = _measure(robot, SAFE, 0.2, study.T_FINAL)
    assert safe["final_abs_e"] < 1e-6 and safe["max_speed_over_limit"] < 1.0
    assert safe["peak_command_over_limit"] <= 1.0 + 1e-9


def test_panda_from_2_rad_speed_protection_keeps_the_velocity_limits():
    robot = foptsmc.Robot.panda()
    paper = _measure(robot, "paper", 2.0, 3.0)
    assert paper["max_speed_over_limit"] > 10.0  # settles, but spins at >10x its limits
    safe = _measure(robot, SAFE, 2.0, 3.0)
    assert safe["max_speed_over_limit"] < 1.01 and safe["peak_command_over_limit"] < 1.0
    assert safe["final_abs_e"] < 1e-6 and safe["held"]


def test_rows_need_a_known_law():
    with pytest.raises(ValueError, match="bounded"):
        study.law_options("clipped", foptsmc.Robot.panda())
    opts = study.law_options(SAFE, foptsmc.Robot.panda())
    assert opts["controller"] == "foptsmc_tde_hybrid"
    assert opts["params"]["tau_max"] == list(foptsmc.Robot.panda().torque_limit)
    assert opts["params"]["v_max"] == list(foptsmc.Robot.panda().velocity_limit)


needs_talos = pytest.mark.skipif(study.talos_path() is None,
                                 reason="example-robot-data is not installed (TALOS arm)")


@needs_talos
def test_rigid_talos_arm_paper_law_diverges_and_bounded_reaching_stays_bounded():
    robot = study.talos_arm(rigid=True)
    assert robot.joint_names == tuple(f"arm_left_{i}_joint" for i in range(1, 8))
    paper = _measure(robot, "paper", 0.2, study.T_FINAL)
    assert paper["final_abs_e"] > 10.0 and paper["max_speed_over_limit"] > 10.0
    safe = _measure(robot, SAFE, 0.2, study.T_FINAL)
    # The default task needs 1.11x joint 2's limit at its peaks: it cannot be tracked
    # exactly, but the arm stays bounded and is back near it at the end.
    assert safe["max_abs_q"] < 3.0 and safe["max_speed_over_limit"] < 2.5
    assert safe["final_abs_e"] < 1e-4
    assert safe["held"] is False  # and the monitor reports it


@needs_talos
def test_talos_arm_lowered_settles_within_its_limits():
    robot = study.talos_arm(lowered=True)
    paper = _measure(robot, "paper", 0.2, 3.5)
    assert paper["max_speed_over_limit"] > 2.0
    safe = _measure(robot, SAFE, 0.2, 3.5)
    assert safe["held"] and safe["max_speed_over_limit"] < 1.0
    assert safe["peak_command_over_limit"] < 1.1


def test_talos_arm_without_example_robot_data_says_what_to_install(monkeypatch):
    monkeypatch.setattr(study, "talos_path", lambda: None)
    with pytest.raises(foptsmc.errors.InvalidInputError, match="example-robot-data"):
        study.talos_arm()
    assert all("TALOS" not in label for label in study.arms())
