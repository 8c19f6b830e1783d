"""Where a sweep's members run: this process, a Dask LocalCluster, or an existing cluster.

FMUs are not thread-safe, so a local cluster has worker *processes* with one thread each;
on an existing cluster start workers with ``--nthreads 1`` (``cosim.sweep.runner`` also runs
one member at a time per process, whatever the thread count).

A crash of an FMU's binary kills the worker process running it. The local cluster's scheduler
therefore hands each worker one member at a time (``worker-saturation`` 1.0: no member waits
in a worker's queue, where its death would take it down too) and gives a member whose worker
died one more try (``allowed-failures`` 1); after that the member is a failed row. Its
workers do not profile themselves, and its processes look at their event loops, their CPU
and their memory less often than Dask's defaults (:data:`SCHEDULER_CONFIG`; on a cluster of
your own, the preload :mod:`cosim.sweep.preload` does the same in each worker).

A cluster left with no worker (all of them lost, an elastic cluster scaled to none) would
hold a sweep's members forever: :class:`Watch` cancels the members still waiting once the
scheduler has had no worker for :data:`NO_WORKER_S`, and they become failed rows that say so
(and run again when the sweep is run again).
"""

from __future__ import annotations

import contextlib
import logging
import os
import threading
import time
from dataclasses import dataclass
from typing import Any, Iterator

from robocosim.errors import ClusterError

#: Settings of the local cluster (see the module docstring). Its workers' statistical
#: profiler is off: its history (call trees over the last hour) grows by some 20 kB per
#: member, and its sampling every 10 ms takes a share of the cores. The event loop's tick
#: (20 ms by default), the system monitor (0.5 s) and the memory monitor (0.1 s) run every
#: 1 s, 5 s and 1 s: at Dask's defaults an idle cluster of 2 workers takes some 8 % of a
#: core (4 % in the client's process, which holds the scheduler and the nannies), 1.3 % at
#: these; the tick still tells a loop blocked for 3 s, and the memory limits still act.
SCHEDULER_CONFIG = {"distributed.scheduler.worker-saturation": 1.0,
                    "distributed.scheduler.allowed-failures": 1,
                    "distributed.worker.profile.enabled": False,
                    "distributed.admin.tick.interval": "1s",
                    "distributed.admin.system-monitor.interval": "5s",
                    "distributed.worker.memory.monitor-interval": "1s"}


@dataclass(frozen=True)
class Cluster:
    """How to run members.

    ``client``: an existing ``distributed.Client`` (the caller owns it); else ``scheduler``:
    the address of a running Dask scheduler (``tcp://host:8786``); else ``workers``: the
    number of LocalCluster worker processes (None: one per core, 0: no Dask, this process).
    ``connect_timeout_s``: how long to try reaching ``scheduler``.
    """

    workers: int | None = None
    scheduler: str | None = None
    client: Any = None
    connect_timeout_s: float = 10.0

    def __post_init__(self):
        if self.workers is not None and self.workers < 0:
            raise ValueError(f"workers: expected an integer >= 0, got {self.workers}")
        if self.workers is not None and self.scheduler:
            raise ValueError("workers: the number of workers is for a local cluster; with a "
                             "scheduler address the cluster's own workers run the sweep")

    @property
    def serial(self) -> bool:
        return self.client is None and not self.scheduler and self.workers == 0

    def describe(self) -> str:
        if self.client is not None:
            return "the given Dask client"
        if self.scheduler:
            return f"the Dask scheduler at {self.scheduler}"
        if self.workers == 0:
            return "this process (no Dask)"
        return f"a local Dask cluster of {self.local_workers(None)} worker processes"

    def local_workers(self, tasks: int | None) -> int:
        n = self.workers or os.cpu_count() or 1
        return max(1, min(n, tasks)) if tasks else n


@contextlib.contextmanager
def client_for(cluster: Cluster, tasks: int) -> Iterator[Any]:
    """A ``distributed.Client`` for ``cluster`` (None when it is serial or there are no
    ``tasks``), closed on exit unless the caller gave it.

    Raises
    ------
    ClusterError
        The scheduler cannot be reached or the local cluster does not start.
    """
    if cluster.serial or (tasks == 0 and cluster.client is None):
        yield None           # nothing to run: no cluster to start or reach
        return
    if cluster.client is not None:
        yield cluster.client
        return
    from distributed import Client, LocalCluster

    if cluster.scheduler:
        try:
            client = Client(cluster.scheduler, timeout=cluster.connect_timeout_s)
        except (OSError, TimeoutError) as exc:
            raise ClusterError(f"--scheduler {cluster.scheduler}: cannot connect ({exc}); "
                               f"expected a running `dask scheduler` address such as "
                               f"tcp://127.0.0.1:8786") from None
        with client:
            yield client
        return
    import dask

    try:
        with dask.config.set(SCHEDULER_CONFIG):
            local = LocalCluster(n_workers=cluster.local_workers(tasks), threads_per_worker=1,
                                 processes=True, dashboard_address=None,
                                 silence_logs=logging.ERROR)
    except Exception as exc:  # noqa: BLE001 - whatever stops the cluster, say so
        raise ClusterError(f"could not start a local Dask cluster: {exc}") from None
    with local, Client(local) as client:
        yield client


#: How long a sweep waits on a cluster with no worker before failing its waiting members (s).
NO_WORKER_S = 120.0
#: How often :class:`Watch` asks the scheduler for its workers (s).
WATCH_PERIOD_S = 1.0


class Watch:
    """While open, asks ``client``'s scheduler every ``period_s`` how many workers it has;
    once it has had none for ``bound_s``, cancels the futures that ``pending()`` returns and
    sets :attr:`fired` (the members then fail with :attr:`message`)."""

    def __init__(self, client, pending, bound_s: float | None = None,
                 period_s: float | None = None):
        self.client, self.pending = client, pending
        self.bound_s = NO_WORKER_S if bound_s is None else float(bound_s)
        self.period_s = WATCH_PERIOD_S if period_s is None else float(period_s)
        self.fired = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="robocosim-no-worker-watch",
                                        daemon=True)

    @property
    def message(self) -> str:
        return (f"not run: the Dask cluster had no worker for {self.bound_s:g} s, and the "
                f"member was cancelled (it runs when the sweep is run again)")

    def _watch(self) -> None:
        since = None
        while not self._stop.wait(self.period_s):
            try:
                workers = len(self.client.nthreads())
            except Exception:  # noqa: BLE001 - a client closing under us: nothing to watch
                return
            now = time.monotonic()
            if workers:
                since = None
                continue
            since = now if since is None else since
            if now - since >= self.bound_s:
                self.fired = True
                with contextlib.suppress(Exception):
                    self.client.cancel(list(self.pending()))
                return

    def __enter__(self) -> "Watch":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=max(5.0, 2 * self.period_s))


def lost_message(exc: Exception) -> str:
    """The message of a member whose Dask task failed (its worker died, most often)."""
    name = type(exc).__name__
    text = f"the Dask task failed: {name}: {exc}"
    if name == "KilledWorker":
        text += ("; the worker process died while running this member (a crash of the FMU's "
                 "binary kills it: plant.isolate = true, or the default auto for an FMU "
                 "robocosim did not build, runs the FMU in a process of its own)")
    return text
