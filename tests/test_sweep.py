"""Parameter sweeps (issue 12): the spec, its expansion, the batch store and resuming, the
Dask fan-out (LocalCluster and a real `dask scheduler` / `dask worker` pair), identical rows
whatever the number of workers, and the CLI.  Runs are 0.5 s long: the file takes seconds."""
from __future__ import annotations

import inspect
import pathlib
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

import foptsmc
from foptsmc import cli, montecarlo, sweep
from foptsmc.sweep import engine, report, run as sweep_run, spec as sweep_spec
from foptsmc.sweep.store import SweepError, rows_identical

SIM_OPTIONS = set(inspect.signature(foptsmc.simulate).parameters)


def small(**over) -> dict:
    """A 16-run grid of 0.5 s runs: FoPtSMC designed for (T1, T2) = (0.2, 0.25) s and the
    baseline, error size x initial speed."""
    spec = {"sweep": {"name": "small", "batch_size": 3},
            "run": {"t_final": 0.5, "dt": 1e-4},
            "controllers": [{"label": "fop", "kind": "foptsmc", "T1": 0.2, "T2": 0.25},
                            {"label": "base", "kind": "baseline"}],
            "axes": {"error_size": {"linspace": [0.05, 0.5, 4]}, "speed": [0.0, 1.0]}}
    spec.update(over)
    return spec


def assert_rows_identical(a, b):
    """Every column bit for bit (NaN included) except the timings."""
    assert a.column_names == b.column_names
    for name in a.column_names:
        if name in ("wall_time_s", "cpu_time_s"):
            continue
        x = a[name].to_numpy(zero_copy_only=False)
        y = b[name].to_numpy(zero_copy_only=False)
        if x.dtype == np.float64:
            assert np.array_equal(x.view(np.int64), y.view(np.int64)), name
        else:
            assert list(x) == list(y), name
    assert rows_identical(a, b)


# --- the spec ------------------------------------------------------------------------------
BAD = [
    ({"colour": 1}, "sweep spec: colour: unknown key"),
    ({"sweep": {"mode": "rand"}}, "sweep spec: sweep.mode: must be"),
    ({"sweep": {"batch_size": 0}}, "sweep spec: sweep.batch_size: must be an integer >= 1"),
    ({"sweep": {"band": -1}}, "sweep spec: sweep.band: must be > 0"),
    ({"sweep": {"seed": 1.5}}, "sweep spec: sweep.seed: must be an integer"),
    ({"robot": {"name": "r2d2"}}, "sweep spec: robot.name: unknown robot 'r2d2'"),
    ({"robot": {"urdf": "/no/such.urdf"}}, "sweep spec: robot.urdf: file"),
    ({"trajectory": {"kind": "spiral"}}, "sweep spec: trajectory.kind: must be one of"),
    ({"run": {"dt": 0}}, "sweep spec: run.dt: must be > 0"),
    ({"run": {"colour": 1}}, "sweep spec: run.colour: unknown key"),
    ({"controllers": []}, "sweep spec: controllers: needs at least one"),
    ({"controllers": [{"kind": "pid"}]}, "sweep spec: controllers[0].kind: must be"),
    ({"controllers": [{"kind": "foptsmc", "T1": 1.0}]}, "sweep spec: controllers[0].T2: "
                                                        "T1 and T2 go together"),
    ({"controllers": [{"kind": "foptsmc", "params": {"a9": 1}}]},
     "sweep spec: controllers[0].params.a9: unknown parameter"),
    ({"controllers": [{"kind": "foptsmc", "params": {"eta": 2.0}}]},
     "sweep spec: controllers 'foptsmc'"),
    ({"controllers": [{"label": "a"}, {"label": "a"}]}, "sweep spec: controllers[1].label: 'a' is used "
                                                        "twice"),
    ({"axes": {"wind": [1, 2]}}, "sweep spec: axes.wind: unknown axis"),
    ({"axes": {"error_size": {"linspace": [0, 1]}}}, "sweep spec: axes.error_size.linspace: "
                                                     "needs [start, stop, count]"),
    ({"axes": {"error_size": {"uniform": [0, 1]}}}, "sweep spec: axes.error_size.uniform: "
                                                    "random sampling needs"),
    ({"axes": {"error_size": {"values": [0.1], "linspace": [0, 1, 2]}}},
     "sweep spec: axes.error_size: needs exactly one of"),
    ({"axes": {"q0_offset": {"values": [[0.1, 0.2]]}}},
     "sweep spec: axes.q0_offset.values[0]: needs 3 numbers"),
    ({"run": {"dt": None}, "axes": {"dt": [1e-4, -1.0]}},
     "sweep spec: axes.dt.values[1]: must be > 0"),
    ({"axes": {"T1_T2": [[1.0]]}, "controllers": [{"kind": "foptsmc"}]},
     "sweep spec: axes.T1_T2.values[0]: needs [T1, T2]"),
    ({"axes": {"T1_T2": [[1e-310, 1e-310]]}, "controllers": [{"kind": "foptsmc"}]},
     "sweep spec: axes.T1_T2 = [1e-310, 1e-310]"),
    ({"axes": {"T1_T2": [[1.0, 1.0]]}}, "sweep spec: axes.T1_T2: controller 'fop' fixes"),
    ({"run": {"dt": 1e-4}, "axes": {"dt": [1e-4]}}, "sweep spec: axes.dt: also set in [run]"),
    ({"axes": {"params": {"a3": [-1.0]}}}, "sweep spec: axes.params.a3 = -1.0"),
    ({"maps": [{"x": "error_size", "y": "nope"}]}, "sweep spec: maps[0].y: must name"),
]


@pytest.mark.parametrize("change, message", BAD, ids=[m for _, m in BAD])
def test_invalid_specs_are_refused_naming_the_key(change, message):
    spec = small()
    for key, value in change.items():
        if key in ("sweep", "run") and key in spec:
            spec[key] = {k: v for k, v in {**spec[key], **value}.items() if v is not None}
        else:
            spec[key] = value
    with pytest.raises(sweep.SpecError) as info:
        sweep.load(spec)
    assert str(info.value).startswith(message), str(info.value)
    assert isinstance(info.value, ValueError)


def test_random_axes_need_random_mode_and_samples():
    with pytest.raises(sweep.SpecError, match="sweep.samples: random mode needs samples"):
        sweep.load(small(sweep={"mode": "random"}))
    with pytest.raises(sweep.SpecError, match="random mode needs at least one random axis"):
        sweep.load(small(sweep={"mode": "random", "samples": 3}))


@pytest.mark.parametrize("option", ["torque_limit_scale", "disturbance_scale", "noise_std",
                                    "quantization"])
def test_options_of_a_newer_simulate_are_refused_or_accepted(option):
    spec = small(axes={option: [0.5, 1.0]})
    if {"torque_limit_scale": "torque_limit"}.get(option, option) in SIM_OPTIONS:
        assert sweep.load(spec).digest
    else:
        with pytest.raises(sweep.SpecError, match=f"axes.{option}: option {option} needs a "
                                                  "foptsmc with simulate"):
            sweep.load(spec)


def test_boundary_layer_needs_the_parameter():
    spec = small(axes={"boundary_layer": [0.0, 0.01]})
    if "boundary_layer" in sweep_spec.param_fields("foptsmc"):
        assert sweep.load(spec).digest
    else:
        with pytest.raises(sweep.SpecError, match="option params.boundary_layer needs a "
                                                  "foptsmc with FoPtSMCParams.boundary_layer"):
            sweep.load(spec)


def test_toml_file_and_dict_are_the_same_spec(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("""
[sweep]
name = "small"
batch_size = 3
[run]
t_final = 0.5
dt = 1e-4
[[controllers]]
label = "fop"
kind = "foptsmc"
T1 = 0.2
T2 = 0.25
[[controllers]]
label = "base"
kind = "baseline"
[axes]
error_size = { linspace = [0.05, 0.5, 4] }
speed = [0.0, 1.0]
""")
    assert sweep.load(path).digest == sweep.load(small()).digest
    assert sweep.load(small()).digest != sweep.load(small(run={"t_final": 0.6})).digest
    path.write_text("[sweep\n")
    with pytest.raises(sweep.SpecError, match="not valid TOML"):
        sweep.load(path)


def test_expansion_product_order_and_axes_not_crossed_with_other_controllers():
    spec = small(axes={"error_size": [0.1, 0.2, 0.3], "params": {"a3": [5.0, 10.0]}})
    plan = sweep.expand(sweep.load(spec))
    c = plan.columns
    # fop: 3 sizes x 2 gains; the baseline has no a3: 3 runs, NaN in the a3 column
    assert plan.runs == 9 and plan.batches == 3
    assert c["controller"].tolist() == [0] * 6 + [1] * 3
    assert c["error_size"].tolist() == [0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.1, 0.2, 0.3]
    assert c["params.a3"][:6].tolist() == [5.0, 10.0] * 3
    assert np.isnan(c["params.a3"][6:]).all()
    assert plan.batch(2)["run"].tolist() == [6, 7, 8]


def test_random_expansion_is_reproducible_from_the_seed():
    spec = small(sweep={"mode": "random", "samples": 5, "seed": 11}, run={"t_final": 0.5},
                 axes={"q0_offset": {"uniform": [-1.0, 1.0]}, "speed": {"uniform": [0, 2]},
                       "dt": [1e-4, 2e-4]})
    a, b = (sweep.expand(sweep.load(spec)) for _ in range(2))
    for k in a.columns:
        assert np.array_equal(a.columns[k], b.columns[k])
    rng = np.random.default_rng(11)
    offsets, speeds = rng.uniform(-1.0, 1.0, (5, 3)), rng.uniform(0, 2, 5)
    # controller-major, then the grid (dt), then the samples; both controllers see them
    assert a.runs == 2 * 2 * 5
    assert np.array_equal(a.columns["q0_offset"][:5], offsets)
    assert np.array_equal(a.columns["q0_offset"][15:], offsets)
    assert np.array_equal(a.columns["speed"][5:10], speeds)
    assert a.columns["sample"][:10].tolist() == list(range(5)) * 2
    c = sweep.expand(sweep.load({**spec, "sweep": {**spec["sweep"], "seed": 12}}))
    assert not np.array_equal(c.columns["speed"], a.columns["speed"])


def test_montecarlo_spec_draws_its_initial_conditions():
    plan = sweep.expand(sweep.load(montecarlo.spec(n=7, seed=5)))
    q0, qd0 = montecarlo.draw_initial_conditions(7, 5)
    q_des0 = foptsmc.model.paper_trajectory(0.0)[0]
    assert np.array_equal(q_des0 + plan.columns["q0_offset"][:7], q0)
    assert np.array_equal(plan.columns["qd0"][7:], qd0)


# --- running -------------------------------------------------------------------------------
def test_rows_hold_inputs_and_metrics():
    out = engine.execute(sweep.load(small()), workers=0, progress=False)
    t = out.table.to_pydict()
    assert out.table.num_rows == 16 and t["run"] == list(range(16))
    assert t["controller"][:8] == ["fop"] * 8 and t["kind"][8:] == ["baseline"] * 8
    assert t["T1"][0] == pytest.approx(0.2) and t["T2"][0] == pytest.approx(0.25)
    assert np.isnan(t["bound"][8])
    # row 3: error size 0.2 along (-1, -1, -1), speed 1 along (1, 1, 1)
    q_des0 = foptsmc.Trajectory.paper().evaluate(0.0)[0]
    assert [t[f"q0_{j}"][3] for j in range(3)] == (q_des0 - 0.2).tolist()
    assert [t[f"qd0_{j}"][3] for j in range(3)] == [1.0] * 3
    # the same run outside the sweep gives the same metrics, exactly
    params = foptsmc.gains_for_settling_time(0.2, 0.25)
    r = foptsmc.simulate("foptsmc", t_final=0.5, dt=1e-4, q0=q_des0 - 0.2, qd0=np.ones(3),
                         params=params)
    ts = foptsmc.metrics.settling_time(r.t, r.e, 1e-3)
    assert t["settling_time"][3] == ts and t["settled_within_bound"][3] == (ts <= 0.45)
    assert t["peak_abs_tau"][3] == np.abs(r.tau).max()
    assert t["rms_tau_1"][3] == np.sqrt(np.mean(r.tau ** 2, axis=0))[1]
    assert t["total_variation_tau_2"][3] == np.abs(np.diff(r.tau, axis=0)).sum(axis=0)[2]
    assert t["max_abs_e_after_bound"][3] == np.abs(r.e[r.t >= t["bound"][3]]).max()
    assert not any(t["diverged"]) and not any(t["error"])
    if getattr(r, "saturation", None) is None:
        assert np.isnan(t["saturation"]).all()


def test_failed_runs_are_rows_not_crashes():
    # dt = 0.25 s cannot be used with t_final 0.5 s? It can; an RK4 step of a stiff law
    # diverges -> the C loop reports non-finite values: the row says so.
    spec = small(run={"t_final": 0.5, "dt": 0.05}, axes={"error_size": [1.5]})
    t = engine.execute(sweep.load(spec), workers=0, progress=False).table.to_pydict()
    assert len(t["run"]) == 2
    for i in range(2):
        if t["error"][i]:
            assert t["diverged"][i] and np.isnan(t["settling_time"][i])


def test_future_options_are_passed_through(monkeypatch):
    """Every option axis reaches simulate() in the run's foptsmc.LoopOptions (checked with a
    stand-in that records them and runs the real one)."""
    seen = []
    real = foptsmc.simulate

    def newer(controller="foptsmc", q0=None, qd0=None, params=None, robot=None,
              trajectory=None, options=None):
        assert isinstance(options, foptsmc.LoopOptions)
        seen.append({"torque_limit": options.torque_limit,
                     "disturbance_scale": options.disturbance_scale,
                     "noise_std": options.noise_std, "seed": options.seed})
        return real(controller, q0=q0, qd0=qd0, params=params, robot=robot,
                    trajectory=trajectory, t_final=options.t_final, dt=options.dt)

    monkeypatch.setattr(sweep_run, "simulate", newer)
    spec = small(run={"t_final": 0.2, "dt": 1e-4, "torque_limit": "robot"},
                 axes={"torque_limit_scale": [0.5, 1.0], "disturbance_scale": [2.0],
                       "noise_std": [[1e-4, 1e-3]]})
    t = engine.execute(sweep.load(spec), workers=0, progress=False).table.to_pydict()
    limit = np.array(foptsmc.Robot.puma560().torque_limit)
    assert np.array_equal(seen[0]["torque_limit"], 0.5 * limit)
    assert np.array_equal(seen[1]["torque_limit"], limit)
    assert seen[0]["disturbance_scale"] == 2.0 and seen[0]["noise_std"] == (1e-4, 1e-3)
    assert [s["seed"] for s in seen] == t["seed"] and len(set(t["seed"])) == 4
    assert t["torque_limit_0"] == [0.5 * limit[0], limit[0]] * 2
    assert t["seed"] == [sweep_run.run_seed(0, i) for i in range(4)]


def test_store_resumes_and_refuses_another_spec(tmp_path):
    spec = sweep.load(small())
    out = tmp_path / "sweep"
    first = engine.execute(spec, out=out, workers=0, progress=False)
    assert first.stats["batches_run"] == 6
    files = sorted((out / "batches").glob("batch-*.parquet"))
    assert len(files) == 6
    # an interruption: batch 4 and the merged file missing, a half-written temp file left
    files[4].unlink()
    (out / "results.parquet").unlink()
    (out / "batches" / ".batch-000004.parquet.tmp").write_bytes(b"half")
    again = engine.execute(spec, out=out, workers=0, progress=False)
    assert again.stats["batches_run"] == 1 and again.stats["batches_skipped"] == 5
    assert again.stats["runs_run"] == 3
    assert_rows_identical(first.table, again.table)
    assert_rows_identical(first.table, pq.read_table(out / "results.parquet"))
    with pytest.raises(SweepError, match="holds the results of another sweep spec"):
        engine.execute(sweep.load(small(run={"t_final": 0.4})), out=out, workers=0,
                       progress=False)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "mine.txt").write_text("x")
    with pytest.raises(SweepError, match="is not empty and holds no sweep"):
        engine.execute(spec, out=tmp_path / "other", workers=0, progress=False)


def test_same_rows_with_1_and_2_workers_and_in_process():
    """The rows do not depend on the number of workers or the order batches finish in."""
    spec = sweep.load(small(sweep={"name": "small", "batch_size": 2}))
    local = engine.execute(spec, workers=0, progress=False)
    one = engine.execute(spec, workers=1, progress=False)
    two = engine.execute(spec, workers=2, progress=False)
    assert one.stats["workers"] == 1 and two.stats["workers"] == 2
    assert_rows_identical(local.table, one.table)
    assert_rows_identical(local.table, two.table)


def test_montecarlo_on_workers_equals_in_process():
    a = montecarlo.run(n=2, seed=3, t_final=3.0, progress=False)
    b = montecarlo.run(n=2, seed=3, t_final=3.0, progress=False, workers=2)
    assert a == b


def _exe(name: str) -> str:
    path = pathlib.Path(sys.executable).parent / name
    return str(path) if path.exists() else name


def test_sweep_through_a_real_dask_scheduler_and_worker(tmp_path):
    """`dask scheduler` and `dask worker` as separate processes; `foptsmc sweep
    --scheduler` runs the sweep on them."""
    sched_file = tmp_path / "scheduler.json"
    procs = []
    try:
        procs.append(subprocess.Popen(
            [_exe("dask"), "scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(sched_file)],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.monotonic() + 30
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert sched_file.exists(), "dask scheduler did not start"
        import json
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen(
            [_exe("dask"), "worker", address, "--nworkers", "1", "--nthreads", "1",
             "--no-dashboard", "--local-directory", str(tmp_path / "w")],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        spec_path = tmp_path / "s.toml"
        spec_path.write_text("""
[sweep]
name = "remote"
batch_size = 2
[run]
t_final = 0.5
[[controllers]]
kind = "foptsmc"
[axes]
error_size = [0.1, 0.3, 0.5]
""")
        out = tmp_path / "out"
        done = subprocess.run([_exe("foptsmc"), "sweep", str(spec_path), "--out", str(out),
                               "--scheduler", address], capture_output=True, text=True,
                              timeout=120)
        assert done.returncode == 0, done.stderr
        assert f"on {address}" in done.stdout
        remote = pq.read_table(out / "results.parquet")
        local = engine.execute(sweep.load(spec_path), workers=0, progress=False).table
        assert remote.num_rows == 3
        assert_rows_identical(local, remote)
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


# --- the command line ----------------------------------------------------------------------
def test_cli_sweep_writes_results_summary_and_map(tmp_path, capsys):
    spec_path = tmp_path / "s.toml"
    spec_path.write_text("""
[sweep]
name = "cli"
batch_size = 4
[run]
t_final = 0.5
[[controllers]]
kind = "foptsmc"
T1 = 0.2
T2 = 0.25
[[controllers]]
kind = "baseline"
[axes]
error_size = [0.1, 0.4]
speed = [0.0, 1.0]
""")
    out = tmp_path / "out"
    rc = cli.main(["sweep", str(spec_path), "--out", str(out), "--in-process"])
    text = capsys.readouterr()
    assert rc == 0 and text.err == ""
    assert "8 runs (2 batches; 0 already done) in this process" in text.out
    for name in ("results.parquet", "summary.json", "summary.md", "spec.json",
                 "map_settling_time_error_size_speed.png"):
        assert (out / name).is_file(), name
    assert "| foptsmc | 4 | 0 / 0 | 0.45 |" in (out / "summary.md").read_text()
    rc = cli.main(["sweep", str(spec_path), "--out", str(out), "--in-process"])
    assert rc == 0 and "all 2 batches of 8 runs were already in" in capsys.readouterr().out


def test_cli_sweep_errors(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[controllers]]\nkind = "foptsmc"\n[axes]\nerror_size = {linspace = [0, 1]}\n')
    assert cli.main(["sweep", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("foptsmc: error: sweep spec: axes.error_size.linspace: needs")
    assert cli.main(["sweep", str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert cli.main(["sweep", str(bad), "--out", str(tmp_path / "o"), "--scheduler",
                     "tcp://127.0.0.1:1", "--workers", "2"]) == 2
    assert "--scheduler uses the cluster's workers" in capsys.readouterr().err


def test_summary_of_rows():
    spec = sweep.load(small())
    out = engine.execute(spec, workers=0, progress=False)
    s = report.summary(out.table, spec)
    assert s["fop"]["runs"] == 8 and s["fop"]["bound_s"] == [pytest.approx(0.45)]
    assert s["base"]["fraction_settled_within_bound"] is None
    assert "| fop | 8 | 0 / 0 |" in report.markdown(s, out.stats, 1e-3)


STUDIES = sorted((pathlib.Path(__file__).resolve().parent.parent / "studies").glob("*.toml"))


@pytest.mark.parametrize("path", STUDIES, ids=[p.stem for p in STUDIES])
def test_published_studies_are_valid_specs(path):
    """The studies load -- or, needing simulate(torque_limit=...), are refused for that
    reason only (until the options of issue 9 are in)."""
    if "torque_limit" in path.read_text() and "torque_limit" not in SIM_OPTIONS:
        with pytest.raises(sweep.SpecError, match="option torque_limit needs a foptsmc with"):
            sweep.load(path)
        return
    if "[plant]" in path.read_text():  # a MuJoCo plant: needs the mujoco extra
        pytest.importorskip("mujoco", reason="the MuJoCo plant needs the mujoco extra")
    plan = sweep.expand(sweep.load(path))
    # The PUMA maps have >= 100 runs; the MuJoCo robustness map is the 4 x 4 friction x
    # payload grid of issue 20 for two laws (32 runs), all of it.
    assert plan.runs >= {"panda_mujoco_robustness_map": 32}.get(path.stem, 100)


def test_saturation_from_a_result_that_reports_it():
    assert np.isnan(sweep_run._saturation(None, 3)).all()
    assert sweep_run._saturation([0.0, 0.5, 1.0], 3).tolist() == [0.0, 0.5, 1.0]
    flags = np.array([[True, False, False], [True, True, False]])
    assert sweep_run._saturation(flags, 3).tolist() == [1.0, 0.5, 0.0]
    with pytest.raises(ValueError, match="saturation has shape"):
        sweep_run._saturation([0.1, 0.2], 3)


def test_interrupted_cli_sweep_resumes(tmp_path):
    """Ctrl-C (SIGINT) stops `foptsmc sweep` with status 130, finished batches kept; the
    same command then runs only the rest."""
    import signal
    spec_path = tmp_path / "s.toml"
    spec_path.write_text("""
[sweep]
batch_size = 1
[run]
t_final = 1.0
[[controllers]]
kind = "foptsmc"
[axes]
error_size = { linspace = [0.1, 1.0, 40] }
""")
    out = tmp_path / "out"
    cmd = [_exe("foptsmc"), "sweep", str(spec_path), "--out", str(out), "--in-process"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not list((out / "batches").glob("batch-*.parquet")):
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted;" in err and "rerun the same command to resume" in err
    kept = len(list((out / "batches").glob("batch-*.parquet")))
    assert 1 <= kept < 40
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"({40 - kept} batches; {kept} already done)" in done.stdout
    assert pq.read_table(out / "results.parquet").num_rows == 40


def test_log_every_is_not_a_sweep_option():
    from foptsmc.sweep import spec as sweep_spec
    raw = {"sweep": {"name": "x"}, "run": {"log_every": 10, "t_final": 0.1},
           "controllers": [{"label": "f", "kind": "foptsmc"}]}
    with pytest.raises(Exception, match="run.log_every"):
        sweep_spec.load(raw)
