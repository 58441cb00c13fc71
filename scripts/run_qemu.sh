#!/usr/bin/env bash
# Run one embedded image (embedded/, built with cmake/toolchains/cortex-m7.cmake or
# cortex-m4f.cmake) on QEMU's mps2 board with semihosting, one instruction = 1 ns of
# virtual time (-icount shift=0: the images' instruction counter, embedded/board.h).
#   scripts/run_qemu.sh m7|m4f IMAGE.elf      exit status: the image's
set -euo pipefail
case "$1" in
  m7) machine=mps2-an500; cpu=cortex-m7 ;;
  m4f) machine=mps2-an386; cpu=cortex-m4 ;;
  *) echo "usage: $0 m7|m4f IMAGE.elf" >&2; exit 2 ;;
esac
exec timeout "${FOP_QEMU_TIMEOUT:-600}" qemu-system-arm -machine "$machine" -cpu "$cpu" \
  -nographic -monitor none -serial none -chardev stdio,id=fopsh \
  -semihosting-config enable=on,target=native,chardev=fopsh \
  -icount shift=0 -kernel "$2"
