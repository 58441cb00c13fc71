"""The cost table of docs/embedded.md from scripts/embedded_ci.sh's output (build/embedded):
instructions per controller step (step_count_<target>.txt) and each footprint image's size
(footprint_<target>.txt: embedded/user_image.c with one arm and one law), against the cycle
budgets of a 480 MHz Cortex-M7 and a 168 MHz Cortex-M4F at 10 kHz and 1 kHz.

    python3 scripts/embedded_table.py [build/embedded]

RAM = .data + .bss without the heap arena and the stack section (heap.c, mps2.ld) + the
heap live after create + the step's stack (both measured by step_count).  Instructions are
QEMU's (-icount), not cycles: no pipeline, caches or flash wait states are modelled.
"""
from __future__ import annotations

import pathlib
import sys

ARENA, STACK = 96 * 1024, 16 * 1024
TARGETS = {"m7": ("Cortex-M7", "double", 48_000), "m4f": ("Cortex-M4F", "float", 16_800)}


def main() -> int:
    d = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build/embedded")
    print("| arm | law | target | real | instructions / step | (double API) | % of 10 kHz | "
          "% of 1 kHz | .text | .data | .bss | heap | stack | RAM |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for t, (core, real, budget) in TARGETS.items():
        counts, sizes = {}, {}
        for line in (d / f"step_count_{t}.txt").read_text().splitlines():
            f = line.split()
            if f[:1] == ["count"]:
                v = dict(zip(f[3::2], f[4::2]))
                counts[(f[1], f[2])] = v
        for line in (d / f"footprint_{t}.txt").read_text().splitlines():
            f = line.split()
            if f and f[-1].startswith("image_"):
                arm, law = f[-1][len("image_"):-len(".elf")].split("_", 1)
                sizes[(arm, law)] = tuple(int(x) for x in f[:3])
        for key in sorted(counts, key=lambda k: (("puma560", "ur5", "panda").index(k[0]), k[1])):
            c = counts[key]
            text, data, bss = sizes.get(key, (0, 0, 0))
            static = bss - ARENA - STACK
            heap, stack = int(c["heap_create"]), int(c["stack_step"])
            ram = data + static + heap + stack
            n = float(c["insns"])
            print(f"| {key[0]} | {key[1]} | {core} | {real} | {n:.0f} | {float(c['api']):.0f} | "
                  f"{100 * n / budget:.1f} | {10 * n / budget:.2f} | {text / 1024:.1f} KiB | "
                  f"{data} | {static} | {heap} | {stack} | {ram / 1024:.1f} KiB |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
