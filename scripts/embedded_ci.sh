#!/usr/bin/env bash
# The embedded CI step (.ci/run; docs/embedded.md): build the runtime core and the QEMU
# images for the Cortex-M7 (double) and the Cortex-M4F (single precision), run the paper's
# closed loop (PUMA 560, 1 s: 10 001 samples) on the emulated boards and compare each log
# with the host's, and the float engine's output with the double one's;
# count the instructions of every built-in arm x law's step there and report each
# footprint image's size; build the whole library and its C tests for aarch64 Linux
# (static) and run them under qemu-aarch64.  Exits 1 when a build, a run, a test or a
# comparison fails.  Output: build/embedded/*.txt, one summary line per check.
#   scripts/embedded_ci.sh [--no-aarch64]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_embedded.sh
out=build/embedded
mkdir -p "$out"
jobs=$(nproc)
aarch64=1
[ "${1:-}" = "--no-aarch64" ] && aarch64=0

echo "== embedded: host reference (embedded/paper_loop.c against fop_loop_run)"
# The README's C build (scripts/test.sh made it before, in .ci/run): only this target.
cmake -S . -B build/ctest -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=ON >/dev/null
cmake --build build/ctest -j"$jobs" --target embedded_paper_loop >/dev/null
build/ctest/embedded_paper_loop > "$out/paper_loop_host.txt"
cc -O2 -Iembedded embedded/libm_probe.c embedded/board_common.c embedded/board_host.c -lm \
   -o "$out/libm_probe_host"
"$out/libm_probe_host" > "$out/libm_probe_host.txt"
grep -q "fop_loop_run_hash equal" "$out/paper_loop_host.txt"
echo "host: $(grep '^hash' "$out/paper_loop_host.txt"), the same as fop_loop_run's"

fail=0
# Bounds on max |q_target - q_host| over the logged samples (measured 2026-12-25: 1.2e-7
# rad in double, 4.4e-7 in float; docs/embedded.md says why they are not 0).
for target in m7 m4f; do
  case $target in
    m7) tc=cortex-m7; real=double; tol=1e-6; libm_ulp=1 ;;
    m4f) tc=cortex-m4f; real=float; tol=1e-5; libm_ulp=1000000 ;;
  esac
  echo "== embedded: $target ($tc.cmake, $real)"
  cmake -S . -B "$out/$target" -DCMAKE_TOOLCHAIN_FILE="cmake/toolchains/$tc.cmake" \
        -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_REAL=$real >/dev/null
  cmake --build "$out/$target" -j"$jobs" >/dev/null
  if ! scripts/run_qemu.sh "$target" "$out/$target/paper_loop.elf" > "$out/paper_loop_$target.txt"; then
    echo "$target: the paper's loop FAILED on the emulated board"; fail=1; continue
  fi
  python3 embedded/compare_logs.py "$out/paper_loop_host.txt" "$out/paper_loop_$target.txt" \
          --label "$target-$real" --tol-q "$tol" || fail=1
  scripts/run_qemu.sh "$target" "$out/$target/frac_error.elf" > "$out/frac_error_$target.txt" || fail=1
  # Why a double log differs: the C library's math, newlib's against glibc's (the M7's
  # within 1 ulp; the M4F's double math, not on its float controller's path: reported).
  scripts/run_qemu.sh "$target" "$out/$target/libm_probe.elf" > "$out/libm_probe_$target.txt" || fail=1
  python3 embedded/compare_libm.py "$out/libm_probe_host.txt" "$out/libm_probe_$target.txt" \
          --label "$target" --max-ulp "$libm_ulp" || fail=1
  grep '^heap_create' "$out/paper_loop_$target.txt" | sed "s/^/$target paper loop: /"
  # The guarantee monitor on the board (created with the controller, updated each sample
  # with the heap sealed): its verdict must be the host's (over this 1 s run, shorter than
  # T1 + T2: "too short" and nothing else).
  mon_host=$(grep '^monitor' "$out/paper_loop_host.txt" || true)
  mon_target=$(grep '^monitor' "$out/paper_loop_$target.txt" || true)
  echo "$target $mon_target"
  if [ -z "$mon_target" ] || [ "$mon_target" != "$mon_host" ]; then
    echo "$target: the monitor's verdict differs from the host's ($mon_host)"; fail=1
  fi
  # The paper's whole 10 s scenario on the board (M7: double, M4F: float): the monitor must
  # say held (the bound met in this precision); max |e| after T1 + T2 reported.
  cmake --build "$out/$target" -j"$jobs" --target paper_loop_10s >/dev/null
  if scripts/run_qemu.sh "$target" "$out/$target/paper_loop_10s.elf" \
       > "$out/paper_loop_10s_$target.txt"; then
    e10=$(python3 -c "import struct,sys; print('%.3e' % struct.unpack('>d', bytes.fromhex(sys.argv[1]))[0])" \
          "$(awk '/^max_e_after/ {print $2}' "$out/paper_loop_10s_$target.txt")")
    echo "$target-$real 10 s: max |e| after T1 + T2 $e10 rad; $(grep '^monitor' "$out/paper_loop_10s_$target.txt")"
    grep -q "^monitor held 1 " "$out/paper_loop_10s_$target.txt" || {
      echo "$target: the paper's 10 s scenario is not held on the board"; fail=1; }
  else
    echo "$target: the paper's 10 s loop FAILED on the emulated board"; fail=1
  fi
  if ! scripts/run_qemu.sh "$target" "$out/$target/step_count.elf" > "$out/step_count_$target.txt"; then
    echo "$target: step counts FAILED"; fail=1
  fi
  grep -E '^(calibration|count)' "$out/step_count_$target.txt" | sed "s/^/$target /"
  # One torque stage per law (FOPTSMC_PLAIN_TORQUE=OFF, the footprint images' setting):
  # the same torques, bit for bit.
  if ! scripts/run_qemu.sh "$target" "$out/$target/step_count_one_stage.elf" > "$out/step_count_one_stage_$target.txt"; then
    echo "$target: step counts with one torque stage FAILED"; fail=1
  fi
  if diff <(awk '/^count/ {print $2, $3, $NF}' "$out/step_count_$target.txt") \
          <(awk '/^count/ {print $2, $3, $NF}' "$out/step_count_one_stage_$target.txt") >/dev/null; then
    echo "$target one torque stage: every tau hash equal to the two-stage build's -> ok"
  else
    echo "$target one torque stage: tau hashes DIFFER"; fail=1
  fi
  (cd "$out/$target" && arm-none-eabi-size image_*.elf) > "$out/footprint_$target.txt"
  sed "s/^/$target /" "$out/footprint_$target.txt"
  # Issue 28's targets: a user's image with one arm and one law <= 128 KiB of .text; the
  # Panda's foptsmc_tde step on the M7 (double) <= 8 000 instructions.
  awk -v t="$target" '$NF ~ /^image_/ { if ($1 > 131072) { print t ": " $NF " .text " $1 " B > 128 KiB"; bad = 1 } }
       END { exit bad }' "$out/footprint_$target.txt" \
    && echo "$target footprint: every image's .text <= 128 KiB -> ok" || fail=1
  if [ "$target" = m7 ]; then
    awk '$1 == "count" && $2 == "panda" && $3 == "foptsmc_tde" { n = $5 }
         END { if (n == "" || n > 8000) { print "m7 panda foptsmc_tde: " n " instructions > 8000"; exit 1 }
               print "m7 panda foptsmc_tde: " n " instructions per step <= 8000 -> ok" }' \
        "$out/step_count_$target.txt" || fail=1
  fi
done

# The single-precision engine against the double one (the M7's), relative to each series'
# largest magnitude (measured: 3e-7 to 6e-7).
python3 embedded/compare_frac.py "$out/frac_error_m7.txt" "$out/frac_error_m4f.txt" \
        --label "m4f-float vs m7-double" --tol 1e-5 || fail=1

if [ $aarch64 = 1 ]; then
  echo "== embedded: aarch64 Linux (static), the C tests under qemu-aarch64"
  # Without the built-in UR5 and Panda (their generated code is most of the compile time;
  # the PUMA 560 and every law remain; test_builtin_arms checks the OFF path): the arms
  # run on x86-64 (the README's tests) and on the emulated Cortex-M cores above.
  cmake -S . -B "$out/aarch64" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux.cmake \
        -DCMAKE_BUILD_TYPE=Release -DFOPTSMC_BUILD_TESTS=ON -DFOPTSMC_BUILTIN_ARMS=OFF >/dev/null
  cmake --build "$out/aarch64" -j"$jobs" >/dev/null
  # consumer tests configure CMake projects of their own (host compilers); fuzz_c_api's
  # 10^4 cases run on the host lane.
  # test_stack measures a painted pthread stack: under qemu-user the emulator places the
  # guest's thread stacks itself and the painted region reads as untouched (0 bytes on
  # every arm and law, measured), so the measurement is the host's (ctest, natively).
  ctest --test-dir "$out/aarch64" --output-on-failure -LE consumer \
        -E '^(fuzz_c_api|test_stack)$' \
        > "$out/ctest_aarch64.txt" 2>&1 || { tail -n 30 "$out/ctest_aarch64.txt"; fail=1; }
  grep -E "tests passed|tests failed" "$out/ctest_aarch64.txt" | sed 's/^/aarch64 ctest: /'
  qemu-aarch64 "$out/aarch64/embedded_paper_loop" > "$out/paper_loop_aarch64.txt" || fail=1
  python3 embedded/compare_logs.py "$out/paper_loop_host.txt" "$out/paper_loop_aarch64.txt" \
          --label aarch64 --tol-q 0 --identical || fail=1
fi
if [ $fail = 0 ]; then echo "embedded: all checks passed"; else echo "embedded: FAILED"; fi
exit $fail
