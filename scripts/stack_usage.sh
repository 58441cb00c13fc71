#!/usr/bin/env bash
# The stack of the real-time path, two ways (docs/embedding.md, "Stack"):
#  1. static frames: the library built with -fstack-usage (GCC) into build/stack; prints the
#     largest frame of each step-path source and every frame that is not bounded;
#  2. measured: ctest's test_stack (build/ctest) runs each built-in arm and law on a painted
#     64 KiB pthread stack and prints the bytes each part of a sample touched.
# Usage: bash scripts/stack_usage.sh   (from the repository root; about 3 min on 2 cores)
set -euo pipefail
cmake -S . -B build/stack -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS=-fstack-usage \
  -DCMAKE_CXX_FLAGS=-fstack-usage >/dev/null
cmake --build build/stack -j"$(nproc)" --target foptsmc_static >/dev/null
echo "== largest frame per step-path source (bytes, qualifier) =="
for src in controller trajectory plant loop_core fractional workspace; do
  su=$(find build/stack -name "$src.cpp.su")
  sort -t$'\t' -k2 -n -r "$su" | awk -F'\t' -v s="$src" 'NR == 1 {print s".cpp", $2, $3}'
done
echo "== largest generated frame (any arm, any law) =="
cat $(find build/stack -name 'fopgen*.c.su') | sort -t$'\t' -k2 -n -r |
  awk -F'\t' 'NR == 1 {n=split($1,a,":"); print a[n], $2, $3}'
echo "== frames that are not bounded (alloca / VLA), by source file =="
grep -l $'\tdynamic$' $(find build/stack -name '*.su') || echo "none"
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=ON >/dev/null
cmake --build build/ctest -j"$(nproc)" --target test_stack >/dev/null
echo "== measured (test_stack) =="
build/ctest/csrc/tests/test_stack
