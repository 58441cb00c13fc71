"""Throughput of the sweep engine: ``python -m foptsmc.sweep.bench --out FILE.json``.

Measured (and written as JSON, with the machine and its load average):

* ``throughput``: the same sweep of ``--runs`` FoPtSMC runs of ``--t-final`` s (PUMA 560,
  paper's trajectory, dt = 1e-4, random initial conditions) on a LocalCluster of 1 and of
  2 worker processes: runs/s with and without the cluster's start-up, the speed-up, and
  the share of a core each worker got (CPU time / wall time: other processes on the
  machine lower it, and the speed-up with it); with ``--repeats R`` the two are measured
  R times alternately and the best of each is reported;
* ``per_task_overhead``: tasks of one 2-sample run (1e-4 s of simulated time, batch size
  1) on one worker, against the same runs in-process: the cost of a task round trip
  (scheduling, serialisation, the driver writing nothing);
* ``control_before`` / ``control_after``: a pure-Python loop in 1, then 2 processes -- the
  speed-up the machine offers at that moment, to read the sweep's against;
* ``estimate_1e6_runs``: what a 10^6-run map of such runs costs on N cores, from the
  measured in-worker time per run and the measured parallel efficiency.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import time


def _machine() -> dict:
    cpu = platform.processor()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:  # pragma: no cover
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "platform": platform.platform()}


def _load() -> list[float] | None:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return None


def _burn(n: int) -> tuple[float, float]:
    """(CPU s, wall s) of a pure-Python loop: the control of the machine's parallelism."""
    c, w = time.process_time(), time.perf_counter()
    x = 0
    for i in range(n):
        x += i * i
    return time.process_time() - c, time.perf_counter() - w


def control(n: int = 20_000_000) -> dict:
    """The same CPU-bound loop in 1 process, then in 2 at once: the speed-up the machine
    itself offers right now (1.0 when other processes hold the second core)."""
    import multiprocessing as mp
    w1 = time.perf_counter()
    _burn(n)
    w1 = time.perf_counter() - w1
    ctx = mp.get_context("spawn")
    with ctx.Pool(2) as pool:
        pool.map(_burn, [1000, 1000])  # start-up outside the timing
        w2 = time.perf_counter()
        cpu = pool.map(_burn, [n, n])
        w2 = time.perf_counter() - w2
    return {"one_process_s": w1, "two_processes_s": w2,
            "machine_speedup_2_vs_1": 2 * w1 / w2,
            "core_share_per_process": sum(c for c, _ in cpu) / (2 * w2)}


def study(runs: int, t_final: float, batch_size: int, dt: float = 1e-4) -> dict:
    return {"sweep": {"name": "bench", "mode": "random", "samples": runs, "seed": 2026,
                      "batch_size": batch_size},
            "run": {"t_final": t_final, "dt": dt},
            "controllers": [{"label": "foptsmc", "kind": "foptsmc"}],
            "axes": {"q0_offset": {"uniform": [-1.0, 1.0]}, "qd0": {"uniform": [-1.0, 1.0]}}}


def report_overhead(report: dict, batch_size: int) -> float:
    """Per-run share of the per-task overhead (s)."""
    return max(report["per_task_overhead"]["overhead_s_per_task"], 0.0) / batch_size


def main(argv=None) -> int:
    from . import engine, load
    from .store import rows_identical

    ap = argparse.ArgumentParser(prog="python -m foptsmc.sweep.bench", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="results/sweep_bench.json")
    ap.add_argument("--runs", type=int, default=300)
    ap.add_argument("--t-final", type=float, default=10.0)
    ap.add_argument("--batch-size", type=int, default=8)
    ap.add_argument("--overhead-tasks", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=1,
                    help="measure 1 and 2 workers this many times, alternated; the best "
                         "of each is reported (all are in the JSON)")
    args = ap.parse_args(argv)

    report = {"machine": _machine(), "date": time.strftime("%Y-%m-%d %H:%M:%S"),
              "load_average_before": _load(),
              "command": "python -m foptsmc.sweep.bench " + " ".join(
                  argv if argv is not None else __import__("sys").argv[1:])}
    spec = load(study(args.runs, args.t_final, args.batch_size))
    tables = {}
    report["throughput"] = {"runs": args.runs, "t_final_s": args.t_final, "dt": 1e-4,
                            "batch_size": args.batch_size}
    report["control_before"] = control()
    runs_of = {1: [], 2: []}
    for w in [1, 2] * args.repeats:  # alternated: a load spike hits both counts alike
        out = engine.execute(spec, workers=w, progress=False)
        st = out.stats
        in_worker = sum(out.table["wall_time_s"].to_pylist())
        cpu = sum(out.table["cpu_time_s"].to_pylist())
        compute = st["elapsed_s"] - st["cluster_start_s"]
        runs_of[w].append({
            "elapsed_s": st["elapsed_s"], "cluster_start_s": st["cluster_start_s"],
            "runs_per_s_total": args.runs / st["elapsed_s"],
            "runs_per_s_after_start": args.runs / compute,
            "in_worker_s_per_run": in_worker / args.runs,
            "in_worker_cpu_s_per_run": cpu / args.runs,
            # CPU time the workers got / (elapsed x workers): below 1 when other processes
            # share the cores (the speed-up can then not reach the worker count)
            "core_share_per_worker": cpu / (compute * w),
            "load_average_after": _load()})
        tables[w] = out.table
        print(f"{w} worker(s): {args.runs} runs in {st['elapsed_s']:.1f} s "
              f"({args.runs / compute:.2f} runs/s after a {st['cluster_start_s']:.1f} s "
              f"start), {in_worker / args.runs * 1e3:.1f} ms per run in the worker "
              f"({cpu / args.runs * 1e3:.1f} ms CPU; each worker got "
              f"{100 * cpu / (compute * w):.0f}% of a core)")
    for w in (1, 2):  # the best repeat of each (the least disturbed by other processes)
        best = max(runs_of[w], key=lambda r: r["runs_per_s_after_start"])
        report["throughput"][f"workers_{w}"] = best | {"repeats": runs_of[w]}
    t1, t2 = (report["throughput"][f"workers_{w}"] for w in (1, 2))
    speedup = t2["runs_per_s_after_start"] / t1["runs_per_s_after_start"]
    report["throughput"]["speedup_2_vs_1"] = speedup
    report["throughput"]["speedup_2_vs_1_total"] = t2["runs_per_s_total"] / \
        t1["runs_per_s_total"]
    same = rows_identical(tables[1], tables[2])
    report["throughput"]["rows_identical_1_vs_2_workers"] = bool(same)
    print(f"speed-up 2 vs 1 workers: {speedup:.2f}x (rows identical: {same})")

    # per-task overhead: tiny runs, one per task
    tiny = load(study(args.overhead_tasks, 1e-4, 1))
    local = engine.execute(tiny, workers=0, progress=False)
    one = engine.execute(tiny, workers=1, progress=False)
    per_local = local.stats["elapsed_s"] / args.overhead_tasks
    per_task = (one.stats["elapsed_s"] - one.stats["cluster_start_s"]) / args.overhead_tasks
    report["per_task_overhead"] = {
        "tasks": args.overhead_tasks, "in_process_s_per_run": per_local,
        "dask_s_per_task": per_task, "overhead_s_per_task": per_task - per_local,
        "overhead_fraction_of_a_batch": (per_task - per_local)
        / (args.batch_size * t1["in_worker_s_per_run"])}
    print(f"per-task overhead: {(per_task - per_local) * 1e3:.2f} ms "
          f"({100 * report['per_task_overhead']['overhead_fraction_of_a_batch']:.2f}% of a "
          f"batch of {args.batch_size} runs of {args.t_final:g} s)")

    per_run = t1["in_worker_cpu_s_per_run"]
    eff = speedup / 2
    report["estimate_1e6_runs"] = {
        "s_per_run_one_core": 1 / t1["runs_per_s_after_start"],
        "cpu_s_per_run": per_run,
        "parallel_efficiency_measured_2_cores": eff,
        "hours_on_measured_efficiency": {
            str(n): 1e6 / (n * min(eff, 1.0) * t1["runs_per_s_after_start"]) / 3600
            for n in (2, 16, 64, 256)},
        "hours_on_dedicated_cores": {
            str(n): 1e6 * (per_run + report_overhead(report, args.batch_size)) / n / 3600
            for n in (2, 16, 64, 256)},
        "note": f"{args.t_final:g} s runs at dt = 1e-4 (PUMA 560). 'measured efficiency': the "
                "1-worker rate x N x the measured 2-worker efficiency (on this shared "
                "machine, including other users' load); 'dedicated cores': the CPU time "
                "per run in a worker plus the per-task overhead shared by a batch, N cores "
                "doing nothing else (the batches are independent; the driver only writes "
                "one Parquet file per batch)",
    }
    report["control_after"] = control()
    print("control (pure-Python loop, 1 vs 2 processes): machine speed-up "
          f"{report['control_before']['machine_speedup_2_vs_1']:.2f}x before, "
          f"{report['control_after']['machine_speedup_2_vs_1']:.2f}x after")
    report["load_average_after"] = _load()
    path = pathlib.Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(report, indent=2))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
