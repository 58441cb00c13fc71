"""Compare the paper's loop as an emulated image ran it with the host's run (embedded/paper_loop.c).

    python3 embedded/compare_logs.py HOST.txt TARGET.txt --label m7-double --tol-q 1e-6

Prints one line: bit-identical or not (the FNV-1a hash of every sample), the first logged
sample that differs, and the largest differences of q (rad), qd (rad/s), tau (N m) and
sigma over the logged samples; exits 1 when max |dq| exceeds --tol-q (or when either run
failed, or, with --identical, when any sample differs).  Standard library only.
"""
from __future__ import annotations

import argparse
import struct
import sys


def load(path: str) -> dict:
    rows: dict = {}
    out: dict = {"rows": rows}
    for line in open(path, encoding="ascii", errors="replace"):
        f = line.split()
        if not f:
            continue
        if f[0] == "s":
            rows[int(f[1])] = [struct.unpack(">d", bytes.fromhex(h))[0] for h in f[2:14]]
        elif f[0] in ("hash", "max_e_after", "result", "samples"):
            out[f[0]] = f[1]
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("host")
    ap.add_argument("target")
    ap.add_argument("--label", default="target")
    ap.add_argument("--tol-q", type=float, required=True, help="bound on max |dq| (rad)")
    ap.add_argument("--identical", action="store_true",
                    help="fail unless every sample is bit-identical (the hashes agree)")
    a = ap.parse_args()
    h, t = load(a.host), load(a.target)
    if h.get("result") != "ok" or t.get("result") != "ok" or h.get("samples") != t.get("samples"):
        print(f"compare {a.label}: FAILED (a run did not finish: host {h.get('result')}, "
              f"target {t.get('result')})")
        return 1
    common = sorted(set(h["rows"]) & set(t["rows"]))
    names = ("q", "qd", "tau", "sigma")
    worst = {n: 0.0 for n in names}
    first = None
    for k in common:
        for j, n in enumerate(names):
            for i in range(3):
                d = abs(h["rows"][k][3 * j + i] - t["rows"][k][3 * j + i])
                worst[n] = max(worst[n], d)
                if d != 0 and first is None:
                    first = k
    ident = h["hash"] == t["hash"]
    me = lambda o: struct.unpack(">d", bytes.fromhex(o["max_e_after"]))[0]
    ok = worst["q"] <= a.tol_q and (ident or not a.identical)
    print(f"compare {a.label}: {'bit-identical' if ident else 'differs'} over "
          f"{h['samples']} samples ({len(common)} logged); first differing logged sample "
          f"{first}; max |dq| {worst['q']:.3e} rad (bound {a.tol_q:.0e}), |dqd| "
          f"{worst['qd']:.3e} rad/s, |dtau| {worst['tau']:.3e} N m, |dsigma| "
          f"{worst['sigma']:.3e}; max|e| after T1+T2 host {me(h):.3e} target {me(t):.3e} "
          f"-> {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
