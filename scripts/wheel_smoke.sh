#!/usr/bin/env bash
# CI: the wheel as a package index gets it.  Builds the wheel and the sdist, repairs the
# wheel with auditwheel to a manylinux tag, installs it (base dependencies only) into a
# fresh virtual environment and runs a smoke test there: import time, a C simulation, the
# controller's own-trajectory step, the built-in UR5 and Panda with no compiler on PATH
# (and no robot cache written), a missing extra named in one line, and a C program built
# against the wheel's CMake package and its pkg-config file.
# Needs .venv (scripts/setup.sh); writes build/wheelhouse/ and build/wheel-venv/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
out=$root/build/wheelhouse
rm -rf "$out" build/wheel-dist build/wheel-venv build/wheel-consumer
mkdir -p "$out" build/wheel-dist

echo "-- wheel and sdist"
quiet() { "$@" 2> >(grep -v "^WARNING: Location" >&2); }  # pip's notes on local indexes
# Incremental: the same CMake build folder as scripts/setup.sh's install (build_env.sh).
. scripts/build_env.sh
quiet fop_build_requires
quiet fop_pip wheel -q --no-deps -w build/wheel-dist .
quiet .venv/bin/python -m pip install -q "auditwheel==6.8.2" "patchelf>=0.17" "build==1.6.1"
quiet .venv/bin/python -m build --sdist --outdir build/wheel-dist . >/dev/null
raw=$(ls build/wheel-dist/foptsmc-*.whl)
echo "   built $(basename "$raw")"
sdist=$(ls build/wheel-dist/foptsmc-*.tar.gz)
# The sdist: what a source build needs and the tests, not the repository's tooling.
listing=$(tar tzf "$sdist")
for f in pyproject.toml CMakeLists.txt csrc/include/foptsmc.h generated/fopgen.c \
         cmake/gen_cffi.py tests/test_packaging.py bindings/foptsmc/py.typed; do
  printf '%s\n' "$listing" | grep -q "^foptsmc-[^/]*/$f$" || {
    echo "wheel_smoke: $f is not in $(basename "$sdist")" >&2; exit 1; }
done
if printf '%s\n' "$listing" | grep -q "^foptsmc-[^/]*/scripts/"; then
  echo "wheel_smoke: the sdist holds scripts/" >&2; exit 1
fi
echo "   sdist $(basename "$sdist"): $(printf '%s\n' "$listing" | wc -l) entries, tests/ in, scripts/ out"
.venv/bin/auditwheel show "$raw" 2>/dev/null | tr '\n' ' ' | sed 's/  */ /g'; echo
PATH="$root/.venv/bin:$PATH" .venv/bin/auditwheel repair -w "$out" "$raw" 2>&1 \
  | grep -v "^INFO:" || true
wheel=$(ls "$out"/foptsmc-*.whl)
tag=$(basename "$wheel" | sed -E 's/^foptsmc-[^-]+-(.*)\.whl$/\1/')
echo "   repaired: $(basename "$wheel")"
case "$tag" in
  py3-none-manylinux_*) ;;
  *) echo "wheel_smoke: the repaired wheel is not a py3 manylinux wheel: $tag" >&2; exit 1 ;;
esac

echo "-- fresh venv, base install"
python3 -m venv build/wheel-venv
quiet build/wheel-venv/bin/python -m pip install -q --upgrade pip
quiet build/wheel-venv/bin/python -m pip install -q "$wheel"
venv=$root/build/wheel-venv
size=$(du -sm "$venv/lib" | cut -f1)
echo "   installed: $(build/wheel-venv/bin/python -m pip list --format=freeze | tr '\n' ' ')"
echo "   size of the venv's lib/ (site-packages with pip): ${size} MB"
cd /tmp  # not the source tree: the installed package only
"$venv/bin/python" - <<'PY'
import subprocess, sys, time
import numpy as np
t0 = time.perf_counter()
import foptsmc
from foptsmc import _ffi
print(f"   import foptsmc: {1e3 * (time.perf_counter() - t0):.0f} ms "
      f"(out-of-line cffi module: {not _ffi._INLINE})")
assert not _ffi._INLINE, "the wheel has no out-of-line cffi module"
for heavy in ("casadi", "scipy", "matplotlib"):
    assert heavy not in sys.modules, heavy
run = foptsmc.simulate(t_final=0.05)
assert run.t.size == 501 and np.all(np.isfinite(run.tau))
ctl = foptsmc.Controller()
tau = ctl.step(0.0, [0.1, 0.2, 0.3], [0.0, 0.0, 0.0])
assert tau.shape == (3,) and np.all(np.isfinite(tau))
try:
    foptsmc.simulate(backend="python", t_final=0.001)
except foptsmc._extras.MissingExtraError as exc:
    assert "foptsmc[codegen]" in str(exc), exc
else:
    raise AssertionError("backend='python' ran without the codegen extra")
print(f"   C simulation, Controller.step and the codegen extra's message: ok "
      f"(foptsmc {foptsmc.__version__})")
PY
# The shipped UR5 and Panda are built into the library: they simulate with no compiler and
# no CMake on PATH (CC=false besides), in a fresh robot cache that stays unwritten.
nobin=$(mktemp -d)
cache=$(mktemp -d)/cache
env -i PATH="$nobin" HOME="$nobin" CC=false CXX=false FOPTSMC_CACHE_DIR="$cache" \
  "$venv/bin/python" - <<'PY'
import shutil, sys
import numpy as np
import foptsmc
assert all(shutil.which(tool) is None for tool in ("cc", "gcc", "c++", "cmake")), "a compiler is on PATH"
for name, n in (("ur5", 6), ("panda", 7)):
    robot = getattr(foptsmc.Robot, name)()
    run = foptsmc.simulate(robot=robot, t_final=0.05)
    assert robot.n == n and run.tau.shape == (501, n) and np.all(np.isfinite(run.tau))
    for law in foptsmc.laws():
        foptsmc.Controller(robot=robot, law=law)
assert "casadi" not in sys.modules
print(f"   Robot.ur5() and Robot.panda() simulated, every built-in law created for them: "
      f"no compiler on PATH, no CasADi")
PY
if [ -e "$cache" ]; then
  echo "wheel_smoke: the built-in arms wrote the robot cache $cache" >&2; exit 1
fi
rm -rf "$nobin" "$(dirname "$cache")"
echo "   the robot cache was not written"
set +e
msg=$("$venv/bin/foptsmc" reproduce --t-final 0.01 --out /tmp/foptsmc-wheel-reproduce 2>&1)
rc=$?
set -e
lines=$(printf '%s\n' "$msg" | grep -c . || true)
if [ "$rc" -ne 1 ] || [ "$lines" -ne 1 ] || \
   ! printf '%s' "$msg" | grep -q "pip install 'foptsmc\[plots\]'"; then
  printf 'wheel_smoke: foptsmc reproduce without matplotlib (rc %s):\n%s\n' "$rc" "$msg" >&2
  exit 1
fi
echo "   foptsmc reproduce without matplotlib: $(printf '%s' "$msg" | tail -1)"

echo "-- a C program against the wheel"
prefix=$("$venv/bin/foptsmc" c-config cmake-prefix)
cmake -S "$root/tests/consumers/wheel" -B "$root/build/wheel-consumer" \
      -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$root/build/wheel-consumer" >/dev/null
"$root/build/wheel-consumer/consumer_shared" "wheel, find_package"
pc=$("$venv/bin/foptsmc" c-config pkgconfig-path)
if command -v pkg-config >/dev/null; then
  flags=$(PKG_CONFIG_PATH="$pc" pkg-config --cflags --libs foptsmc)
  cc "$root/tests/consumers/consumer.c" -o "$root/build/wheel-consumer/consumer_pc" $flags -lm
  "$root/build/wheel-consumer/consumer_pc" "wheel, pkg-config ($flags)"
fi
echo "wheel_smoke: $(basename "$wheel") passed"
