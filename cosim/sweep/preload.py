"""A Dask worker preload: what a member needs, loaded as the worker starts.

    dask worker tcp://HOST:8786 --nthreads 1 --preload cosim.sweep.preload

imports the master and the sweep's worker functions and loads the laws' C library (built
into the cache if missing), so that a worker started ahead of a sweep runs its first member
at about the cost of any other; stops the worker's statistical profiler, whose history
grows with every member; and has the worker look at its event loop, its CPU and its memory
as often as a local cluster's workers do (cosim.sweep.cluster.SCHEDULER_CONFIG). Nothing
here imports numba: the laws run in C.
"""

from __future__ import annotations

import time

from cosim.sweep.cluster import SCHEDULER_CONFIG

#: The worker's periodic callbacks that run less often than Dask's defaults, and the keys of
#: :data:`~cosim.sweep.cluster.SCHEDULER_CONFIG` that give their periods.
PERIODS = {"tick": "distributed.admin.tick.interval",
           "monitor": "distributed.admin.system-monitor.interval",
           "memory_monitor": "distributed.worker.memory.monitor-interval"}


def warm() -> float:
    """Import the run path of a member and load the C library; the seconds it took."""
    t0 = time.perf_counter()
    from controller.native.library import library
    from cosim.master import loop  # noqa: F401 - what run_metrics and run need
    from cosim.sweep import runner, summary  # noqa: F401 - the functions Dask unpickles

    library()
    return time.perf_counter() - t0


def quiet(worker) -> None:
    """Stop the worker's statistical profiler: its history (call trees of the last hour)
    grows by some 20 kB per member, and its sampling every 10 ms takes a share of the core
    (a local cluster's workers start without it: cosim.sweep.cluster.SCHEDULER_CONFIG); and
    run the callbacks of :data:`PERIODS` at a local cluster's periods."""
    from dask.utils import parse_timedelta

    for name in ("profile", "profile-cycle"):
        callback = worker.periodic_callbacks.pop(name, None)
        if callback is not None:
            callback.stop()
    for name, key in PERIODS.items():
        callback = worker.periodic_callbacks.get(name)
        if callback is not None:
            callback.callback_time = 1000 * parse_timedelta(SCHEDULER_CONFIG[key])


def dask_setup(worker=None) -> None:
    """Dask's preload hook (``--preload cosim.sweep.preload``)."""
    warm()
    if worker is not None:
        quiet(worker)
