"""Executors for the batch: the standard library's process pool, or Dask.

Both follow :class:`concurrent.futures.Executor`. Dask (``trihydro[dask]``, Python ≥ 3.10)
is imported only when asked for, never on the engine's Python 3.9 path.
"""
from __future__ import annotations

import contextlib
import os
import sys

from ..errors import TrihydroError, require



# The settings of the workers that --scheduler local-dask starts. On a machine whose cores
# all run cases, every CPU second a worker spends beside its case is taken from a case:
# - Dask sets MALLOC_TRIM_THRESHOLD_=65536, so glibc gives memory back to the system at
#   every free, and a case (many arrays allocated and freed) ran 35 % slower. Unset, glibc
#   keeps its own rule.
# - The statistical profiler samples every thread each 10 ms, the event-loop tick runs
#   every 20 ms and the system and memory monitors every 0.5 s and 0.1 s: together 11 % of
#   CPU beside a 0.2 s case, measured by process CPU time against the task thread's. The
#   batch shows no dashboard profile; the monitors still run, each second.
LOCAL_DASK_CONFIG = {
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


class Executor:
    """What :func:`make` yields: ``executor`` (None: the runner's own process pool),
    ``kind`` (``"local"``, ``"local-dask"`` or ``"dask"``) and ``client`` (Dask only)."""

    def __init__(self, executor=None, kind="local", client=None):
        self.executor = executor
        self.kind = kind
        self.client = client


def _distributed():
    if sys.version_info < (3, 10):
        raise TrihydroError("--scheduler needs Dask, which needs Python 3.10 or newer (this "
                            "is %d.%d); run without --scheduler for the process pool"
                            % sys.version_info[:2])
    return require("distributed", "--scheduler", extra="dask", name="Dask")


@contextlib.contextmanager
def make(scheduler=None, workers=None, timeout=10.0):
    """An executor for ``--scheduler`` and ``--workers``.

    Parameters
    ----------
    scheduler : str or None
        None: the process pool of this machine (the runner makes it). ``"local-dask"``:
        a ``distributed.LocalCluster`` of ``workers`` processes with one thread each,
        closed on exit. An address (``tcp://host:8786``): a running Dask scheduler, through
        ``Client(address).get_executor()``.
    workers : int, optional
        Default the core count.
    timeout : float
        Seconds to wait for a scheduler before giving up with an error.
    """
    if scheduler is None:
        yield Executor()
        return
    distributed = _distributed()
    import logging
    # Dask logs its own start-up and shut-down at INFO and WARNING; the batch reports.
    logging.getLogger("distributed").setLevel(logging.ERROR)
    cluster = None
    if scheduler == "local-dask":
        import dask
        n = workers or os.cpu_count() or 1
        with dask.config.set(LOCAL_DASK_CONFIG):
            cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1,
                                               processes=True, dashboard_address=":0")
        client = distributed.Client(cluster)
        kind = "local-dask"
    else:
        if "://" not in scheduler and ":" not in scheduler:
            raise TrihydroError("--scheduler %r: give 'local-dask' or an address such as "
                                "tcp://host:8786" % scheduler)
        try:
            client = distributed.Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError) as exc:
            raise TrihydroError("cannot reach the Dask scheduler at %s within %g s (%s)"
                                % (scheduler, timeout, exc)) from None
        except ValueError as exc:
            raise TrihydroError("--scheduler %r: %s" % (scheduler, exc)) from None
        kind = "dask"
    try:
        yield Executor(client.get_executor(pure=False), kind, client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def dask_progress(futures):
    """Distributed's own text progress bar over Dask futures, on standard error (standard
    output may carry the results), in a thread of its own; returns the thread."""
    import threading

    TextProgressBar = require("distributed.diagnostics.progressbar", "--scheduler",
                              extra="dask", name="Dask").TextProgressBar

    class _Bar(TextProgressBar):
        def _draw_bar(self, remaining, all, **kwargs):
            frac = (1 - remaining / all) if all else 1.0
            sys.stderr.write("\r[%-40s] | %d%% Completed | tasks on Dask"
                             % ("#" * int(40 * frac), int(100 * frac)))
            sys.stderr.flush()

        def _draw_stop(self, **kwargs):
            sys.stderr.write("\33[2K\r")
            sys.stderr.flush()

    t = threading.Thread(target=_Bar, args=(list(futures),), daemon=True)
    t.start()
    return t
