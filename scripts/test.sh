#!/usr/bin/env bash
# Set-up, then every test: the C tests and the C example program (ctest) and the Python
# suite (pytest, including the 10 s C-vs-Python comparison, about a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=ON >/dev/null
cmake --build build/ctest -j"$(nproc)"
ctest --test-dir build/ctest --output-on-failure
.venv/bin/python -m pytest "$@"
