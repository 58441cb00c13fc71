#!/usr/bin/env bash
# Set-up, then the main job: the paper's scenario (Section 4, Table 1) in C, with a summary
# and the run's data written to results/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/foptsmc run --out results "$@"
