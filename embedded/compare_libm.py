"""Compare embedded/libm_probe.c's output of two builds (host glibc, target newlib): per
function, how many of the results differ and by how many units in the last place.

    python3 embedded/compare_libm.py HOST.txt TARGET.txt --label m7 --max-ulp 1

Exits 1 when a result differs by more than --max-ulp ulps or a run failed.
"""
from __future__ import annotations

import argparse
import sys


def load(path):
    d, ok = {}, False
    for line in open(path, encoding="ascii", errors="replace"):
        f = line.split()
        if f[:1] == ["m"]:
            d[(f[1], int(f[2]))] = int(f[3], 16)
        ok = ok or f == ["result", "ok"]
    return d, ok


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("host")
    ap.add_argument("target")
    ap.add_argument("--label", default="target")
    ap.add_argument("--max-ulp", type=int, default=1)
    a = ap.parse_args()
    h, ok_h = load(a.host)
    t, ok_t = load(a.target)
    if not (ok_h and ok_t and h.keys() == t.keys()):
        print(f"compare_libm {a.label}: FAILED (a run did not finish)")
        return 1
    parts, worst = [], 0
    for fn in sorted({k[0] for k in h}):
        keys = [k for k in h if k[0] == fn]
        diffs = [abs(h[k] - t[k]) for k in keys]  # same sign: the bit patterns' distance
        n = sum(1 for x in diffs if x)
        worst = max(worst, max(diffs))
        parts.append(f"{fn} {n}/{len(keys)} differ (max {max(diffs)} ulp)")
    print(f"compare_libm {a.label} vs host: " + ", ".join(parts))
    return 0 if worst <= a.max_ulp else 1


if __name__ == "__main__":
    sys.exit(main())
