"""Typed parameter classes of every built-in law (issue 18, item 3): the classes of
computed_torque, super_twisting, foptsmc_tde and foptsmc_tde_hybrid are made from the law
tables at import (foptsmc.law_params), exported from foptsmc, and behave like FoPtSMCParams
where it matters (defaults, checks, Controller, simulate, set_params)."""
import dataclasses

import numpy as np
import pytest

import foptsmc
from foptsmc import law_params
from foptsmc.errors import InvalidInputError
from foptsmc.params import PARAMS_FOR

CLASSES = {
    "computed_torque": foptsmc.ComputedTorqueParams,
    "super_twisting": foptsmc.SuperTwistingParams,
    "foptsmc_tde": foptsmc.FoPtSMCTDEParams,
    "foptsmc_tde_hybrid": foptsmc.FoPtSMCTDEHybridParams,
}


@pytest.mark.parametrize("law", sorted(CLASSES))
def test_fields_defaults_and_doc_come_from_the_symbolic_table(law):
    from symbolic import laws as symbolic_laws
    cls = CLASSES[law]
    assert PARAMS_FOR[law] is cls and law_params.CLASSES[law] is cls
    table = symbolic_laws.get(law).params  # the one source: symbolic/laws/<law>.py
    fields = dataclasses.fields(cls)
    assert [f.name for f in fields] == [p.name for p in table]
    p = cls()
    for row in table:
        assert getattr(p, row.name) == row.default
        assert row.name in cls.__doc__ and row.doc in cls.__doc__
        if row.unit:
            assert f"{row.name} ({row.unit})" in cls.__doc__
    rows = {r.name: r for r in foptsmc.Law.builtin(law).table()}
    for row in table:
        assert f"Range {rows[row.name].range_text()}" in cls.__doc__


@pytest.mark.parametrize("law", sorted(CLASSES))
def test_controller_and_simulate_take_the_class_and_make_it_from_a_dict(law):
    cls = CLASSES[law]
    ctl = foptsmc.Controller(law=law)
    assert type(ctl.params) is cls and ctl.params == cls()
    first = sorted(f.name for f in dataclasses.fields(cls))[0]
    typed = foptsmc.simulate(controller=law, t_final=0.02, params=cls())
    plain = foptsmc.simulate(controller=law, t_final=0.02, params={})
    assert np.array_equal(typed.tau, plain.tau) and type(plain.params) is cls
    with pytest.raises(InvalidInputError, match="must be"):
        cls(**{first: "x"})


def test_checks_are_the_tables_in_c():
    with pytest.raises(InvalidInputError, match=r"alpha = 1.5 must lie in \(0, 1\)"):
        foptsmc.FoPtSMCTDEParams(alpha=1.5)
    with pytest.raises(InvalidInputError, match=r"kp\[0\] = -2 must be > 0"):
        foptsmc.ComputedTorqueParams(kp=-2.0)
    with pytest.raises(InvalidInputError, match="a real number, got True"):
        foptsmc.SuperTwistingParams(k1=True)
    with pytest.raises(InvalidInputError, match="must be a real number, got"):
        foptsmc.SuperTwistingParams(k1=[1.0, 2.0, 3.0])  # not a per-joint row
    # A per-joint sequence is checked when it meets a robot (its length, its values).
    p = foptsmc.FoPtSMCTDEParams(m_bar=[0.5] * 7)
    with pytest.raises(InvalidInputError, match="takes 1 or 3 values"):
        foptsmc.Controller(law="foptsmc_tde", params=p)
    assert len(p.vector(foptsmc.Robot.panda())) > 7
    with pytest.raises(InvalidInputError, match=r"m_bar\[1\] = -1 must be >= 0"):
        foptsmc.Controller(law="foptsmc_tde", params=foptsmc.FoPtSMCTDEParams(
            m_bar=[1.0, -1.0, 1.0]))


def test_replace_set_params_and_getitem():
    p = foptsmc.ComputedTorqueParams(kp=[100.0, 200.0, 300.0])
    assert p["kp"] == [100.0, 200.0, 300.0] and p.kd == 40.0
    q = p.replace(kd=10.0)
    assert q.kd == 10.0 and p.kd == 40.0 and q.kp == p.kp
    ctl = foptsmc.Controller(law="computed_torque", params=p)
    ctl.set_params(kd=20.0)
    assert ctl.params == p.replace(kd=20.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.kd = 1.0


def test_the_monitor_reads_the_surface_from_the_typed_class():
    from foptsmc import guarantee
    p = foptsmc.FoPtSMCTDEHybridParams(a1=2.0, b1=3.0)
    s = guarantee.surface_params(p)
    assert s == foptsmc.FoPtSMCParams(a1=2.0, b1=3.0)
    run = foptsmc.simulate(controller="foptsmc_tde_hybrid", params=p, t_final=0.05)
    assert run.guarantee.t_band == pytest.approx(sum(foptsmc.predefined_time_bound(s)))


def test_every_built_in_law_has_a_typed_class():
    assert set(PARAMS_FOR) == set(foptsmc.laws())
    for law in law_params.HAND_WRITTEN:
        assert law not in law_params.CLASSES
    assert law_params.class_name("my_new_law") == "MyNewLawParams"
    assert law_params.class_name("foptsmc_tde") == "FoPtSMCTDEParams"


@pytest.mark.parametrize("law, cls", [("foptsmc", foptsmc.FoPtSMCParams),
                                      ("baseline", foptsmc.BaselineParams)])
def test_hand_written_classes_are_the_tables_rows(law, cls):
    # FoPtSMCParams and BaselineParams are written out (static fields for type checkers and
    # the API reference, their C structs the compatible API); they cannot drift from the
    # one source: the same rows, in the table's order, with the table's defaults, and the
    # same C check as the law's table.
    from symbolic import laws as symbolic_laws
    table = symbolic_laws.get(law).params
    assert PARAMS_FOR[law] is cls
    assert [f.name for f in dataclasses.fields(cls)] == [p.name for p in table]
    default = cls()
    assert [getattr(default, p.name) for p in table] == [p.default for p in table]
    assert list(default.law_vector()) == [p.default for p in table]
