#!/usr/bin/env bash
# A/B timing of two revisions in one session on one machine (the README's before/after):
#   scripts/bench_ab.sh BEFORE_REV [AFTER_REV|.] [ROUNDS] [CMAKE_ARGS...]
# builds libfoptsmc.a of each (same compiler, Release -O3; extra CMake arguments to both,
# e.g. -DFOPTSMC_NATIVE=ON), compiles scripts/bench_ab.c against each, runs them
# alternately ROUNDS times (default 7) and prints every line and the medians.  Everything
# goes under build/ab/.  "." is the working tree.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
before=${1:?usage: bench_ab.sh BEFORE_REV [AFTER_REV|.] [ROUNDS] [CMAKE_ARGS...]}
after=${2:-.}
rounds=${3:-7}
shift $(( $# < 3 ? $# : 3 ))
out=$root/build/ab
mkdir -p "$out"
build_side() {  # name rev
    local name=$1 rev=$2 src
    if [ "$rev" = "." ]; then
        src=$root
    else
        src=$out/src-$name
        rm -rf "$src" "$out/build-$name"
        mkdir -p "$src"
        # A fresh build folder: git archive gives the files the commit's time, older than
        # objects of an earlier run, which make would then keep.
        git -C "$root" archive "$rev" | tar -x -C "$src"
    fi
    cmake -S "$src" -B "$out/build-$name" -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=OFF \
        "$@" > "$out/cmake-$name.log"
    cmake --build "$out/build-$name" -j2 --target foptsmc_static > "$out/build-$name.log"
    cc -O2 -I"$src/csrc/include" "$root/scripts/bench_ab.c" "$out/build-$name/libfoptsmc.a" \
        -lstdc++ -lm -o "$out/bench_$name"
}
build_side before "$before" "$@"
build_side after "$after" "$@"
: > "$out/results.txt"
for i in $(seq "$rounds"); do
    for side in before after; do
        echo "$side $("$out/bench_$side")" | tee -a "$out/results.txt"
    done
done
python3 - "$out/results.txt" <<'PY'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    f = line.split()
    rows.setdefault(f[0], []).append({f[i]: float(f[i + 1]) for i in range(1, len(f) - 1, 2)})
keys = ["ctl", "plant", "loop", "scen_ms", "engine", "K"]
med = {s: {k: statistics.median(r[k] for r in rs) for k in keys} for s, rs in rows.items()}
print("median over rounds: " + "  ".join(keys))
for s in ("before", "after"):
    print(f"  {s:6s} " + "  ".join(f"{med[s][k]:g}" for k in keys))
print("  before/after " + "  ".join(f"{med['before'][k] / med['after'][k]:.2f}" for k in keys))
PY
