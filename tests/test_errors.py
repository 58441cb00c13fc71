"""Bad input gets a clear error naming what was wrong; nothing crashes or goes on silently."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc


@pytest.mark.parametrize("field,value,match", [
    ("a1", 0.0, "a1"), ("a2", -1.0, "a2"), ("a3", 0.0, "a3"), ("b1", -3.0, "b1"),
    ("b2", 0.0, "b2"), ("eta", 0.0, "eta"), ("eta", 1.0, "eta"), ("mu", 1.5, "mu"),
    ("alpha", 0.0, "alpha"), ("alpha", 1.0, "alpha"), ("phi1", -0.1, "phi1"),
    ("phi3", -1.0, "phi3"), ("e_min", -1e-9, "e_min"), ("a1", float("nan"), "a1"),
    ("b1", float("inf"), "b1"), ("eta", "0.3", "eta"), ("mu", None, "mu"),
])
def test_invalid_params(field, value, match):
    with pytest.raises(ValueError, match=match):
        foptsmc.FoPtSMCParams(**{field: value})


def test_params_are_validated_by_the_c_library_message():
    with pytest.raises(foptsmc.InvalidInputError, match=r"eta = 1\.2 must lie in \(0, 1\)"):
        foptsmc.FoPtSMCParams(eta=1.2)


@pytest.mark.parametrize("dt", [0.0, -1e-4, float("nan"), float("inf"), "x"])
def test_invalid_dt(dt):
    with pytest.raises(ValueError, match="dt"):
        foptsmc.Controller(dt=dt)
    with pytest.raises(ValueError, match="dt"):
        foptsmc.simulate(t_final=0.01, dt=dt)


def test_controller_bad_states():
    ctl = foptsmc.Controller()
    good = dict(q=[0.1, 0.2, 0.3], qd=[0, 0, 0])
    with pytest.raises(ValueError, match="q contains NaN or Inf"):
        ctl.step(0.0, [np.nan, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="qd contains NaN or Inf"):
        ctl.step(0.0, good["q"], [0, np.inf, 0])
    with pytest.raises(ValueError, match="qdd_des contains NaN or Inf"):
        ctl.step(0.0, good["q"], good["qd"], [0, 0, 0], [0, 0, 0], [0, -np.inf, 0])
    with pytest.raises(ValueError, match=r"q must have shape \(3,\)"):
        ctl.step(0.0, [0.1, 0.2], good["qd"])
    with pytest.raises(ValueError, match=r"qd must have shape \(3,\)"):
        ctl.step(0.0, good["q"], np.zeros((3, 1)))
    with pytest.raises(ValueError, match="t = nan"):
        ctl.step(float("nan"), good["q"], good["qd"])
    # None of the rejected calls advanced the controller: it equals a fresh one.
    fresh = foptsmc.Controller()
    np.testing.assert_array_equal(ctl.step(0.0, **good), fresh.step(0.0, **good))


def test_simulate_bad_arguments():
    with pytest.raises(ValueError, match="backend"):
        foptsmc.simulate(backend="matlab", t_final=0.01)
    with pytest.raises(ValueError, match="controller"):
        foptsmc.simulate(controller="pid", t_final=0.01)
    with pytest.raises(ValueError, match="q0"):
        foptsmc.simulate(t_final=0.01, q0=(0, np.nan, 0))
    with pytest.raises(ValueError, match="qd0"):
        foptsmc.simulate(t_final=0.01, qd0=(0, 0))
    with pytest.raises(ValueError, match="t_final"):
        foptsmc.simulate(t_final=-1.0)
    with pytest.raises(ValueError, match="substeps"):
        foptsmc.simulate(t_final=0.01, substeps=0)
    with pytest.raises(ValueError, match="params"):
        foptsmc.simulate(t_final=0.01, params={"a1": 1})


def test_divergent_run_reports_numeric_error():
    """An initial state the arm cannot follow ends in a clear error, not in NaNs."""
    with pytest.raises(foptsmc.FoptsmcError) as info:
        foptsmc.simulate(t_final=1.0, qd0=(1e150, 0, 0))
    assert "not finite" in str(info.value)
