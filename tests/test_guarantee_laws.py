"""The guarantee monitor for every FoPtSMC law (issue 20): ``foptsmc_tde`` and
``foptsmc_tde_hybrid`` share the paper's surface and reaching law, so their runs are
reported like ``foptsmc``'s; the other laws get None and a reason."""
import numpy as np
import pytest

import foptsmc
from foptsmc import guarantee

TDE = ("foptsmc_tde", "foptsmc_tde_hybrid")
OTHERS = ("baseline", "computed_torque", "super_twisting")


@pytest.mark.parametrize("law", TDE)
def test_tde_laws_are_monitored_like_the_paper_law(law):
    t1, t2 = foptsmc.predefined_time_bound()
    run = foptsmc.simulate(controller=law, t_final=t1 + t2 + 0.2)
    g = run.guarantee
    assert g is not None and run.guarantee_reason is None
    assert g.t_band == pytest.approx(t1 + t2) and g.t_sigma == pytest.approx(t2)
    assert g.held and all(g.band_held) and not any(g.diverged)
    # The C monitor against the verdict from the same run's full log (the Python side).
    assert g == guarantee.from_log(run, foptsmc.Robot.puma560(), run.params)


def test_tde_monitor_takes_the_laws_own_gains():
    """The bound is the one of the gains passed to the TDE law, not Table 1's."""
    run = foptsmc.simulate(controller="foptsmc_tde", t_final=0.5, params={"a1": 2.0, "b1": 3.0})
    t1, t2 = foptsmc.predefined_time_bound(foptsmc.FoPtSMCParams(a1=2.0, b1=3.0))
    assert run.guarantee.t_band == pytest.approx(t1 + t2)
    assert run.guarantee.t_band != pytest.approx(sum(foptsmc.predefined_time_bound()))


def test_tde_under_a_torque_limit_it_cannot_meet_is_reported_as_not_held():
    """The paper scenario's start asks the PUMA 560 for ~1200 N m; at 20 N m per joint the
    TDE law misses the band after T1 + T2 and the monitor says so."""
    t1, t2 = foptsmc.predefined_time_bound()
    run = foptsmc.simulate(controller="foptsmc_tde", t_final=t1 + t2 + 0.2, torque_limit=20.0)
    assert run.max_abs_error_after(t1 + t2) > 10 * guarantee.BAND
    assert not run.guarantee.held and not all(run.guarantee.band_held)


@pytest.mark.parametrize("law", TDE)
def test_chunked_loop_reports_the_same_verdict(law):
    t1, t2 = foptsmc.predefined_time_bound()
    whole = foptsmc.simulate(controller=law, t_final=t1 + t2 + 0.1)
    loop = foptsmc.Loop(controller=law, t_final=t1 + t2 + 0.1, log_every=100)
    while not loop.done:
        loop.advance(7000)
    assert loop.guarantee == whole.guarantee and loop.guarantee_reason is None


@pytest.mark.parametrize("law", OTHERS)
def test_other_laws_have_no_monitor_and_say_why(law):
    run = foptsmc.simulate(controller=law, t_final=0.05)
    assert run.guarantee is None
    assert run.guarantee_reason == guarantee.reason_none(law)
    assert "predefined" in run.guarantee_reason
    assert not guarantee.monitored(law)
    loop = foptsmc.Loop(controller=law, t_final=0.05)
    assert loop.guarantee is None and loop.guarantee_reason == run.guarantee_reason


def test_monitored_laws_and_surface_params():
    assert guarantee.MONITORED == ("foptsmc", "foptsmc_tde", "foptsmc_tde_hybrid")
    for law in guarantee.MONITORED:
        assert guarantee.monitored(law) and guarantee.reason_none(law) is None
        assert guarantee.monitored(foptsmc.Law.builtin(law))
    params = foptsmc.controller.checked_params("foptsmc_tde", {"alpha": 0.5, "m_bar": 1.0})
    s = guarantee.surface_params(params)
    assert isinstance(s, foptsmc.FoPtSMCParams)
    assert s.alpha == 0.5 and s.a1 == foptsmc.FoPtSMCParams().a1
    p = foptsmc.FoPtSMCParams(b2=2.0)
    assert guarantee.surface_params(p) is p


def test_python_reference_reports_the_tde_monitor_too():
    run = foptsmc.simulate(controller="foptsmc_tde", backend="python", t_final=0.02)
    assert run.guarantee is not None and run.guarantee.t_band == pytest.approx(
        sum(foptsmc.predefined_time_bound()))
    assert np.isfinite(run.guarantee.max_abs_e).all()
