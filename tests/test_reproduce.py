"""``foptsmc reproduce`` and ``foptsmc montecarlo`` on shortened runs: every promised file
is written, and the table's numbers equal values recomputed here from the saved data."""
from __future__ import annotations

import json

import numpy as np
import pytest

import foptsmc
from foptsmc import cli, montecarlo


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    assert cli.main(["reproduce", "--out", str(out), "--t-final", "3.5"]) == 0
    return out


def test_every_file_is_written(reproduced):
    for name in ("fig2_position_tracking.png", "fig3_tracking_error.png",
                 "fig4_control_torque.png", "reproduce_data.npz", "metrics.md",
                 "metrics.json"):
        path = reproduced / name
        assert path.is_file() and path.stat().st_size > 0, name
    assert (reproduced / "fig2_position_tracking.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _settling(t, e, band):
    """Independent recomputation: scan backwards for the last sample outside the band."""
    err = np.max(np.abs(e), axis=1)
    for k in range(len(t) - 1, -1, -1):
        if err[k] >= band:
            return None if k == len(t) - 1 else float(t[k + 1])
    return 0.0


def test_table_matches_saved_data(reproduced):
    data = np.load(reproduced / "reproduce_data.npz")
    table = json.loads((reproduced / "metrics.json").read_text())
    dt, bound = table["dt"], table["T1"] + table["T2"]
    assert set(table["controllers"]) == {"foptsmc", "baseline", "baseline_matched",
                                         "computed_torque", "super_twisting",
                                         "super_twisting_layer"}
    t = data["t"]
    for name, row in table["controllers"].items():
        e, tau = data[f"{name}__e"], data[f"{name}__tau"]
        np.testing.assert_array_equal(e, data[f"{name}__q"] - data[f"{name}__q_des"])
        np.testing.assert_allclose(row["iae"], [np.abs(e[:, i]).sum() * dt for i in range(3)],
                                   rtol=1e-12)
        np.testing.assert_allclose(row["ise"], [(e[:, i] ** 2).sum() * dt for i in range(3)],
                                   rtol=1e-12)
        np.testing.assert_allclose(row["peak_abs_tau"], [abs(tau[:, i]).max() for i in range(3)],
                                   rtol=0)
        np.testing.assert_allclose(row["rms_tau"],
                                   [np.sqrt((tau[:, i] ** 2).mean()) for i in range(3)],
                                   rtol=1e-12)
        np.testing.assert_allclose(row["total_variation_tau"],
                                   [np.abs(np.diff(tau[:, i])).sum() for i in range(3)],
                                   rtol=1e-12)
        assert row["max_abs_e_after_bound"] == pytest.approx(np.abs(e[t >= bound]).max(), rel=0)
        assert row["settling_time_1e-3"] == _settling(t, e, 1e-3)
        assert row["settling_time_1e-6"] == _settling(t, e, 1e-6)
    md = (reproduced / "metrics.md").read_text()
    assert f"{table['T1'] + table['T2']:.4f}" in md
    peak = table["controllers"]["foptsmc"]["peak_abs_tau"]
    assert f"{peak[1]:.1f}" in md


def test_matched_baseline_has_similar_peak_torque(reproduced):
    rows = json.loads((reproduced / "metrics.json").read_text())["controllers"]
    target = max(rows["foptsmc"]["peak_abs_tau"])
    assert max(rows["baseline_matched"]["peak_abs_tau"]) == pytest.approx(target, rel=0.02)
    # computed torque is matched the same way (kd = 2 sqrt(kp)).
    assert max(rows["computed_torque"]["peak_abs_tau"]) == pytest.approx(target, rel=0.02)
    p = rows["computed_torque"]["params"]
    assert p["kd"] == pytest.approx(2 * np.sqrt(p["kp"]), rel=1e-12)


def test_montecarlo_foptsmc_within_its_bound(tmp_path):
    report = montecarlo.run(n=6, seed=2026, t_final=4.0, progress=False)
    files = montecarlo.write(report, tmp_path)
    assert all(p.is_file() for p in files)
    s = report["summary"]["foptsmc"]
    assert s["fraction_inside_band_after_bound"] == 1.0
    assert s["failed_runs"] == 0
    assert max(report["runs"]["foptsmc"]["settling_time"]) <= report["bound"]
    # Initial conditions as stated: within +-1.5 rad of x_d(0), velocities within +-2 rad/s.
    q0 = np.array(report["initial_conditions"]["q0"])
    assert np.all(np.abs(q0 - foptsmc.model.paper_trajectory(0.0)[0]) <= 1.5)
    assert np.all(np.abs(np.array(report["initial_conditions"]["qd0"])) <= 2.0)
    again = montecarlo.run(n=6, seed=2026, t_final=4.0, progress=False)
    assert again["runs"] == report["runs"]
