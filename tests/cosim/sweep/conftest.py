"""The sweeps' own 2-worker LocalCluster, shared by the sweep tests of one test process."""

from __future__ import annotations

import pytest

from cosim.sweep.cluster import Cluster, client_for


@pytest.fixture(scope="session")
def client():
    """The sweep's own 2-worker LocalCluster."""
    with client_for(Cluster(workers=2), tasks=2) as c:
        yield c
