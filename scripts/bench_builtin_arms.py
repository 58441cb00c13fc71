"""A/B of the built-in UR5 and Panda (compiled into libfoptsmc) against the same shipped URDF
built through the robot cache (what Robot.ur5() / Robot.panda() loaded before): controller,
plant and closed-loop step medians of fop_bench_loop, the two alternated over several rounds
in one process (docs/packaging.md).  Writes JSON; prints a Markdown table.

    .venv/bin/python scripts/bench_builtin_arms.py [--rounds 7] [--cycles 20000] \
        [--cache-first] [--out build/bench-builtin-arms.json]
"""
from __future__ import annotations

import argparse
import json
import pathlib
import platform
import statistics
import time

import foptsmc
from foptsmc import bench, robots


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--cycles", type=int, default=20000)
    ap.add_argument("--cache-first", action="store_true",
                    help="time the cache's build first in each round (order check)")
    ap.add_argument("--out", type=pathlib.Path,
                    default=pathlib.Path("build/bench-builtin-arms.json"))
    args = ap.parse_args()
    out = {"machine": platform.processor() or platform.machine(), "cache_first": args.cache_first,
           "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
           "cycles": args.cycles, "rounds": args.rounds, "arms": {}}
    for name in ("ur5", "panda"):
        entry = robots.BUILTIN[name]
        pair = {"builtin": foptsmc.Robot.builtin(name),
                "cache": foptsmc.Robot.from_urdf(robots.path(name), name=name,
                                                 home=entry["home"])}
        if args.cache_first:
            pair = {"cache": pair["cache"], "builtin": pair["builtin"]}
        rows = {k: {"controller": [], "plant": [], "loop": []} for k in pair}
        for _ in range(args.rounds):
            for kind, robot in pair.items():
                r = bench.bench_robot_steps(robot, args.cycles, warm=2000)
                rows[kind]["controller"].append(r["controller_step_ns"]["median"])
                rows[kind]["plant"].append(r["plant_rk4_step_ns"]["median"])
                rows[kind]["loop"].append(r["closed_loop_step_ns"]["median"])
        out["arms"][name] = {kind: {part: {"median_of_rounds": statistics.median(v),
                                           "rounds": v} for part, v in parts.items()}
                             for kind, parts in rows.items()}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=2) + "\n")
    print("| arm | step | built in (ns) | cache (ns) | built in / cache |")
    print("|---|---|---|---|---|")
    for name, kinds in out["arms"].items():
        for part in ("controller", "plant", "loop"):
            b = kinds["builtin"][part]["median_of_rounds"]
            c = kinds["cache"][part]["median_of_rounds"]
            print(f"| {name} | {part} | {b:.0f} | {c:.0f} | {b / c:.3f} |")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
