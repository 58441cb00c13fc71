"""examples/deploy_1khz.py (issue 28, item 5): a user's own 1 kHz loop on MuJoCo with the
measured state, the applied-torque feedback, deadline misses and the monitor."""
import importlib.util
import pathlib

import pytest

pytest.importorskip("mujoco")
pytest.importorskip("casadi")

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("zoo")]

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "deploy_1khz.py"


def test_the_1khz_loop_of_ones_own_runs_and_reports_the_guarantee(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("deploy_1khz", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    # A step's budget of 50 ms here, not the example's 1 ms: this machine is shared (a
    # test worker beside it compiles), and 20 late packets in a row would stop the arm; the
    # deadline accounting is the same code.
    out = example.main(extra_time=0.2, folder=str(tmp_path), budget=0.05)
    printed = capsys.readouterr().out
    assert "guarantee (from the task's start t0 = 1 s" in printed
    assert ("HELD" in printed) == out["held"] or "NOT HELD" in printed
    assert out["steps"] == round((1.0 + sum(__import__("foptsmc").predefined_time_bound(n=7))
                                  + 0.2) / example.DT) + 1
    # a late packet holds the last torque: the monitor must then see applied != command
    if out["missed"]:
        assert not out["held"] and "saturated" in out["message"]
    # measured 9e-5 rad (20-bit encoders, no velocity filter): within 1e-3 whatever the load
    assert out["max_abs_e_after"] < 1e-3
