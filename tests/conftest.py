"""Shared fixtures: the paper's 10 s scenario, run once per session in each backend."""
from __future__ import annotations

import pytest

import foptsmc


@pytest.fixture(scope="session")
def paper_c():
    return foptsmc.simulate(backend="c", t_final=10.0, dt=1e-4)


@pytest.fixture(scope="session")
def paper_python():
    # About a minute: the reference uses the direct O(n) full-memory fractional sum.
    return foptsmc.simulate(backend="python", t_final=10.0, dt=1e-4)


# The quick lane (`scripts/test.sh --quick`, pytest -m "not slow") leaves out: tests that
# use the 10 s scenarios of the fixtures above (or a whole `foptsmc reproduce`), the tests
# that took 8 s or more on the 2-core machine (measured with --durations, 2026-12-18,
# docs/packaging.md: together 85 % of the not-slow time), and, since the suite runs on
# both cores, those that took 2.3 s or more there.  The full suite and CI still run them.
_SLOW_FIXTURES = {"paper_c", "paper_python", "reproduced"}  # reproduced: test_reproduce.py
_SLOW_TESTS = {
    "test_fractional.py::test_soe_matches_direct_full_memory_sum",
    "test_fuzz_python.py::test_trajectory_from_samples",
    "test_fuzz_python.py::test_controller_step",
    "test_fuzz_python.py::test_fractional",
    "test_fuzz_python.py::test_params",
    "test_sweep.py::test_sweep_through_a_real_dask_scheduler_and_worker",
    "test_sweep.py::test_same_rows_with_1_and_2_workers_and_in_process",
    "test_sweep.py::test_interrupted_cli_sweep_resumes",
    "test_sweep.py::test_montecarlo_on_workers_equals_in_process",
    "test_sweep.py::test_cli_sweep_writes_results_summary_and_map",
    "test_practice.py::test_reproduce_practice_option_leaves_the_paper_outputs_unchanged",
    "test_practice.py::test_cli_reproduce_no_practice",
    "test_practice.py::test_files_written_and_table_from_the_json",
    "test_baseline.py::test_c_loop_matches_python_reference_in_the_smooth_phase",
    "test_scenario.py::test_variant_inputs_are_checked",
    "test_scenario.py::test_disturbance_scale_needs_uncertainty_terms_to_scale",
    "test_scenario.py::test_payload_matches_pinocchio",
    "test_robots.py::test_cache_is_reused_by_a_new_process",
    "test_cli_package.py::test_montecarlo_keeps_finished_batches_and_resumes",
    # 2.3-6.3 s each with `pytest -n 2` (2026-12-18, after the suite went parallel): the
    # MuJoCo monitor run, compilers run by the test (cache rebuilds, first-use builds,
    # instruction-set clones), a Python-reference loop with joint terms.
    "test_mujoco_plant.py::test_monitor_reports_the_guarantee_on_mujoco",
    "test_joint_terms.py::test_c_loop_matches_the_python_reference_with_joint_terms",
    "test_security.py::test_bad_cached_library_is_rebuilt",
    "test_builtin_arms.py::test_first_use_build_prints_two_lines_then_nothing",
    "test_builtin_arms.py::test_first_use_build_is_silenced_by_foptsmc_quiet",
    "test_isa_clones.py::test_avx_and_baseline_builds_agree_bit_for_bit",
    # issue 31 (2026-12-25): compilers run by the test (law and MuJoCo plant cache rebuilds,
    # a law built twice for a changed helper, the MuJoCo plant built with CC="gcc -m64").
    "test_cache.py::test_bad_cached_law_library_is_rebuilt",
    "test_cache.py::test_a_changed_helper_module_rebuilds_the_law",
    "test_cache.py::test_bad_cached_mujoco_plant_is_rebuilt",
    "test_cache.py::test_mujoco_plant_cc_with_flags_and_missing_compiler",
}


# Under pytest-xdist (scripts/test.sh: -n, --dist loadgroup) the tests of these files stay
# on one worker, so that their expensive session and module fixtures are computed once (the
# 10 s Python reference, a whole `foptsmc reproduce`, the practice study, the MuJoCo runs);
# every other test goes to whichever worker is free.  (test_cache.py: its module fixtures
# build a law and the MuJoCo plant into fresh caches.)
_ONE_WORKER_FILES = {"test_c_vs_python.py", "test_reproduce.py", "test_practice.py",
                     "test_law_tde.py", "test_cache.py"}


@pytest.hookimpl(tryfirst=True)  # before xdist reads the groups
def pytest_collection_modifyitems(config, items):
    for item in items:
        name = f"{item.path.name}::{getattr(item, 'originalname', item.name)}"
        if name in _SLOW_TESTS or _SLOW_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
        if item.path.name in _ONE_WORKER_FILES:
            item.add_marker(pytest.mark.xdist_group(item.path.name))


# --- the fuzz counts: reported by the run that makes them (issue 31) -----------------------
# tests/test_fuzz_python.py counts its examples and calls in module globals.  At the end of
# a session each process (an xdist worker, or the only process) collects them; a worker
# sends its counts to the controller (workeroutput), which adds them up.  The terminal
# summary shows the totals of every process, and FOPTSMC_FUZZ_REPORT=PATH writes them as
# JSON.  Failed fuzz tests are counted by kind: "silent acceptance" (an invalid input
# accepted) and any other failure (a wrong exception type, a wrong result).
def _fuzz_module():
    import sys
    for name, module in list(sys.modules.items()):
        if name.rsplit(".", 1)[-1] == "test_fuzz_python" and hasattr(module, "OUTCOMES"):
            return module
    return None


def _local_fuzz_counts() -> dict:
    module = _fuzz_module()
    counts = {"examples": {}, "outcomes": {}, "calls": 0, "scale": None}
    if module is not None:
        counts.update(examples=dict(module.COUNTS), calls=module.CALLS[0], scale=module.SCALE,
                      outcomes={k: list(v) for k, v in module.OUTCOMES.items()})
    return counts


def _merge_fuzz(total: dict, part: dict) -> None:
    for k, v in part["examples"].items():
        total["examples"][k] = total["examples"].get(k, 0) + v
    for k, (a, b) in part["outcomes"].items():
        old = total["outcomes"].get(k, [0, 0])
        total["outcomes"][k] = [old[0] + a, old[1] + b]
    total["calls"] += part["calls"]
    total["scale"] = part["scale"] if part["scale"] is not None else total["scale"]
    total["processes"] = total.get("processes", 0) + 1


def pytest_runtest_logreport(report):
    """Failed fuzz tests, counted where every report arrives: the only process, or the xdist
    controller (a worker's reports reach it too; workers do not count)."""
    config = _CONFIG[0]
    if config is None or hasattr(config, "workeroutput"):
        return
    if report.failed and "test_fuzz_python" in report.nodeid:
        kind = "silent_acceptances" if "silent acceptance" in str(report.longrepr) \
            else "other_failures"
        config._fuzz_total[kind] += 1


_CONFIG = [None]


def pytest_configure(config):
    _CONFIG[0] = config
    config._fuzz_total = {"examples": {}, "outcomes": {}, "calls": 0, "scale": None,
                          "silent_acceptances": 0, "other_failures": 0, "processes": 0}


def pytest_sessionfinish(session):
    counts = _local_fuzz_counts()
    if hasattr(session.config, "workeroutput"):  # an xdist worker: the controller adds up
        import json
        session.config.workeroutput["fuzz_counts"] = json.dumps(counts)
    elif counts["calls"] or counts["examples"]:  # this process ran fuzz tests itself
        _merge_fuzz(session.config._fuzz_total, counts)


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    import json
    data = getattr(node, "workeroutput", {}).get("fuzz_counts")
    if data:
        _merge_fuzz(node.config._fuzz_total, json.loads(data))


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    total = config._fuzz_total
    if not total["examples"] and not total["calls"]:
        return  # the fuzz file did not run
    import json
    import os
    terminalreporter.section("fuzz counts (tests/test_fuzz_python.py)")
    terminalreporter.line(f"processes {total['processes']}, scale {total['scale']}, public "
                          f"API calls {total['calls']}, examples "
                          f"{sum(total['examples'].values())}")
    terminalreporter.line(f"silent acceptances (failed tests) {total['silent_acceptances']}, "
                          f"other failures (wrong exception types, wrong results) "
                          f"{total['other_failures']}")
    terminalreporter.line("examples per test: " + ", ".join(
        f"{k} {v}" for k, v in sorted(total["examples"].items())))
    path = os.environ.get("FOPTSMC_FUZZ_REPORT")
    if path:
        with open(path, "w") as f:
            json.dump(total, f, indent=2, sort_keys=True)
        terminalreporter.line(f"written to {path}")
