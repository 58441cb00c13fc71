"""foptsmc.LoopOptions: one object for the loop options of simulate, Loop, sweeps,
montecarlo and the CLI, checked when made and resolved once against a robot."""
import dataclasses
import types

import numpy as np
import pytest

import foptsmc
from foptsmc import montecarlo
from foptsmc.errors import InvalidInputError
from foptsmc.loop_options import NAMES, UNSET, LoopOptions
from foptsmc.sweep.spec import SpecError, run_table

LOGGED = ("t", "q", "qd", "e", "tau", "sigma", "tau_command")


def _same(a, b):
    for k in LOGGED:
        assert np.array_equal(getattr(a, k), getattr(b, k)), k


def test_defaults_are_the_paper_loop():
    o = LoopOptions()
    assert (o.dt, o.t_final, o.substeps, o.log_every) == (1e-4, 10.0, 1, 1)
    assert o.torque_limit is None and o.noise_std == 0.0 and o.quantization is None
    assert o.seed is None and o.fractional is None and o.plant is None
    assert o.disturbance_scale == 1.0
    assert tuple(f.name for f in dataclasses.fields(LoopOptions)) == NAMES
    assert repr(o) == "LoopOptions()"
    assert repr(o.replace(t_final=2.0)) == "LoopOptions(t_final=2.0)"


def test_options_object_and_keywords_give_the_same_run_bit_for_bit():
    kw = dict(t_final=0.3, torque_limit="robot", noise_std=(1e-4, 1e-3), seed=7,
              quantization=1e-5, disturbance_scale=0.5)
    a = foptsmc.simulate(**kw)
    b = foptsmc.simulate(options=LoopOptions(**kw))
    _same(a, b)
    assert a.options == b.options and a.seed == b.seed == 7
    assert np.array_equal(b.loop_options.torque_limit, foptsmc.Robot.puma560().torque_limit)
    assert b.loop_options.options.torque_limit == "robot"
    # the paper's defaults: no options at all is the same as LoopOptions()
    _same(foptsmc.simulate(t_final=0.2), foptsmc.simulate(options=LoopOptions(t_final=0.2)))


def test_loop_takes_the_same_object():
    opts = LoopOptions(t_final=0.2, torque_limit=[50.0, 80.0, 40.0], log_every=10)
    whole = foptsmc.simulate(options=opts)
    loop = foptsmc.Loop(options=opts)
    assert loop.options is opts
    chunks = [loop.advance(700) for _ in range(3)]
    assert loop.done
    assert np.array_equal(np.concatenate([c.e for c in chunks]), whole.e)
    assert np.array_equal(np.concatenate([c.t for c in chunks]), whole.t)


def test_a_value_given_twice_is_refused():
    opts = LoopOptions(t_final=0.2)
    with pytest.raises(InvalidInputError, match=r"simulate\(\): dt given both as keyword"):
        foptsmc.simulate(dt=1e-4, options=opts)
    with pytest.raises(InvalidInputError, match=r"Loop\(\): seed, t_final given both"):
        foptsmc.Loop(t_final=1.0, seed=3, options=opts)
    with pytest.raises(InvalidInputError, match="options must be a foptsmc.LoopOptions"):
        foptsmc.simulate(options={"t_final": 0.2})
    with pytest.raises(InvalidInputError, match="not a loop option"):
        LoopOptions.merge(None, bogus=1)
    assert LoopOptions.merge(opts, dt=UNSET) is opts


@pytest.mark.parametrize("kwargs, message", [
    ({"dt": 0.0}, "dt = 0.0 must be positive"),
    ({"dt": "1e-4"}, "dt must be a number"),
    ({"t_final": -1.0}, "t_final = -1.0 must be finite and >= 0"),
    ({"substeps": 0}, r"substeps = 0 must be an integer in \[1, "),
    ({"substeps": 1.0}, "substeps = 1.0 must be an integer"),
    ({"log_every": 0}, "log_every"),
    ({"torque_limit": "max"}, "torque_limit = 'max': give 'robot', None or numbers"),
    ({"seed": -1}, r"seed = -1 must be an integer in \[0, 2\^64\)"),
    ({"seed": True}, "seed = True must be an integer"),
    ({"disturbance_scale": float("nan")}, "disturbance_scale"),
    ({"fractional": {"method": "gl", "bogus": 1}}, "fractional: unknown option"),
    ({"fractional": "gl"}, "fractional must be a dict"),
])
def test_bad_options_are_refused_when_made(kwargs, message):
    with pytest.raises(InvalidInputError, match=message):
        LoopOptions(**kwargs)
    with pytest.raises(InvalidInputError, match="LoopOptions has no option 'dtt'"):
        LoopOptions().replace(dtt=1.0)


def test_resolved_once_against_a_robot():
    puma = foptsmc.Robot.puma560()
    r = LoopOptions(torque_limit="robot", noise_std=1e-4).resolve(puma)
    assert np.array_equal(r.torque_limit, puma.torque_limit)
    assert r.seed is not None and r.io.seed == r.seed  # drawn once, kept
    assert r.plant is puma and r.robot is puma and r.dt == 1e-4
    assert (r.steps, r.samples) == (100_001, 100_001)
    assert LoopOptions(torque_limit=5.0).resolve(puma).torque_limit.tolist() == [5.0] * 3
    with pytest.raises(InvalidInputError, match=r"torque_limit must be a number or have "
                                                r"shape \(3,\)"):
        LoopOptions(torque_limit=[1.0, 2.0]).resolve(puma)
    with pytest.raises(InvalidInputError, match="the plant ur5 has 6 joints"):
        LoopOptions(plant="ur5").resolve(puma)
    # a robot without limits: "robot" is refused, naming it
    bare = types.SimpleNamespace(name="bare_arm", n=2, torque_limit=None)
    with pytest.raises(InvalidInputError, match="torque_limit = 'robot': bare_arm has no "
                                                "torque limits"):
        LoopOptions(torque_limit="robot").torque_limit_for(bare)
    assert LoopOptions().torque_limit_for(bare) is None


def test_frozen_and_array_values_are_read_only_copies():
    limit = np.array([10.0, 20.0, 30.0])
    o = LoopOptions(torque_limit=limit)
    limit[0] = -1.0
    assert o.torque_limit[0] == 10.0
    with pytest.raises(ValueError):
        o.torque_limit[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.dt = 1e-3


def test_sweep_run_table_and_montecarlo_take_the_object():
    o = LoopOptions(t_final=3.0, dt=2e-4, torque_limit="robot", noise_std=(1e-4, 2e-4))
    assert run_table(o) == {"t_final": 3.0, "dt": 2e-4, "torque_limit": "robot",
                            "noise_std": [1e-4, 2e-4]}
    for bad, key in (({"seed": 1}, "run.seed"), ({"log_every": 5}, "run.log_every"),
                     ({"noise_std": [1e-4, 1e-4, 1e-4]}, "run.noise_std")):
        with pytest.raises(SpecError, match=key):
            run_table(LoopOptions(**bad))
    assert montecarlo.spec(n=3, options=LoopOptions(t_final=3.0)) == \
        montecarlo.spec(n=3, t_final=3.0)
    assert montecarlo.spec(n=3)["run"] == {"t_final": 6.0, "dt": 1e-4}
    with pytest.raises(ValueError, match="not both"):
        montecarlo.run(n=1, t_final=3.0, options=LoopOptions(t_final=3.0), progress=False)
    a = montecarlo.run(n=2, seed=4, options=LoopOptions(t_final=3.0), progress=False)
    b = montecarlo.run(n=2, seed=4, t_final=3.0, progress=False)
    assert a["runs"] == b["runs"] and a["t_final"] == 3.0


def test_sweep_refuses_robot_limits_of_a_robot_without_any(monkeypatch):
    """torque_limit = "robot" (or torque_limit_scale alone) on a robot without limits is a
    spec error at load, naming the key -- not silently unlimited runs in the workers."""
    from foptsmc import sweep
    from foptsmc.sweep import run as sweep_run

    bare = types.SimpleNamespace(name="bare_arm", n=3, torque_limit=None)
    monkeypatch.setattr(sweep_run, "load_robot", lambda robot: bare)
    base = {"run": {"t_final": 0.1}, "controllers": [{"kind": "foptsmc"}]}
    for extra, key in (({"run": {"t_final": 0.1, "torque_limit": "robot"}},
                        "run.torque_limit"),
                       ({"axes": {"torque_limit": [[1.0, 1.0, 1.0], "robot"]}},
                        "axes.torque_limit"),
                       ({"axes": {"torque_limit_scale": [0.5]}}, "axes.torque_limit_scale")):
        with pytest.raises(SpecError, match=f"{key}: needs the robot's own torque limits, "
                                            "and bare_arm has none"):
            sweep.load({**base, **extra})
    # numbers, or a scale of given numbers, need nothing of the robot
    assert sweep.load({**base, "run": {"t_final": 0.1, "torque_limit": 50.0},
                       "axes": {"torque_limit_scale": [0.5]}}).digest
