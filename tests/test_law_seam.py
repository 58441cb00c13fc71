"""The law seam from Python: the built-in laws and their tables (from C), the generic
Controller (law by name, params as a dict, set_params), and the Python reference running a
law from its CasADi functions."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc
from foptsmc.errors import InvalidInputError


def test_laws_lists_the_builtin_laws_with_their_tables():
    table = foptsmc.laws()
    assert list(table)[:2] == ["foptsmc", "baseline"]
    rows = {r.name: r for r in table["foptsmc"]["params"]}
    assert rows["alpha"].order and rows["alpha"].default == 0.01
    assert rows["phi1"].lower_closed and not rows["a1"].lower_closed
    assert table["foptsmc"]["channels"] == 3 and table["foptsmc"]["state"] == 0
    assert table["baseline"]["state"] == 3  # the adaptive gain, one per joint
    g1 = {r.name: r for r in table["baseline"]["params"]}["g1"]
    assert g1.greater_than == "g2"
    # The typed classes' defaults are the tables'.
    p = foptsmc.FoPtSMCParams()
    assert all(getattr(p, name) == r.default for name, r in rows.items())


def test_params_as_a_dict_and_set_params():
    ctl = foptsmc.Controller(law="foptsmc", params={"b1": 40.0})
    assert isinstance(ctl.params, foptsmc.FoPtSMCParams) and ctl.params.b1 == 40.0
    twin = foptsmc.Controller(params=foptsmc.FoPtSMCParams(b1=40.0))
    traj = foptsmc.Trajectory.paper()
    q, qd = np.array([-0.2, -0.2, -0.2]), np.zeros(3)
    for k in range(50):
        np.testing.assert_array_equal(ctl.step(k * 1e-4, q, qd), twin.step(k * 1e-4, q, qd))
    # A refused change raises and changes nothing.
    with pytest.raises(InvalidInputError, match="b2"):
        ctl.set_params(b1=50.0, b2=-1.0)
    assert ctl.params.b1 == 40.0
    with pytest.raises(InvalidInputError, match="fractional order is fixed"):
        ctl.set_params(alpha=0.5)
    with pytest.raises(InvalidInputError, match="no parameter 'zeta'"):
        ctl.set_params({"zeta": 1.0})
    np.testing.assert_array_equal(ctl.step(0.005, q, qd), twin.step(0.005, q, qd))
    # An accepted change keeps the memory: equal to a twin changed at the same step.
    ctl.set_params(b1=60.0)
    twin.set_params(foptsmc.FoPtSMCParams(b1=60.0))
    assert ctl.params.b1 == 60.0
    np.testing.assert_array_equal(ctl.step(0.0051, q, qd), twin.step(0.0051, q, qd))
    del traj


def test_baseline_state_is_exposed_and_kept():
    ctl = foptsmc.Controller(controller="baseline")
    assert np.array_equal(ctl.state, np.zeros(3))
    for k in range(20):
        ctl.step(k * 1e-4, [-0.2, -0.2, -0.2], [0, 0, 0])
    khat = ctl.state
    assert np.all(khat > 0)
    ctl.set_params(kappa0=0.7)
    np.testing.assert_array_equal(ctl.state, khat)
    ctl.reset()
    assert np.array_equal(ctl.state, np.zeros(3))


def test_unknown_law_is_named():
    with pytest.raises(InvalidInputError, match="must be one of"):
        foptsmc.Controller(law="no_such_law")
