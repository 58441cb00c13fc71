"""The plain torque stage (Law.plain_torque, FOP_PARAM_PLAIN_ZERO): a law may generate its
torque stage a second time without the options of some rows, and the C controller runs it
while all those rows are 0.  The TDE laws do so for their limit options (tau_max, v_max):
the results must be bit for bit those of the full stage, and the controller must switch
with the parameters."""
import numpy as np
import pytest

import foptsmc

LAWS = ("foptsmc_tde", "foptsmc_tde_hybrid")


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("robot", ["puma560", "ur5"])
def test_plain_stage_equals_the_full_one_with_the_options_off(law, robot):
    from symbolic import law as symbolic_law, laws as symbolic_laws
    arm = getattr(foptsmc.Robot, robot)()
    spec = symbolic_laws.get(law)
    assert set(spec.plain_when_zero) == {"tau_max", "v_max"}
    fns = symbolic_law.functions(spec, arm.model, "t_")
    full, plain = fns["torque"], fns["torque_plain"]
    assert plain.n_instructions() < full.n_instructions()
    rng = np.random.default_rng(7)
    n, p0 = arm.n, np.array(spec.defaults(arm.n))
    for _ in range(50):
        args = []
        for i in range(full.n_in()):
            size = full.size1_in(i)
            args.append(rng.normal(size=size) if size else np.zeros(0))
        args[8] = p0  # the defaults: both options off
        args[9] = np.array([1e-4])
        if spec.state:  # the 'started' flag on after the first sample
            args[7][-n:] = 1.0
        for a, b in zip(full.call(args), plain.call(args)):
            assert np.array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize("law", LAWS)
def test_controller_switches_stage_with_the_parameters(law):
    # tau_max far above any torque: the full stage runs and binds nowhere, so it gives the
    # plain stage's torques exactly; switching back and forth keeps the memory.
    robot = foptsmc.Robot.ur5()
    plain = foptsmc.Controller(robot=robot, law=law)
    full = foptsmc.Controller(robot=robot, law=law, params={"tau_max": 1e12})
    q = np.array(robot.home) + 0.05
    qd = np.zeros(robot.n)
    for k in range(300):
        if k == 100:
            plain.set_params(tau_max=1e12)   # plain -> full
        if k == 200:
            plain.set_params(tau_max=0.0)    # full -> plain
            full.set_params(v_max=1e12)      # still full (another PLAIN_ZERO row)
        t = k * 1e-4
        a, b = plain.step(t, q, qd), full.step(t, q, qd)
        np.testing.assert_array_equal(a, b)
        qd = qd + 1e-4 * np.sin(np.arange(robot.n) + k)
        q = q + 1e-4 * qd
