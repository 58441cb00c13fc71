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
}


# Under pytest-xdist (scripts/test.sh: -n, --dist loadgroup) the tests of these files stay
# on one worker, so that their expensive session and module fixtures are computed once (the
# 10 s Python reference, a whole `foptsmc reproduce`, the practice study, the MuJoCo runs);
# every other test goes to whichever worker is free.
_ONE_WORKER_FILES = {"test_c_vs_python.py", "test_reproduce.py", "test_practice.py",
                     "test_law_tde.py"}


@pytest.hookimpl(tryfirst=True)  # before xdist reads the groups
def pytest_collection_modifyitems(config, items):
    for item in items:
        name = f"{item.path.name}::{getattr(item, 'originalname', item.name)}"
        if name in _SLOW_TESTS or _SLOW_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
        if item.path.name in _ONE_WORKER_FILES:
            item.add_marker(pytest.mark.xdist_group(item.path.name))
