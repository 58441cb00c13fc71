"""Dask worker preload of ``foptsmc sweep``'s local cluster (``LocalCluster(preload=...)``):
the worker process ignores SIGINT.  Ctrl-C at a terminal reaches every process of the
foreground group; the sweep's own process stops the cluster and reports the interruption
in one line, so the workers must not each print a KeyboardInterrupt traceback."""
from __future__ import annotations

import signal
import threading


def dask_setup(worker) -> None:  # called by distributed in the worker's main thread
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
