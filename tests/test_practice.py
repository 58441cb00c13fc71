"""The practice section of `foptsmc reproduce` (foptsmc.practice) on a reduced run, its
metrics on signals with known answers, and the new `foptsmc run` flags."""
from __future__ import annotations

import json

import numpy as np
import pytest

import foptsmc
from foptsmc import cli, practice, reproduce
from foptsmc.metrics import settling_time

SMALL = dict(t_final=4.0, sizes=(0.2, 3.0), speeds=(0.0, 50.0),
             patterns=((-1, -1, -1), (1, 1, 1)), dts=(1e-3, 1e-4))


@pytest.fixture(scope="module")
def report():
    return practice.run(**SMALL)


@pytest.fixture(scope="module")
def written(report, tmp_path_factory):
    out = tmp_path_factory.mktemp("practice")
    return out, practice.write(report, out)


def test_chattering_metrics_on_a_known_signal():
    dt = 1e-4
    t = np.arange(0, 10 + dt / 2, dt)
    k = np.arange(t.size)
    # a slow sine plus a +-1 square wave of period 2 samples: high-frequency rms 1,
    # total variation per s = 2 / dt (plus the sine's, 4 per period of 2 s ... small)
    tau = np.zeros((t.size, 3))
    tau[:, 1] = 5 * np.sin(np.pi * t) + np.where(k % 2 == 0, 1.0, -1.0)
    e = np.zeros((t.size, 3))
    e[t >= 3, 0] = 1e-5
    m = practice.chattering_metrics(t, e, tau, dt, 3.0)
    assert m["moving_mean_samples"] == 100
    assert m["hf_rms"] == pytest.approx(1.0, rel=1e-3)
    assert m["tv_per_s"] == pytest.approx(2 / dt, rel=2e-3)
    assert m["error_band"] == 1e-5


def test_limits_study_reports_every_run(report):
    lim = report["limits"]
    assert len(lim["rows"]) == 2 * 2 * 2
    for row in lim["rows"]:
        assert row["settled"] + row["not_settled"] + row["diverged"] == row["runs"] == 2
        assert len(row["details"]) == 2
    by = {(r["error"], r["speed"], r["limits"]): r for r in lim["rows"]}
    for e in (0.2, 3.0):
        for v in (0.0, 50.0):
            free, cap = by[(e, v, "none")], by[(e, v, "robot")]
            assert free["settled"] == 2                        # the paper's law, unlimited
            assert free["settling_max"] < report["bound"]
            assert cap["saturation_joint_max"] > 0              # the limits are reached
            for f, c in zip(free["details"], cap["details"]):
                if c["settling_time"] is not None:              # limited settles later
                    assert c["settling_time"] >= f["settling_time"]
    # from the paper's initial condition the clipped run settles, within T1 + T2, and the
    # report's settling time is what an independent run of that case gives (the number
    # itself is the study's result: docs/results.md, not a constant of this test)
    paper = by[(0.2, 0.0, "robot")]["details"][0]
    assert paper["pattern"] == [-1, -1, -1]
    assert paper["settling_time"] is not None and paper["settling_time"] < report["bound"]
    robot = foptsmc.Robot.puma560()
    q0 = robot.default_trajectory().evaluate(0.0)[0] - 0.2
    again = foptsmc.simulate(t_final=lim["t_final"], dt=lim["dt"], q0=q0, qd0=np.zeros(3),
                             torque_limit=np.array(robot.torque_limit))
    assert settling_time(again.t, again.e, lim["band"]) == paper["settling_time"]
    # ... and at 50 rad/s it stays saturated: never settles
    assert by[(0.2, 50.0, "robot")]["not_settled"] == 2
    assert by[(0.2, 50.0, "robot")]["saturation_joint_max"] > 0.9


def test_boundary_layer_study_trade_off(report):
    bl = report["boundary_layers"]
    assert bl["window"] == [3.0, 4.0] and bl["joint"] == 2
    rows = bl["rows"]
    for r in rows:
        assert r["status"] == "ok"
        for key in ("error_band", "tv_per_s", "hf_rms", "settling_time"):
            assert r[key] is not None and np.isfinite(r[key]), (r["label"], key)
    layers = {(r["boundary_layer"], r["error_layer"]): r for r in rows
              if r["group"] == "layers"}
    tv = [layers[(phi, 0.0)]["tv_per_s"] for phi in practice.PHIS]
    hf = [layers[(phi, 0.0)]["hf_rms"] for phi in practice.PHIS]
    band = [layers[(phi, 0.0)]["error_band"] for phi in practice.PHIS[1:]]
    assert all(a > b for a, b in zip(tv, tv[1:])), tv
    assert all(a > b for a, b in zip(hf, hf[1:])), hf
    assert all(a < b for a, b in zip(band, band[1:])), band
    # smoothing sign(e) too removes the D^(1+alpha) impulses: orders of magnitude less
    for phi in practice.PHIS[1:]:
        assert layers[(phi, 1e-4)]["tv_per_s"] < 1e-2 * layers[(phi, 0.0)]["tv_per_s"]
    # the paper's law: a 10x shorter period, about 10x the total variation per second
    by_dt = {r["dt"]: r for r in rows if r["group"] == "dt"}
    assert by_dt[1e-4]["tv_per_s"] > 5 * by_dt[1e-3]["tv_per_s"]
    assert by_dt[1e-4]["error_band"] < 1e-1 * by_dt[1e-3]["error_band"]
    assert by_dt[1e-4]["tv_per_s"] == layers[(0.0, 0.0)]["tv_per_s"]  # one run, both rows


def test_threads_change_no_number():
    small = dict(t_final=0.6, sizes=(0.5, 3.0), speeds=(10.0,), patterns=((1, -1, 1),),
                 dts=(1e-3, 1e-4), phis=(0.0, 1e-2), error_layers=(0.0, 1e-4))

    def strip(rep):
        rep = json.loads(json.dumps(rep))
        rep.pop("wall_s"), rep.pop("workers")
        for r in rep["boundary_layers"]["rows"]:
            r.pop("wall_s", None)
        return rep

    assert strip(practice.run(workers=1, **small)) == strip(practice.run(workers=2, **small))


def test_files_written_and_table_from_the_json(written):
    out, files = written
    names = {p.name for p in files}
    assert names == {"practice.md", "practice.json", "practice_torque_limits.png",
                     "practice_boundary_layer.png"}
    for p in files:
        assert p.is_file() and p.stat().st_size > 0
    assert (out / "practice_torque_limits.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((out / "practice.json").read_text())
    md = (out / "practice.md").read_text()
    assert f"T1 + T2 = {data['bound']:.4f} s" in md
    for r in data["boundary_layers"]["rows"]:
        assert f"{r['tv_per_s']:.2e}" in md and f"{r['error_band']:.2e}" in md
    assert "not settled by 4 s" in md


def test_reproduce_practice_option_leaves_the_paper_outputs_unchanged(tmp_path):
    small = {k: v for k, v in SMALL.items() if k != "t_final"}
    small.update(sizes=(0.2,), speeds=(0.0,), patterns=((-1, -1, -1),), dts=(1e-3,),
                 phis=(0.0, 1e-2), error_layers=(0.0,))
    a = reproduce.reproduce(out=tmp_path / "a", t_final=0.5, match=False)
    b = reproduce.reproduce(out=tmp_path / "b", t_final=0.5, match=False, practice=True,
                            practice_options=small)
    assert "practice" not in a and "practice" in b
    assert not (tmp_path / "a" / "practice.md").exists()
    assert (tmp_path / "b" / "practice.md").is_file()
    assert (tmp_path / "a" / "metrics.md").read_text() == (tmp_path / "b" / "metrics.md").read_text()
    assert a["table"] == b["table"]


def test_cli_reproduce_no_practice(tmp_path, capsys):
    assert cli.main(["reproduce", "--out", str(tmp_path), "--t-final", "0.3", "--no-match",
                     "--no-practice"]) == 0
    assert (tmp_path / "metrics.md").is_file() and not (tmp_path / "practice.md").exists()
    out = capsys.readouterr().out
    assert "Practice: where" not in out and "practice.md" not in out
    assert "then the practice section" not in out


# --- foptsmc run: the real-arm flags ------------------------------------------------------
def test_cli_run_scenario_flags(capsys):
    rc = cli.main(["run", "--t-final", "0.5", "--bench-cycles", "0", "--torque-limit", "robot",
                   "--boundary-layer", "1e-2", "--error-layer", "1e-4", "--disturbance-scale",
                   "2", "--noise-std", "1e-6", "1e-4", "--quantization", "1e-6", "--seed", "7",
                   "--log-every", "10"])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "torque limit 97.6 / 186.4 / 89.4 N m" in out
    assert "boundary layer 0.01, error layer 0.0001" in out and "seed 7" in out
    assert "5001 samples (501 logged)" in out
    sat = out.split("saturated fraction of samples:")[1].split("\n")[0].split()
    assert len(sat) == 3 and all(float(s.rstrip("%")) > 0 for s in sat)
    # the same numbers as the API
    run = foptsmc.simulate(t_final=0.5, torque_limit=foptsmc.Robot.puma560().torque_limit,
                           params=foptsmc.FoPtSMCParams(boundary_layer=1e-2, error_layer=1e-4),
                           disturbance_scale=2.0, noise_std=(1e-6, 1e-4), quantization=1e-6,
                           seed=7, log_every=10)
    assert [f"{100 * v:.2f}%" for v in run.saturation] == sat


def test_cli_run_torque_limit_values(capsys):
    assert cli.main(["run", "--t-final", "0.2", "--bench-cycles", "0", "--torque-limit",
                     "500"]) == 0
    out = capsys.readouterr().out
    assert "torque limit 500 / 500 / 500 N m" in out
    assert "peak |tau| (N m): 500.0  500.0" in out


@pytest.mark.parametrize("argv, match", [
    (["--torque-limit", "1", "2"], "--torque-limit"),
    (["--torque-limit", "-5"], "--torque-limit"),
    (["--torque-limit", "fast"], "--torque-limit"),
    (["--noise-std", "1", "2", "3"], "--noise-std"),
    (["--noise-std", "-1"], "--noise-std"),
    (["--boundary-layer", "-1"], "--boundary-layer"),
    (["--log-every", "0"], "--log-every"),
    (["--controller", "baseline", "--boundary-layer", "0.1"], "--boundary-layer"),
])
def test_cli_run_bad_scenario_flags(argv, match, capsys):
    try:
        rc = cli.main(["run", "--t-final", "0.1", "--bench-cycles", "0", *argv])
    except SystemExit as exc:  # argparse's own checks
        rc = exc.code
    assert rc == 2
    assert match in capsys.readouterr().err
