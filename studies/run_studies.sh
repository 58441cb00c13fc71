#!/usr/bin/env bash
# The published maps: the PUMA 560 studies of this folder, on a local Dask cluster
# (pass --workers N or --scheduler ADDRESS through), then, with the mujoco extra, the
# MuJoCo Panda robustness map (docs/robustness-map.md).
set -uo pipefail
cd "$(dirname "$0")/.."
foptsmc=${FOPTSMC:-.venv/bin/foptsmc}
status=0
for name in puma_unlimited_map puma_torque_map puma_torque_limit_map; do
  echo "== $name"
  /usr/bin/time -f "$name: %e s wall" "$foptsmc" sweep "studies/$name.toml" \
      --out "results/$name" "$@" || status=$?
done
if .venv/bin/python -c "import mujoco" 2>/dev/null; then
  name=panda_mujoco_robustness_map
  echo "== $name"
  /usr/bin/time -f "$name: %e s wall" "$foptsmc" sweep "studies/$name.toml" \
      --out "results/$name" "$@" || status=$?
  .venv/bin/python studies/robustness_map_table.py "results/$name" \
      "studies/published/$name" || status=$?
else
  echo "== panda_mujoco_robustness_map skipped: pip install 'foptsmc[mujoco]'"
fi
exit $status
