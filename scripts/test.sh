#!/usr/bin/env bash
# Set-up, then every test: the C tests and the C example program (ctest) and the Python
# suite (pytest, including the 10 s C-vs-Python comparison, about a minute).
#
#   bash scripts/test.sh            everything (CI; about 7-8 minutes on 2 cores)
#   bash scripts/test.sh --quick    the lane to run before committing (about 1.5 minutes
#                                   on an idle 2-core machine): no set-up when .venv exists,
#                                   the C unit tests without the consumer projects and the
#                                   fuzz driver, pytest -m "not slow" (no 10 s scenario,
#                                   no Python-reference run of the paper; conftest.py marks
#                                   tests that use those fixtures slow)
# Other arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
if [ "${1:-}" = "--quick" ]; then
  quick=1
  shift
fi
if [ "$quick" -eq 0 ] || [ ! -x .venv/bin/python ]; then
  bash scripts/setup.sh
else
  # The installed package must be this tree's: rebuild it (incremental without build
  # isolation, scripts/build_env.sh; no dependencies).
  . scripts/build_env.sh
  fop_build_requires
  fop_pip install -q --no-deps .
fi
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=ON >/dev/null
cmake --build build/ctest -j"$(nproc)"
# pytest on every core (pytest-xdist, from the test extra): one worker per core; the files
# with expensive fixtures (the 10 s Python reference of test_c_vs_python.py, ...) stay on
# one worker each (--dist loadgroup, tests/conftest.py), the other tests go where a worker
# is free.  FOPTSMC_TEST_WORKERS=0 runs in one process.
workers=${FOPTSMC_TEST_WORKERS:-$(nproc)}
xdist=()
if [ "$workers" != 0 ]; then
  if .venv/bin/python -c "import xdist" 2>/dev/null; then
    xdist=(-n "$workers" --dist loadgroup)
  else
    echo "test.sh: pytest-xdist is not installed in .venv (run bash scripts/setup.sh): one process" >&2
  fi
fi
if [ "$quick" -eq 1 ]; then
  ctest --test-dir build/ctest --output-on-failure -LE consumer -E '^fuzz_c_api$'
  .venv/bin/python -m pytest -q -m "not slow" "${xdist[@]}" "$@"
else
  ctest --test-dir build/ctest --output-on-failure
  .venv/bin/python -m pytest "${xdist[@]}" "$@"
fi
