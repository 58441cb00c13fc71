"""Packaging: what ``import foptsmc`` loads, the wheel's tag and licence, the step's checks."""
from __future__ import annotations

import importlib.metadata
import json
import subprocess
import sys

import numpy as np
import pytest

import foptsmc
from foptsmc import _layout

HEAVY = ("casadi", "scipy", "matplotlib", "adam", "pinocchio", "tqdm")


def _modules_after(code: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", f"import json, sys\n{code}\nprint(json.dumps(sorted(sys.modules)))"],
        check=True, capture_output=True, text=True).stdout
    return set(json.loads(out.splitlines()[-1]))


def test_import_does_not_load_casadi_scipy_matplotlib():
    loaded = _modules_after("import foptsmc")
    for name in HEAVY:
        assert name not in loaded, f"import foptsmc imported {name}"
    assert not any(m.startswith("foptsmc.symbolic.") and m != "foptsmc.symbolic.bounds"
                   for m in loaded), sorted(m for m in loaded if "symbolic" in m)


def test_c_paths_do_not_load_casadi():
    """Parameters, the gains formula, a C simulation and a controller step stay casadi-free."""
    loaded = _modules_after(
        "import foptsmc\n"
        "p = foptsmc.gains_for_settling_time(1.0, 0.5)\n"
        "foptsmc.predefined_time_bound(p)\n"
        "run = foptsmc.simulate(t_final=0.01, params=p)\n"
        "foptsmc.Controller().step(0.0, [0.1, 0.2, 0.3], [0, 0, 0])\n"
        "foptsmc.Robot.puma560().mass_matrix([0, 0, 0])\n"
        "foptsmc.__version__")
    assert "casadi" not in loaded and "scipy" not in loaded


def test_casadi_loads_where_needed():
    robot = foptsmc.Robot.puma560()
    assert "mass" in robot.functions and robot.model.n == 3
    assert "casadi" in sys.modules


def test_layout_matches_symbolic():
    from foptsmc.symbolic import baseline_law, foptsmc_law, functions, scenario
    assert _layout.FOPTSMC_PARAM_NAMES == foptsmc_law.PARAM_NAMES
    assert _layout.BASELINE_PARAM_NAMES == baseline_law.PARAM_NAMES
    assert _layout.PLANT_PARAM_NAMES == functions.PLANT_PARAM_NAMES
    assert _layout.PAPER_Q0 == tuple(scenario.Q0)
    assert foptsmc_law.gains_for_settling_time is \
        __import__("foptsmc.symbolic.bounds", fromlist=["x"]).gains_for_settling_time


def test_wheel_tag_and_licence():
    dist = importlib.metadata.distribution("foptsmc")
    wheel = dist.read_text("WHEEL")
    direct = json.loads(dist.read_text("direct_url.json") or "{}")
    if direct.get("dir_info", {}).get("editable"):
        pytest.skip("editable install: its WHEEL describes the editable wheel")
    tags = [line.split(":", 1)[1].strip() for line in wheel.splitlines()
            if line.startswith("Tag:")]
    assert tags and all(t.startswith("py3-none-") for t in tags), tags
    assert "Root-Is-Purelib: false" in wheel  # a platform wheel: it holds libfoptsmc.so
    meta = dist.metadata
    # MIT (the project) and the licences of the shipped URDFs, whose texts are shipped too.
    # The shipped MJCF arms added the UR5e model's BSD-3-Clause.
    assert meta["License-Expression"] == "MIT AND BSD-2-Clause AND BSD-3-Clause AND Apache-2.0"
    files = meta.get_all("License-File") or []
    assert "LICENSE" in files, files
    assert any(f.endswith("LICENSE-example-robot-data") for f in files), files
    assert any(f.endswith("LICENSE-franka-description") for f in files), files
    licence = [f for f in dist.files if f.name == "LICENSE" and ".dist-info" in str(f)]
    assert licence, "the wheel's .dist-info has no LICENSE"
    text = licence[0].read_text()
    assert "MIT License" in text and "the foptsmc developers" in text


def test_extras():
    requires = importlib.metadata.requires("foptsmc")
    core = [r for r in requires if "extra ==" not in r]
    assert not any(r.startswith("matplotlib") for r in core)
    for extra in ("plots", "test"):
        assert any(r.startswith("matplotlib") and f'extra == "{extra}"' in r
                   for r in requires), extra


# --- Controller.step: strict but cheap input checks ---------------------------------------
@pytest.mark.parametrize("bad, what", [
    ("abc", "string"),
    (["0.1", "0.2", "0.3"], "strings"),
    (np.array(["1", "2", "3"]), "strings"),
    ([True, False, True], "boolean"),
    ([0.1, True, 0.0], "boolean"),
    (np.array([True, False, True]), "booleans"),
    (np.array([1j, 0, 0]), "complex"),
    ([1j, 0, 0], "complex"),
    (np.array([0.1, None, 0.3], dtype=object), "objects"),
    (np.zeros((3, 1)), r"shape \(3,\)"),
    (np.zeros((1, 3)), r"shape \(3,\)"),
    ([[0.1], [0.2], [0.3]], r"shape \(3,\)"),
    (np.zeros(4), r"shape \(3,\)"),
    (0.1, r"shape \(3,\)"),
    (None, "q_des"),
])
def test_step_rejects(bad, what):
    ctl = foptsmc.Controller()
    good = np.array([0.1, 0.2, 0.3])
    with pytest.raises(foptsmc.InvalidInputError, match=what):
        ctl.step(0.0, good, np.zeros(3), q_des=bad if bad is not None else object(),
                 qd_des=np.zeros(3), qdd_des=np.zeros(3))
    # Nothing advanced: the next step equals a fresh controller's.
    np.testing.assert_array_equal(ctl.step(0.0, good, np.zeros(3)),
                                  foptsmc.Controller().step(0.0, good, np.zeros(3)))


def test_step_accepts_real_inputs_alike():
    """float64 arrays, lists of floats / ints, int and float32 arrays, non-contiguous
    views: the same torque."""
    q = np.array([0.1, 0.2, 0.3])
    ref = foptsmc.Controller().step(0.0, q, np.zeros(3), q, np.zeros(3), np.zeros(3))
    strided = np.zeros((3, 2))
    strided[:, 0] = q
    for args in ((q, [0, 0, 0], [0.1, 0.2, 0.3], (0.0, 0, 0), np.zeros(3, dtype=np.int64)),
                 (strided[:, 0], np.zeros(3, np.float32), q.copy(), np.zeros(3), [0, 0, 0]),
                 (list(q), [np.float64(0)] * 3, q, np.zeros(3), np.zeros(3, np.int32))):
        tau = foptsmc.Controller().step(0.0, *args)
        np.testing.assert_array_equal(tau, ref)


def test_step_returns_a_new_array_and_names_nonfinite():
    ctl = foptsmc.Controller()
    a = ctl.step(0.0, [0.1, 0.2, 0.3], [0, 0, 0])
    b = ctl.step(1e-4, [0.1, 0.2, 0.3], [0, 0, 0])
    assert a is not b and not np.shares_memory(a, b)
    with pytest.raises(foptsmc.InvalidInputError, match="qd_des contains NaN or Inf"):
        ctl.step(0.0, [0.1, 0.2, 0.3], [0, 0, 0], [0, 0, 0], [np.nan, 0, 0], [0, 0, 0])


# The cost of Controller.step against a bare cffi call is measured by a benchmark, not
# asserted here (a timing on a shared machine is not a correctness check):
# scripts/bench_step.py writes build/bench_step.json; docs/packaging.md has its figures.
