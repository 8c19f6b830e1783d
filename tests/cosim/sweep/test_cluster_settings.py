"""A sweep's workers do not profile themselves and look at their event loop, CPU and memory
at the periods of cosim.sweep.cluster.SCHEDULER_CONFIG: those of a local cluster, and those
of a worker of one's own cluster started with the preload."""

from __future__ import annotations

import logging

from cosim.sweep import preload

EXPECTED = {"tick": 1000, "monitor": 5000, "memory_monitor": 1000}


def periods(dask_worker) -> dict:
    callbacks = dask_worker.periodic_callbacks
    return {"profiled": "profile" in callbacks,
            **{name: callbacks[name].callback_time for name in preload.PERIODS}}


def test_a_local_clusters_workers_run_at_the_sweeps_periods(client):
    for seen in client.run(periods).values():
        assert seen == {"profiled": False, **EXPECTED}


def test_the_preload_sets_the_same_periods_on_a_worker_of_ones_own():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR,
                      preload=["cosim.sweep.preload"]) as cluster, Client(cluster) as c:
        (seen,) = c.run(periods).values()
    assert seen == {"profiled": False, **EXPECTED}
