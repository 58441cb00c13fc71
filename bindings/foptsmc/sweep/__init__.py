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

__all__ = ["Plan", "Spec", "SpecError", "SweepError", "expand", "load", "execute"]


def __getattr__(name: str):
    # Lazy: ``foptsmc --help`` imports .cli without loading the C library or Dask.
    if name in ("Plan", "Spec", "SpecError", "expand", "load"):
        from . import spec
        return getattr(spec, name)
    if name == "SweepError":
        from .store import SweepError
        return SweepError
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def execute(spec, out=None, workers=None, scheduler=None, progress=True, desc="sweep"):
    """Load ``spec`` (a :class:`Spec`, a TOML path or a dict) and run it; see
    :func:`foptsmc.sweep.engine.execute`."""
    from . import engine
    from .spec import Spec, load
    if not isinstance(spec, Spec):
        spec = load(spec)
    return engine.execute(spec, out=out, workers=workers, scheduler=scheduler,
                          progress=progress, desc=desc)
