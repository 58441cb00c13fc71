"""Parameter sweeps of closed-loop runs, fanned out with Dask (``foptsmc sweep``).

* :mod:`.spec` -- the sweep specification (TOML or dict): checked, normalised, expanded
  into a :class:`~.spec.Plan` of runs whose inputs are all fixed up front;
* :mod:`.run` -- one task: a batch of runs in a worker process, one row per run;
* :mod:`.store` -- the output folder: a Parquet file per finished batch (resumable);
* :mod:`.engine` -- batches as Dask tasks (LocalCluster or ``--scheduler``) or in-process;
* :mod:`.report` -- summary table and maps (figures);
* :mod:`.cli` -- the ``foptsmc sweep`` subcommand.
"""
from __future__ import annotations

from .spec import Plan, Spec, SpecError, expand, load
from .store import SweepError

__all__ = ["Plan", "Spec", "SpecError", "SweepError", "expand", "load", "execute"]


def execute(spec, out=None, workers=None, scheduler=None, progress=True, desc="sweep"):
    """Load ``spec`` (a :class:`Spec`, a TOML path or a dict) and run it; see
    :func:`foptsmc.sweep.engine.execute`."""
    from . import engine
    if not isinstance(spec, Spec):
        spec = load(spec)
    return engine.execute(spec, out=out, workers=workers, scheduler=scheduler,
                          progress=progress, desc=desc)
