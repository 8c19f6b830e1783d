"""python -m benchmarks.sweep_throughput [--samples N] [--workers N]: sweep runs per second,
in this process (no Dask) against a Dask LocalCluster, on the same sweep.

The sweep is paper_sensitivity's design with fewer samples: Controller I and the
transpose-Jacobian baseline, Gamma_d in {20, ..., 1000}, q(0) within +-0.03 rad, 10 s runs
at 5 ms. Both go through :func:`cosim.sweep.runner.run_sweep` (planning, run folders, table).
Printed, not asserted: the machine is shared and its second core is not always there.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

SWEEP = """
name = "throughput"
bases = ["controller1", "transpose_jacobian"]
[grid]
"law.Gamma_d" = [20.0, 50.0, 100.0, 200.0, 500.0, 1000.0]
[random]
seed = 11
samples = {samples}
"initial.q" = {{plus_minus = 0.03}}
"""


def _timed_sweep(sweep, out: Path, cluster) -> dict:
    from cosim.sweep.runner import run_sweep

    t0 = time.perf_counter()
    result = run_sweep(sweep, out, cluster, progress=False)
    wall = time.perf_counter() - t0
    first = [s for s, is_first in result.task_s if is_first]
    rest = [s for s, is_first in result.task_s if not is_first]
    return {"members": len(result.table), "ran": result.ran, "wall_s": wall,
            "runs_per_s": result.ran / wall, "first_member_s": first,
            "median_member_s": statistics.median(rest) if rest else None,
            "counts": result.counts()}


def serial(sweep, out: Path) -> dict:
    """This process, one member after the other (the first loads the compiled kernels)."""
    from cosim.sweep.cluster import Cluster

    return _timed_sweep(sweep, out, Cluster(workers=0))


def local_cluster(sweep, out: Path, workers: int) -> dict:
    """The sweep's own LocalCluster of ``workers`` processes, its start-up timed apart."""
    from cosim.sweep.cluster import Cluster, client_for

    t0 = time.perf_counter()
    with client_for(Cluster(workers=workers), len(sweep.members)) as client:
        client.wait_for_workers(workers)
        start = time.perf_counter() - t0
        fig = _timed_sweep(sweep, out, Cluster(client=client))
    fig["cluster_start_s"] = start
    fig["runs_per_s_with_start"] = fig["ran"] / (fig["wall_s"] + start)
    return fig


def report(s: dict, c: dict, workers: int, cores: int | None) -> None:
    print(f"sweep: {s['members']} members of 10 s at 5 ms (2000 steps each); "
          f"{cores} cores seen by the OS")
    print(f"  this process, serial        {s['runs_per_s']:7.1f} runs/s   "
          f"({s['wall_s']:.2f} s; first member {s['first_member_s'][0]:.2f} s, then median "
          f"{s['median_member_s']:.3f} s per member)")
    first = ", ".join(f"{v:.2f}" for v in c["first_member_s"])
    print(f"  LocalCluster, {workers} workers     {c['runs_per_s']:7.1f} runs/s   "
          f"({c['wall_s']:.2f} s; first member per worker {first} s, then median "
          f"{c['median_member_s']:.3f} s per member)")
    print(f"    with the cluster's start-up ({c['cluster_start_s']:.2f} s)  "
          f"{c['runs_per_s_with_start']:7.1f} runs/s")
    print(f"  ratio cluster / serial       {c['runs_per_s'] / s['runs_per_s']:7.2f}x "
          f"(start-up excluded), {c['runs_per_s_with_start'] / s['runs_per_s']:.2f}x "
          f"(included)")
    print(f"  statuses: serial {s['counts']}, cluster {c['counts']}")


def main(argv=None) -> int:
    import os

    parser = argparse.ArgumentParser(prog="python -m benchmarks.sweep_throughput",
                                     description=__doc__)
    parser.add_argument("--samples", type=int, default=10,
                        help="random draws per grid point (members = 12 x samples)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    args = parser.parse_args(argv)

    from cosim import sweep as sweeps
    from fmus.bundled import ensure_bundled

    ensure_bundled("2.0")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "throughput.toml"
        path.write_text(SWEEP.format(samples=args.samples))
        sweep = sweeps.load(path)
        s = serial(sweep, Path(tmp) / "serial")
        c = local_cluster(sweep, Path(tmp) / "cluster", args.workers)
    report(s, c, args.workers, os.cpu_count())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
