#!/usr/bin/env bash
# Set-up, then the main job: the paper's Section 4 reproduced in C for FoPtSMC and the
# comparison controller -- Figures 2-4, the data behind them and the metrics table,
# written to results/reproduce/ (the folder is printed at the end).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/foptsmc reproduce --out results/reproduce "$@"
