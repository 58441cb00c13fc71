#!/usr/bin/env bash
# The published maps: the PUMA 560 studies of this folder, on a local Dask cluster
# (pass --workers N or --scheduler ADDRESS through).  The torque-limited ones need
# simulate(torque_limit=...) (issue 9): without it they are refused and skipped.
set -uo pipefail
cd "$(dirname "$0")/.."
foptsmc=${FOPTSMC:-.venv/bin/foptsmc}
status=0
for name in puma_unlimited_map puma_torque_map puma_torque_limit_map; do
  echo "== $name"
  /usr/bin/time -f "$name: %e s wall" "$foptsmc" sweep "studies/$name.toml" \
      --out "results/$name" "$@" || status=$?
done
exit $status
