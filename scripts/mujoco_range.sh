#!/usr/bin/env bash
# The `mujoco` extra accepts a range (pyproject.toml): run the MuJoCo plant's and the zoo's
# quick tests at its oldest and newest version.  Each version gets a venv of its own beside
# .venv (build/mujoco-<version>), holding only that mujoco wheel; .venv's site-packages
# (the installed foptsmc and everything else) come after it on the path, so `import mujoco`
# finds that version and the plant library is compiled against it (cached per version).
set -euo pipefail
cd "$(dirname "$0")/.."
versions=("${@:-3.3.7 4.2.0}")
site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
for v in ${versions[@]}; do
  env_dir="build/mujoco-$v"
  [ -x "$env_dir/bin/python" ] || python3 -m venv "$env_dir"
  "$env_dir/bin/python" -m pip install -q "mujoco==$v" 2> >(grep -v "^WARNING: Location" >&2)
  own=$("$env_dir/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  echo "$site" > "$own/foptsmc-main.pth"
  got=$("$env_dir/bin/python" -c 'import mujoco; print(mujoco.__version__)')
  [ "$got" = "$v" ] || { echo "mujoco_range: asked for $v, imported $got" >&2; exit 1; }
  echo "== MuJoCo $v: tests/test_zoo.py tests/test_mujoco_plant.py (quick)"
  FOPTSMC_CACHE_DIR="$PWD/build/mujoco-$v-cache" FOPTSMC_QUIET=1 \
    "$env_dir/bin/python" -m pytest -q -p no:cacheprovider -m "not slow" \
    tests/test_zoo.py tests/test_mujoco_plant.py
done
