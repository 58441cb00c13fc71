#!/usr/bin/env bash
# A/B timing of two revisions for URDF arms, in one session on one machine (issue 23's
# before/after of the plant step):
#   scripts/bench_ab_robot.sh BEFORE_REV [AFTER_REV|.] [ROUNDS] [ROBOTS...]
# For each side: libfoptsmc.a of the revision (Release -O3), the robots' generated packages
# from that revision's symbolic/ (default ur5 panda), and the generated-code part of
# bindings/foptsmc/pinocchio_bench (this tree's; no Pinocchio) linked with that library.
# The sides then run alternately ROUNDS times (default 5) on the same random states;
# every line and the medians are printed.  Everything goes under build/ab-robot/.
# "." is the working tree.  BEFORE_PKG_CMAKE / AFTER_PKG_CMAKE: extra arguments for the
# side's robot-package configure (e.g. AFTER_PKG_CMAKE=-DFOPTSMC_ROBOT_CLONES=OFF: the
# after side without the instruction-set clones).  Needs .venv (CasADi, adam) as made by
# scripts/setup.sh, and
# revisions whose robot descriptor has inverse_dynamics (ABI 4).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
py=$root/.venv/bin/python
before=${1:?usage: bench_ab_robot.sh BEFORE_REV [AFTER_REV|.] [ROUNDS] [ROBOTS...]}
after=${2:-.}
rounds=${3:-5}
shift $(( $# < 3 ? $# : 3 ))
robots=${*:-ur5 panda}
out=$root/build/ab-robot
mkdir -p "$out"
build_side() {  # name rev
    local name=$1 rev=$2 src
    if [ "$rev" = "." ]; then
        src=$root
    else
        src=$out/src-$name
        rm -rf "$src" "$out/build-$name"
        mkdir -p "$src"
        git -C "$root" archive "$rev" | tar -x -C "$src"
    fi
    cmake -S "$src" -B "$out/build-$name" -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=OFF \
        > "$out/cmake-$name.log"
    cmake --build "$out/build-$name" -j2 --target foptsmc_static > "$out/build-$name.log"
    for robot in $robots; do
        local pkg=$out/pkg-$name-$robot
        rm -rf "$pkg"
        # the revision's own symbolic/ generates the package (its plant form, its code)
        (cd "$src" && PYTHONPATH="$src" "$py" -c "
import sys, pathlib
from symbolic import urdf, package
m = urdf.load(pathlib.Path('bindings/foptsmc/robots/$robot.urdf'), name='$robot')
package.write(m, pathlib.Path(sys.argv[1]), header=pathlib.Path('csrc/include/foptsmc.h'),
              version='0.0.0')
" "$pkg")
        local extra_var=${name^^}_PKG_CMAKE
        # shellcheck disable=SC2086  # word-split on purpose: several arguments
        cmake -S "$pkg" -B "$pkg/build" -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_ROBOT_EXAMPLE=OFF \
            ${!extra_var:-} > "$pkg/cmake.log"
        cmake --build "$pkg/build" -j2 --target "foptsmc_robot_$robot" > "$pkg/build.log"
    done
    cmake -S "$root/bindings/foptsmc/pinocchio_bench" -B "$out/bench-$name" \
        -DCMAKE_BUILD_TYPE=Release -DFOP_BENCH_PINOCCHIO=OFF \
        -DFOPTSMC_INCLUDE_DIR="$src/csrc/include" \
        -DFOPTSMC_LIBRARY="$out/build-$name/libfoptsmc.a" > "$out/bench-cmake-$name.log"
    cmake --build "$out/bench-$name" -j2 > "$out/bench-build-$name.log"
}
build_side before "$before"
build_side after "$after"
for robot in $robots; do  # the same states for both sides
    "$py" -c "
import sys, pathlib
from foptsmc import bench_pinocchio, robots
from foptsmc.symbolic import urdf
m = urdf.load(robots.path('$robot'))
bench_pinocchio.write_states(pathlib.Path(sys.argv[1]), m, 1024, 23)
" "$out/states-$robot.bin"
done
: > "$out/results.txt"
for i in $(seq "$rounds"); do
    for robot in $robots; do
        for side in before after; do
            line=$("$out/bench-$side/fop_pin_bench" "$out/states-$robot.bin" \
                "$out/pkg-$side-$robot/build/libfoptsmc_robot_$robot.so" \
                "fop_robot_desc_$robot")
            echo "$side $line" | tee -a "$out/results.txt"
        done
    done
done
"$py" - "$out/results.txt" <<'PY'
import json, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    side, text = line.split(" ", 1)
    r = json.loads(text)
    rows.setdefault((r["robot"], side), []).append(r["median_ns"])
for robot in dict.fromkeys(k[0] for k in rows):
    print(f"{robot}: median over rounds (ns)")
    keys = list(rows[(robot, "before")][0])
    med = {s: {k: statistics.median(x[k] for x in rows[(robot, s)]) for k in keys}
           for s in ("before", "after")}
    for k in keys:
        print(f"  {k:24s} before {med['before'][k]:8.1f}  after {med['after'][k]:8.1f}  "
              f"before/after {med['before'][k] / med['after'][k]:.2f}")
PY
