"""Running a sweep: batches of runs as tasks, in this process or on Dask.

``execute(spec, out=..., workers=N)`` starts a ``dask.distributed.LocalCluster`` of N
single-threaded worker processes; ``scheduler="tcp://host:8786"`` uses a running cluster
(``dask scheduler`` + ``dask worker``) instead; ``workers=0`` runs the batches here, one
after the other (no Dask).  At most a few batches per worker thread are in flight, so the
scheduler's memory stays small for any number of runs; each finished batch is written to
the output folder (when given) as it arrives, so an interrupted sweep resumes.
"""
from __future__ import annotations

import dataclasses
import logging
import os
import time

from .. import _extras

pa = _extras.require("pyarrow", "foptsmc sweep")

from .run import run_batch
from .spec import Plan, Spec, expand
from .store import Store, SweepError, to_table


@dataclasses.dataclass
class Outcome:
    """A finished sweep: all rows (sorted by run) and how it ran."""

    table: pa.Table
    plan: Plan
    stats: dict


def _bar(total: int, initial: int, desc: str, progress: bool):
    from tqdm import tqdm
    # disable=None: no bar when stderr is not a terminal (logs, CI, pipes).
    return tqdm(total=total, initial=initial, desc=desc, unit="run",
                disable=None if progress else True)


def _client(workers: int | None, scheduler: str | None):
    """(client, cluster or None)."""
    distributed = _extras.require("dask.distributed", "a sweep on Dask")
    Client, LocalCluster = distributed.Client, distributed.LocalCluster
    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise SweepError(f"--scheduler {scheduler!r}: cannot connect ({exc})") from None
        client.wait_for_workers(1, timeout=60)
        return client, None
    n = workers or os.cpu_count() or 1
    # The worker processes ignore SIGINT (sweep/worker_setup.py, a Dask preload): Ctrl-C
    # reaches this process, which stops the cluster and reports in one line, instead of
    # every worker printing a KeyboardInterrupt traceback.
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR,
                           preload=["foptsmc.sweep.worker_setup"])
    return Client(cluster), cluster


def execute(spec: Spec, out=None, workers: int | None = None, scheduler: str | None = None,
            progress: bool = True, desc: str = "sweep") -> Outcome:
    """Run every batch of ``spec`` that is not in ``out`` yet; return all rows."""
    plan = expand(spec)
    store = Store(out, spec).open() if out is not None else None
    done = store.done() if store else set()
    todo = [b for b in range(plan.batches) if b not in done]
    rows_done = sum(len(plan.batch(b)["run"]) for b in done)
    held: dict[int, dict] = {}
    t0 = time.perf_counter()
    stats = {"runs": plan.runs, "batches": plan.batches, "batch_size": spec.batch_size,
             "batches_skipped": len(done), "batches_run": len(todo),
             "executor": "local" if workers == 0 and not scheduler else "dask",
             "scheduler": scheduler, "workers": None}

    def finish(b: int, rows: dict):
        if store:
            store.write(b, rows)
        else:
            held[b] = rows

    bar = _bar(plan.runs, rows_done, desc, progress)
    try:
        if stats["executor"] == "local":
            stats["workers"] = 0
            for b in todo:
                rows = run_batch(spec.data, plan.batch(b))
                finish(b, rows)
                bar.update(len(rows["run"]))
        elif todo:
            from dask.distributed import as_completed
            tc = time.perf_counter()
            client, cluster = _client(workers, scheduler)
            stats["cluster_start_s"] = time.perf_counter() - tc
            try:
                threads = sum(client.nthreads().values())
                stats["workers"] = len(client.nthreads())
                stats["threads"] = threads
                window = 2 * threads + 2
                queue = iter(todo)
                submitted = {}

                def submit():
                    b = next(queue, None)
                    if b is None:
                        return None
                    fut = client.submit(run_batch, spec.data, plan.batch(b),
                                        key=f"foptsmc-sweep-{spec.digest[:16]}-{b}",
                                        retries=1)
                    submitted[fut.key] = b
                    return fut

                first = [f for f in (submit() for _ in range(window)) if f is not None]
                pending = as_completed(first)
                for fut in pending:
                    rows = fut.result()
                    b = submitted.pop(fut.key)
                    fut.release()
                    finish(b, rows)
                    bar.update(len(rows["run"]))
                    nxt = submit()
                    if nxt is not None:
                        pending.add(nxt)
            except KeyboardInterrupt:
                # Stopping the cluster mid-task logs errors of cancelled tasks: silence
                # them; the caller reports the interruption in one line.
                for name in ("distributed", "tornado", "asyncio"):
                    logging.getLogger(name).setLevel(logging.CRITICAL + 1)
                raise
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
    finally:
        bar.close()
    stats["elapsed_s"] = time.perf_counter() - t0
    stats["cluster_start_s"] = stats.get("cluster_start_s", 0.0)
    runs_run = plan.runs - rows_done
    stats["runs_run"] = runs_run
    stats["runs_per_s"] = runs_run / stats["elapsed_s"] if runs_run else None
    if store:
        table = store.read(plan.batches)
        store.write_results(table)
    else:
        table = pa.concat_tables(to_table(held[b]) for b in range(plan.batches)) \
            .sort_by("run")
    return Outcome(table=table, plan=plan, stats=stats)
