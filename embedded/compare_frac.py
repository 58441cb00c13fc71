"""Compare embedded/frac_error.c's output of two builds (a single-precision target's
against the double host's): the largest error of D^alpha and D^(1+alpha) per order,
absolute and relative to the largest magnitude of that series.

    python3 embedded/compare_frac.py DOUBLE.txt FLOAT.txt --label m4f-float --tol 1e-3

Exits 1 when a relative error exceeds --tol or a run failed.  Standard library only.
"""
from __future__ import annotations

import argparse
import struct
import sys


def load(path):
    rows, ok = {}, False
    for line in open(path, encoding="ascii", errors="replace"):
        f = line.split()
        if f[:1] == ["f"]:
            rows[(int(f[1]), int(f[2]))] = tuple(struct.unpack(">d", bytes.fromhex(h))[0] for h in f[3:5])
        ok = ok or f == ["result", "ok"]
    return rows, ok


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("ref")
    ap.add_argument("other")
    ap.add_argument("--label", default="float")
    ap.add_argument("--tol", type=float, required=True)
    a = ap.parse_args()
    r, ok_r = load(a.ref)
    o, ok_o = load(a.other)
    if not (ok_r and ok_o and r.keys() == o.keys()):
        print(f"compare_frac {a.label}: FAILED (a run did not finish)")
        return 1
    bad = False
    for order in sorted({k[0] for k in r}):
        keys = [k for k in r if k[0] == order]
        parts = []
        for j, name in enumerate(("D^a", "D^(1+a)")):
            scale = max(abs(r[k][j]) for k in keys)
            err = max(abs(r[k][j] - o[k][j]) for k in keys)
            rel = err / scale if scale else 0.0
            bad = bad or rel > a.tol
            parts.append(f"{name} max err {err:.2e} (rel. to max |{name}| {scale:.3g}: {rel:.2e})")
        print(f"compare_frac {a.label} alpha={order / 100:g}: " + "; ".join(parts))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
