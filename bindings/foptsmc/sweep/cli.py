"""``foptsmc sweep SPEC --out DIR [--workers N] [--scheduler ADDRESS]``."""
from __future__ import annotations

import os
import pathlib
import sys


def add_parser(sub, positive_int, out_dir) -> None:
    """Register the ``sweep`` subcommand on the argparse subparsers ``sub``."""
    p = sub.add_parser("sweep", help="a parameter sweep (TOML spec) on Dask: Parquet rows, "
                                     "summary, maps")
    p.add_argument("spec", metavar="SPEC", help="the sweep spec (TOML file)")
    p.add_argument("--out", type=out_dir, required=True, metavar="DIR",
                   help="output folder; rerun the same command to resume an interrupted "
                        "sweep")
    p.add_argument("--workers", type=positive_int, default=None, metavar="N",
                   help=f"local Dask worker processes (default: the number of cores, "
                        f"{os.cpu_count()})")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (e.g. tcp://127.0.0.1:8786) instead of a "
                        "local cluster")
    p.add_argument("--in-process", action="store_true",
                   help="run the batches in this process, without Dask")
    p.set_defaults(func=run_command)


def run_command(args) -> int:
    from .. import _extras
    from ..cli import CLIError, _progress

    _extras.require("matplotlib", "foptsmc sweep (its maps)")  # before any run
    from . import engine, load, report

    if args.scheduler and (args.workers or args.in_process):
        raise CLIError("--scheduler uses the cluster's workers: not with --workers or "
                       "--in-process")
    if args.in_process and args.workers:
        raise CLIError("--in-process runs without workers: not with --workers")
    spec = load(pathlib.Path(args.spec))
    workers = 0 if args.in_process else args.workers
    try:
        outcome = engine.execute(spec, out=args.out, workers=workers,
                                 scheduler=args.scheduler, progress=_progress())
    except KeyboardInterrupt:
        from .spec import expand
        from .store import Store
        done = len(Store(args.out, spec).done())
        print(f"foptsmc sweep: interrupted; {done} of {expand(spec).batches} batches are in "
              f"{args.out}: rerun the same command to resume", file=sys.stderr)
        return 130
    st = outcome.stats
    where = (f"on {args.scheduler}" if args.scheduler else "in this process"
             if workers == 0 else f"on {st['workers']} local workers")
    if st["batches_run"] == 0:
        print(f"sweep {spec.data['sweep']['name']!r}: all {st['batches']} batches of "
              f"{st['runs']} runs were already in {args.out}")
    else:
        print(f"sweep {spec.data['sweep']['name']!r}: {st['runs_run']} runs "
              f"({st['batches_run']} batches; {st['batches_skipped']} already done) {where} "
              f"in {st['elapsed_s']:.1f} s, {st['runs_per_s']:.2f} runs/s")
    paths = [pathlib.Path(args.out) / "results.parquet"]
    paths += report.write(outcome.table, spec, st, args.out)
    print((pathlib.Path(args.out) / "summary.md").read_text())
    for p in paths:
        print(f"wrote {p}")
    return 0
