"""The budget and the benchmark take a law by name (issue 18, item 3): the budget designs
the predefined time of any law that has one (foptsmc and the TDE laws) and refuses the
others with the reason; the bench's CasADi breakdown has the law's own stages."""
import json

import numpy as np
import pytest

import foptsmc
from foptsmc import bench, budget, cli
from foptsmc.errors import InvalidInputError

FAST = dict(dt=1e-3, samples=0, max_corners=4, rtol=0.05, error=0.2, speed=0.0)


def _run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("law", ["foptsmc_tde", "foptsmc_tde_hybrid"])
def test_budget_designs_a_tde_law_and_its_runs_stay_within_the_budget(law):
    res = budget.shortest_time_for_budget(law=law, **FAST)
    assert res.feasible and res.law == law
    assert type(res.params) is foptsmc.law_params.CLASSES[law]
    p = res.params
    assert p.a1 == p.a2 and p.b1 == p.b2
    surface = foptsmc.FoPtSMCParams(**{k: getattr(p, k) for k in (
        "a1", "a2", "a3", "b1", "b2", "eta", "mu", "alpha", "phi1", "phi2", "phi3")})
    np.testing.assert_allclose(foptsmc.predefined_time_bound(surface), (res.T1, res.T2),
                               rtol=1e-12)
    # An independent run of the design from the worst start: within the budget.
    limit = np.array(foptsmc.Robot.puma560().torque_limit)
    q_des0 = foptsmc.Robot.puma560().default_trajectory().evaluate(0.0)[0]
    worst = int(np.argmax(res.peak_ratio.max(axis=1)))
    run = foptsmc.simulate(controller=law, params=p, dt=res.dt, t_final=res.t_final,
                           q0=q_des0 + res.e0[worst], qd0=res.qd0[worst])
    ratio = float((np.abs(run.tau_command).max(axis=0) / limit).max())
    assert ratio <= 1.0 and ratio == pytest.approx(res.worst_ratio, rel=1e-9)
    assert res.to_dict()["law"] == law and f"law {law}" in res.summary()


def test_budget_keeps_a_tde_laws_own_rows_and_refuses_its_limit_options():
    kept = foptsmc.FoPtSMCTDEParams(m_bar_scale=0.2, accel_filter=0.001)
    res = budget.largest_box_for_budget(6.0, 4.0, law="foptsmc_tde", params=kept,
                                        s_max=2.0, **FAST)
    assert res.params.m_bar_scale == 0.2 and res.params.accel_filter == 0.001
    with pytest.raises(InvalidInputError, match="tau_max on"):
        budget.shortest_time_for_budget(law="foptsmc_tde",
                                        params=foptsmc.FoPtSMCTDEParams(tau_max=100.0), **FAST)
    with pytest.raises(InvalidInputError, match="FoPtSMCTDEParams for law foptsmc_tde"):
        budget.shortest_time_for_budget(law="foptsmc_tde", params=foptsmc.FoPtSMCParams(),
                                        **FAST)


@pytest.mark.parametrize("law", ["computed_torque", "super_twisting", "baseline"])
def test_budget_refuses_laws_without_a_predefined_time(law):
    with pytest.raises(InvalidInputError, match=f"law = '{law}'.*has none"):
        budget.shortest_time_for_budget(law=law, **FAST)
    with pytest.raises(InvalidInputError, match="predefined"):
        budget.largest_box_for_budget(6.0, 4.0, law=law, **FAST)


def test_cli_budget_law(capsys, tmp_path):
    rc, out, err = _run(capsys, "budget", "--law", "foptsmc_tde", "--error", "0.2", "--dt",
                        "1e-3", "--samples", "0", "--rtol", "0.05", "--out", str(tmp_path))
    assert rc == 0, err
    assert "law foptsmc_tde" in out
    assert json.loads((tmp_path / "budget.json").read_text())["law"] == "foptsmc_tde"
    rc, _, err = _run(capsys, "budget", "--law", "computed_torque", "--error", "0.2")
    assert rc == 2 and "computed_torque" in err and "predefined" in err


@pytest.mark.parametrize("law", sorted(foptsmc.laws()))
def test_bench_casadi_breakdown_has_the_laws_own_stages(law):
    from foptsmc import reference
    the_law = foptsmc.Law.builtin(law)
    spec, fns = reference.law_functions(the_law, None)
    py = bench.bench_python_paths(20, law=law)
    assert py["law"] == law
    expected = [k for k in bench.STAGES if fns.get(k) is not None]
    assert list(py["casadi_stage_ns"]) == expected
    assert ("surface" in expected) == (fns.get("surface") is not None)
    assert ("signal" in expected) == (spec.order is not None)
    for v in (*py["casadi_stage_ns"].values(), py["casadi_function_law_ns"],
              py["python_reference_step_ns"], py["cffi_controller_step_ns"]):
        assert v["n"] == 20 and v["median"] > 0


def test_bench_robots_and_c_steps_of_a_law():
    r = bench.bench_robots(["ur5"], 500, progress=False, law="computed_torque")
    assert {e["controller"] for e in r.values()} == {"computed_torque"}
    for e in r.values():
        parts = e["breakdown"]["mean_ns_per_cycle"]
        assert all(0 < parts[k] < 1e7 for k in ("law", "controller", "plant_step"))
    assert parts["engine"] >= 0  # computed torque has no fractional channel
    c = bench.bench_c_steps(500, law="super_twisting")
    assert c["controller_step_ns"]["n"] == 500
    with pytest.raises(InvalidInputError, match="controller"):
        bench.run(quick=True, law="pid", progress=False)
