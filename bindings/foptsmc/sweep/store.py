"""The output folder of a sweep: the spec it belongs to, one Parquet file per finished
batch, and the merged results.

::

    DIR/spec.json                 the normalised spec and its digest (sha256)
    DIR/batches/batch-000012.parquet   rows of batch 12, written when it finished
    DIR/results.parquet           all rows, sorted by run index (written at the end)

A batch file appears atomically (written to a temporary name, then renamed), so a sweep
interrupted at any moment leaves only complete batches; rerunning the same command skips
them.  A folder that belongs to another spec is refused.
"""
from __future__ import annotations

import json
import os
import pathlib

from .. import _extras
from ..errors import FoptsmcError

pa = _extras.require("pyarrow", "foptsmc sweep")
pq = _extras.require("pyarrow.parquet", "foptsmc sweep")

from .spec import Spec


class SweepError(FoptsmcError, ValueError):
    """A sweep cannot run as asked (e.g. --out holds another spec's results): a
    :class:`~foptsmc.FoptsmcError` (and, as before, a ``ValueError``)."""


def to_table(rows: dict) -> pa.Table:
    """Rows (a dict of equal-length columns) as an Arrow table."""
    return pa.table({k: pa.array(v) for k, v in rows.items()})


def rows_identical(a: pa.Table, b: pa.Table, ignore=("wall_time_s", "cpu_time_s")) -> bool:
    """Same columns and, except ``ignore`` (the timings), the same values bit for bit (NaN included)."""
    import numpy as np
    if a.column_names != b.column_names or a.num_rows != b.num_rows:
        return False
    for name in a.column_names:
        if name in ignore:
            continue
        x = a[name].to_numpy(zero_copy_only=False)
        y = b[name].to_numpy(zero_copy_only=False)
        if x.dtype == np.float64 and y.dtype == np.float64:
            if not np.array_equal(x.view(np.int64), y.view(np.int64)):
                return False
        elif list(x) != list(y):
            return False
    return True


class Store:
    """Batch files under ``out`` for the sweep ``spec``."""

    def __init__(self, out, spec: Spec):
        self.out = pathlib.Path(out)
        self.spec = spec
        self.batch_dir = self.out / "batches"

    def open(self) -> "Store":
        """Create the folder, or check that it belongs to this spec."""
        if self.out.exists() and not self.out.is_dir():
            raise SweepError(f"--out {str(self.out)!r} exists and is not a folder")
        meta = self.out / "spec.json"
        if meta.exists():
            try:
                old = json.loads(meta.read_text())["digest"]
            except (ValueError, KeyError) as exc:
                raise SweepError(f"{meta} is not a sweep's spec.json ({exc}); use another "
                                 "--out") from None
            if old != self.spec.digest:
                raise SweepError(
                    f"--out {str(self.out)!r} holds the results of another sweep spec "
                    f"(digest {old[:12]}, this spec {self.spec.digest[:12]}); a changed spec "
                    "needs another --out folder (or delete the old one)")
        elif self.out.is_dir() and any(self.out.iterdir()):
            raise SweepError(f"--out {str(self.out)!r} is not empty and holds no sweep "
                             "(no spec.json); use an empty or new folder")
        self.batch_dir.mkdir(parents=True, exist_ok=True)
        if not meta.exists():
            tmp = meta.with_suffix(".tmp")
            tmp.write_text(json.dumps({"digest": self.spec.digest, "spec": self.spec.data},
                                      indent=1))
            os.replace(tmp, meta)
        return self

    def path(self, b: int) -> pathlib.Path:
        return self.batch_dir / f"batch-{b:06d}.parquet"

    def done(self) -> set[int]:
        """Indices of the batches already written; SweepError naming the file if one is
        not a readable Parquet file (batches are written atomically: only damage from
        outside makes one, and deleting it makes the next run recompute it)."""
        out = set()
        for p in self.batch_dir.glob("batch-*.parquet"):
            try:
                b = int(p.stem.split("-")[1])
            except ValueError:
                continue
            try:
                pq.read_metadata(p)
            except Exception as exc:  # Arrow, OS, and UnicodeDecodeError (found by fuzzing)
                raise _corrupt(p, exc) from None
            out.add(b)
        return out

    def write(self, b: int, rows: dict) -> None:
        """Write batch ``b`` atomically."""
        tmp = self.batch_dir / f".batch-{b:06d}.parquet.tmp"
        pq.write_table(to_table(rows), tmp)
        os.replace(tmp, self.path(b))

    def read(self, batches: int) -> pa.Table:
        """All rows of batches 0 .. batches - 1, sorted by run index."""
        missing = sorted(set(range(batches)) - self.done())
        if missing:
            raise SweepError(f"{len(missing)} batch(es) missing in {self.batch_dir} "
                             f"(first: {missing[0]})")
        tables = []
        for b in range(batches):
            try:
                tables.append(pq.read_table(self.path(b)))
            except Exception as exc:  # whatever a damaged file makes the reader raise
                raise _corrupt(self.path(b), exc) from None
        return pa.concat_tables(tables).sort_by("run")

    def write_results(self, table: pa.Table) -> pathlib.Path:
        path = self.out / "results.parquet"
        tmp = self.out / ".results.parquet.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, path)
        return path


def _corrupt(path: pathlib.Path, exc: Exception) -> "SweepError":
    return SweepError(f"batch file {path} is damaged ({type(exc).__name__}: "
                      f"{str(exc)[:200]}); delete it and run the sweep again: the batch is "
                      "recomputed (runs are deterministic)")
