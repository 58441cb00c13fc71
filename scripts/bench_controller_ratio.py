"""Controller-step ratio robot / PUMA 560 in one run (issue 23's third target).

    .venv/bin/python scripts/bench_controller_ratio.py [ROUNDS] [CYCLES] [ROBOT...]

``foptsmc.bench.bench_robot_steps`` (``fop_bench_loop``: the FoPtSMC controller and the RK4
plant in the closed loop on the robot's default trajectory) for the PUMA 560 and each robot
(default panda), alternated ROUNDS times (default 7) with CYCLES cycles each (default
50 000); prints each round's medians and the median over rounds of the controller and
plant steps and of the ratio robot / puma560 (ns)."""
import statistics
import sys

from foptsmc import bench

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 7
cycles = int(sys.argv[2]) if len(sys.argv) > 2 else 50_000
robots = sys.argv[3:] or ["panda"]
rows = {name: {"controller": [], "plant": []} for name in ["puma560", *robots]}
for r in range(rounds):
    for name in rows:
        s = bench.bench_robot_steps(name, cycles, warm=5000)
        rows[name]["controller"].append(s["controller_step_ns"]["median"])
        rows[name]["plant"].append(s["plant_rk4_step_ns"]["median"])
    print(f"round {r + 1}: " + "  ".join(
        f"{k} controller {v['controller'][-1]:.0f} plant {v['plant'][-1]:.0f}"
        for k, v in rows.items()), flush=True)
ref = statistics.median(rows["puma560"]["controller"])
for name, v in rows.items():
    c, p = statistics.median(v["controller"]), statistics.median(v["plant"])
    ratios = [a / b for a, b in zip(v["controller"], rows["puma560"]["controller"])]
    print(f"{name}: controller step {c:.0f} ns, plant step {p:.0f} ns, controller / puma560 "
          f"{c / ref:.2f} (per round: {min(ratios):.2f}-{max(ratios):.2f})")
