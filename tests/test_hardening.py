"""Every output checked (issue "Hardening", item 1): finite inputs whose results overflow
fail with FoptsmcError and leave the object's state as it was; nothing returns Inf or NaN
as a success.  Each case is a reproducer from the issue."""
from __future__ import annotations

import numpy as np
import pytest

import foptsmc
from foptsmc import model


@pytest.mark.parametrize("method", ["soe", "gl"])
def test_fractional_overflow_is_an_error_and_commits_nothing(method):
    d = foptsmc.FractionalDerivative(1.5, 1e-4, method=method)
    d.step(1.0)
    with pytest.raises(foptsmc.FoptsmcError, match="overflows"):
        d.step(1e308)
    values = np.array([d.step(1.0) for _ in range(200)])
    assert np.all(np.isfinite(values)), "valid samples after the rejected one stay finite"


def test_fractional_dt_overflow_refused_at_create():
    with pytest.raises(foptsmc.InvalidInputError, match="overflows"):
        foptsmc.FractionalDerivative(0.99, 1e-320, method="gl")


def test_model_outputs_are_checked():
    # M(q) needs sin and cos of q2 and q3 only (q2 + q3 by the angle-sum identities): it is
    # finite for every finite q.  The trajectory and h = C qd + G can overflow.
    assert np.all(np.isfinite(model.mass_matrix([0, 1.79e308, 1.79e308])))
    with pytest.raises(foptsmc.FoptsmcError, match="not finite"):
        model.paper_trajectory(1.79e308)
    with pytest.raises(foptsmc.FoptsmcError, match="not finite"):
        foptsmc.Robot.puma560().bias([0, 0, 0], [1e200, 1e200, 1e200])


@pytest.mark.parametrize("field,value", [("a1", 2.9961552247705263e307), ("b2", 1e308),
                                         ("mu", 5e-324)])
def test_predefined_time_bound_not_representable(field, value):
    """Found by a long hypothesis run: a1 a2 overflowing made T1 = 0, returned as a bound."""
    p = foptsmc.FoPtSMCParams(**{field: value})
    with pytest.raises(foptsmc.FoptsmcError, match="not representable"):
        foptsmc.predefined_time_bound(p)
