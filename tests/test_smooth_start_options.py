"""``--smooth-start`` on ``foptsmc run`` / ``foptsmc montecarlo`` and ``smooth_start`` in a
sweep spec's [trajectory] (issue 20, item 2): the reference starts where the arm is."""
import json

import numpy as np
import pytest

import foptsmc
from foptsmc import cli, montecarlo, sweep
from foptsmc.simulate import initial_state
from foptsmc.sweep import engine


def _run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_run_smooth_start_matches_the_library_and_starts_at_zero_error(capsys, tmp_path):
    rc, out, err = _run(capsys, "run", "--t-final", "0.3", "--smooth-start", "0.5",
                        "--bench-cycles", "0", "--json", "--out", str(tmp_path))
    assert rc == 0, err
    summary = json.loads(out)
    assert summary["smooth_start"] == 0.5 and summary["trajectory"] == "smooth_start"
    data = np.load(tmp_path / "puma560_foptsmc_smooth_start_c.npz")
    assert np.max(np.abs(data["e"][0])) == 0.0  # e(0) = 0: the reference starts at the arm
    task = foptsmc.Trajectory.paper()
    q0, qd0 = initial_state(foptsmc.Robot.puma560(), task, None, None)
    lib = foptsmc.simulate(t_final=0.3, trajectory=task.smooth_start(q0, 0.5, qd0))
    assert np.array_equal(lib.tau, data["tau"]) and np.array_equal(lib.q, data["q"])
    # default: the paper's start, 0.2 rad off
    rc, out, err = _run(capsys, "run", "--t-final", "0.01", "--bench-cycles", "0", "--json")
    summary = json.loads(out)
    assert summary["smooth_start"] is None and summary["trajectory"] == "paper"
    with pytest.raises(SystemExit):
        cli.main(["run", "--smooth-start", "0", "--bench-cycles", "0"])
    assert "argument --smooth-start: must be a positive finite number" in \
        capsys.readouterr().err


def _spec(**traj):
    return {"sweep": {"name": "ss", "batch_size": 2},
            "run": {"t_final": 0.2, "dt": 1e-4},
            "trajectory": {"kind": "paper", **traj},
            "controllers": [{"label": "fop", "kind": "foptsmc"}],
            "axes": {"error_size": [0.1, 0.5]}}


def test_sweep_spec_smooth_start_starts_each_run_from_its_own_state():
    spec = sweep.load(_spec(smooth_start=0.4))
    assert spec.data["trajectory"]["smooth_start"] == 0.4
    rows = engine.execute(spec, workers=0, progress=False).table.to_pydict()
    task = foptsmc.Trajectory.paper()
    for i in range(2):
        q0 = np.array([rows[f"q0_{j}"][i] for j in range(3)])
        run = foptsmc.simulate(t_final=0.2, q0=q0, qd0=np.zeros(3), seed=rows["seed"][i],
                               trajectory=task.smooth_start(q0, 0.4, np.zeros(3)))
        assert rows["final_abs_e"][i] == float(np.max(np.abs(run.e[-1])))
    plain = engine.execute(sweep.load(_spec()), workers=0, progress=False).table.to_pydict()
    assert plain["final_abs_e"] != rows["final_abs_e"]
    with pytest.raises(sweep.SpecError, match="trajectory.smooth_start: must be > 0"):
        sweep.load(_spec(smooth_start=0.0))


def test_montecarlo_smooth_start_is_a_spec_key():
    assert montecarlo.spec(n=2, smooth_start=1.0)["trajectory"] == {"kind": "paper",
                                                                     "smooth_start": 1.0}
    assert montecarlo.spec(n=2)["trajectory"] == {"kind": "paper"}
    report = montecarlo.run(n=1, t_final=3.0, progress=False, smooth_start=0.5)
    assert report["smooth_start"] == 0.5
    assert "smooth_start" not in montecarlo.run(n=1, t_final=3.0, progress=False)
