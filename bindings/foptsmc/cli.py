"""Command line of foptsmc.

  foptsmc reproduce         the paper's Section 4: figures, data and metrics table (main job)
  foptsmc montecarlo        the predefined-time bound from many initial conditions
  foptsmc run               one scenario run with a short summary
  foptsmc bench             latency and throughput (C, cffi, Python, CasADi), real-time loop
  foptsmc bench-fractional  fractional engine only: cost per step and accuracy
"""
from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np


def _cmd_run(args) -> int:
    import foptsmc

    params = foptsmc.FoPtSMCParams()
    t1, t2 = foptsmc.predefined_time_bound(params)
    t0 = time.perf_counter()
    res = foptsmc.simulate(backend=args.backend, t_final=args.t_final, dt=args.dt,
                           params=params, progress=args.backend == "python")
    wall = time.perf_counter() - t0
    e_after = res.max_abs_error_after(t1 + t2)
    peak = np.abs(res.tau).max(axis=0)
    print(f"FoPtSMC, PUMA 560 (3 joints), paper Section 4 / Table 1; backend: {args.backend}")
    print(f"  {len(res.t)} samples, dt = {args.dt:g} s, t_final = {args.t_final:g} s, "
          f"wall time {wall:.3f} s")
    print(f"  predefined-time bound T1 + T2 = {t1:.4f} + {t2:.4f} = {t1 + t2:.4f} s")
    print(f"  max |e| for t >= T1 + T2: {e_after:.3e} rad")
    print("  peak |tau| (N m): " + "  ".join(f"{v:.1f}" for v in peak))
    print("  (peaks come from the start-up transient and the D^(1+alpha) sign(e) impulses "
          "of the printed law; see README)")
    if args.out:
        out = pathlib.Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = out / f"paper_{args.backend}.npz"
        np.savez(path, t=res.t, q=res.q, qd=res.qd, q_des=res.q_des, qd_des=res.qd_des,
                 e=res.e, tau=res.tau, sigma=res.sigma)
        print(f"  data written to {path}")
    return 0


def _cmd_reproduce(args) -> int:
    from . import reproduce

    print(f"reproducing the paper's Section 4 ({args.t_final:g} s at 10 kHz, in C) ...")
    result = reproduce.reproduce(out=args.out, t_final=args.t_final, match=not args.no_match,
                                 progress=True)
    md = next(p for p in result["files"] if p.name == "metrics.md")
    print(md.read_text())
    for path in result["files"]:
        print(f"wrote {path}")
    print(f"output folder: {pathlib.Path(args.out).resolve()}")
    return 0


def _cmd_montecarlo(args) -> int:
    from . import montecarlo

    report = montecarlo.run(n=args.n, seed=args.seed, band=args.band, t_final=args.t_final)
    for name, s in report["summary"].items():
        print(f"{name:8s}: {100 * s['fraction_inside_band_after_bound']:.1f}% of {args.n} "
              f"inside |e| < {args.band:g} rad from T1 + T2 = {report['bound']:.4f} s on; "
              f"settling time median {s['settling_time_median']}, max "
              f"{s['settling_time_max']} s; never settled {s['never_settled']}, "
              f"failed {s['failed_runs']}")
    for path in montecarlo.write(report, pathlib.Path(args.out)):
        print(f"wrote {path}")
    return 0


def _cmd_bench(args) -> int:
    from . import bench

    report = bench.run(quick=args.quick, realtime=args.realtime)
    for path in bench.write(report, pathlib.Path(args.out)):
        print(f"wrote {path}")
    print(bench.to_markdown(report))
    return 0


def _cmd_bench_fractional(args) -> int:
    from . import bench_fractional

    n = 100_000 if args.quick else 1_000_000
    print(f"fractional engine benchmark: {n:,} steps")
    report = bench_fractional.run(n_steps=n)
    for path in bench_fractional.write(report, pathlib.Path(args.out)):
        print(f"wrote {path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="foptsmc", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the paper's scenario and print a summary")
    r.add_argument("--t-final", type=float, default=10.0, help="duration (s), default 10")
    r.add_argument("--dt", type=float, default=1e-4, help="controller period (s), default 1e-4")
    r.add_argument("--backend", choices=("c", "python"), default="c")
    r.add_argument("--out", help="folder for the run's data (NPZ)")
    r.set_defaults(func=_cmd_run)
    rp = sub.add_parser("reproduce", help="the paper's figures 2-4 and a metrics table")
    rp.add_argument("--out", default="results/reproduce", help="output folder")
    rp.add_argument("--t-final", type=float, default=10.0, help="duration (s), default 10")
    rp.add_argument("--no-match", action="store_true",
                    help="skip the peak-torque-matched baseline")
    rp.set_defaults(func=_cmd_reproduce)
    mc = sub.add_parser("montecarlo", help="settling times from random initial conditions")
    mc.add_argument("--n", type=int, default=200, help="initial conditions, default 200")
    mc.add_argument("--seed", type=int, default=1)
    mc.add_argument("--band", type=float, default=1e-3, help="error band (rad), default 1e-3")
    mc.add_argument("--t-final", type=float, default=6.0, help="duration (s), default 6")
    mc.add_argument("--out", default="results/montecarlo", help="output folder")
    mc.set_defaults(func=_cmd_montecarlo)
    bb = sub.add_parser("bench", help="timing benchmarks, written as JSON and Markdown")
    bb.add_argument("--out", default="results/bench", help="output folder")
    bb.add_argument("--quick", action="store_true", help="short smoke run (CI)")
    bb.add_argument("--realtime", type=float, metavar="SECONDS",
                    help="also run the wall-clock 10 kHz loop for SECONDS")
    bb.set_defaults(func=_cmd_bench)
    b = sub.add_parser("bench-fractional", help="fractional engine: cost and accuracy")
    b.add_argument("--out", default="results", help="output folder, default results/")
    b.add_argument("--quick", action="store_true", help="1e5 steps instead of 1e6")
    b.set_defaults(func=_cmd_bench_fractional)
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        print(f"foptsmc: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
