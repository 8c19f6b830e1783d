"""python -m benchmarks.sweep_scale [--members N] [--serial-members M] [--workers W]:
sweeps at scale, in one run.

1. A cold Dask worker: what a fresh process spends before its first member, stage by stage
   (imports, the scenario, the C library, the FMU); then seconds from a Dask worker
   process's start to its first member's row (a 5 ms x 2 s member of Controller I, record =
   "summary"), the member submitted before the worker exists, without and with the preload
   (``--preload cosim.sweep.preload``).
2. A summary sweep of N members (default 10^5; random q(0) within +-0.03 rad of Controller
   I's, 5 ms x 2 s each) on a LocalCluster of W workers (default 2) against the same sweep
   run serially in this process (the first M members only with --serial-members: the ratio
   is of members per second), and the RSS of the client and of the workers at 10 %, 50 %
   and 100 % of the members, with the peak so far (sampled every 0.2 s), and after the
   table is assembled.

Printed, not asserted: the machine is shared (the load average is printed beside).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import threading
import time
from pathlib import Path

SWEEP = """
name = "scale"
base = "controller1"
record = "summary"
[set]
duration = 2.0
error_window = [1.0, 2.0]
[random]
seed = 5
samples = {samples}
"initial.q" = {{plus_minus = 0.03}}
"""
MARKS = (0.1, 0.5, 1.0)


def _sweep(folder: Path, members: int):
    from cosim import sweep as sweeps

    path = folder / f"scale-{members}.toml"
    path.write_text(SWEEP.format(samples=members))
    return sweeps.load(path)


def _load() -> str:
    return "load average " + " ".join(f"{v:.2f}" for v in os.getloadavg())


# -- 1. a cold worker ------------------------------------------------------------------------

def _worker_started() -> tuple[float, float]:
    import psutil

    return psutil.Process().create_time(), time.time()


def cold_worker(sweep, preload: bool) -> dict:
    """A 1-worker LocalCluster started after its first member was submitted."""
    import dask
    from distributed import Client, LocalCluster

    from cosim.sweep import summary
    from cosim.sweep.cluster import SCHEDULER_CONFIG

    member = sweep.members[0]
    batch = {"members": [member], "base_sha256": {member.base: "-"}}
    extra = {"preload": ["cosim.sweep.preload"]} if preload else {}
    with dask.config.set(SCHEDULER_CONFIG):
        with LocalCluster(n_workers=0, threads_per_worker=1, processes=True,
                          dashboard_address=None, **extra) as cluster, Client(cluster) as c:
            future = c.submit(summary.run_batch, batch, pure=False)
            asked = time.time()
            cluster.scale(1)
            first = future.result()[0]
            row_at = time.time()
            again = c.submit(summary.run_batch, batch, pure=False).result()[0]
            (started, _), = c.run(_worker_started).values()
    return {"preload": preload, "status": first["row"]["status"],
            "start_to_row_s": row_at - started, "asked_to_row_s": row_at - asked,
            "first_member_s": first["task_s"], "next_member_s": again["task_s"]}


#: What a fresh process spends before its first member, stage by stage (run by
#: :func:`stages` in a new interpreter, printing JSON).
STAGES = r"""
import json, time
t = [("python start", time.perf_counter())]
import distributed
t.append(("import distributed (the worker's own)", time.perf_counter()))
from cosim.sweep import summary
t.append(("import cosim.sweep.summary (what the task unpickles)", time.perf_counter()))
from cosim.master import loop
t.append(("import cosim.master.loop", time.perf_counter()))
from cosim import scenario
sc = scenario.load("controller1", {"duration": 2.0, "error_window": [1.0, 2.0]})
t.append(("load the scenario", time.perf_counter()))
from controller.native.library import library
library()
t.append(("load the laws' C library", time.perf_counter()))
from cosim.plant import setup as plant_setup
setup = plant_setup.prepare(sc)
t.append(("plant setup (FMU found, read, checked)", time.perf_counter()))
loop.run_metrics(sc)
t.append(("first member: open the FMU, the loop, the metrics", time.perf_counter()))
loop.run_metrics(scenario.load("controller1", {"duration": 2.0, "error_window": [1.0, 2.0]}))
t.append(("the next member, all of it", time.perf_counter()))
import sys
t.append(("numba imported: " + str("numba" in sys.modules), time.perf_counter()))
print(json.dumps([(name, b - a) for (_, a), (name, b) in zip(t, t[1:])]))
"""


def stages() -> list[tuple[str, float]]:
    """Seconds per stage of a fresh interpreter's first member (:data:`STAGES`), after the
    interpreter's own start (measured apart: ``python -c pass``)."""
    import json
    import subprocess
    import sys

    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    bare = time.perf_counter() - t0
    out = subprocess.run([sys.executable, "-c", STAGES], check=True, capture_output=True,
                         text=True).stdout
    return [("python -c pass (the interpreter alone)", bare), *json.loads(out)]


# -- 2. a summary sweep ----------------------------------------------------------------------

class _Meter:
    """The sweep's progress bar, replaced: it samples the RSS at MARKS of the members."""

    def __init__(self, total: int, done: int, sample):
        self.total, self.done, self.sample, self.marks = total, done, sample, list(MARKS)

    def update(self, n: int) -> None:
        self.done += n
        while self.marks and self.done >= self.marks[0] * self.total:
            self.sample(f"{100 * self.marks.pop(0):.0f} %")

    def close(self) -> None:
        pass


class _Memory:
    """RSS of this process and of ``pids``, sampled every 0.2 s; :meth:`mark` keeps the
    current and peak values under a label."""

    def __init__(self, pids=()):
        import psutil

        self.procs = {"client": psutil.Process()}
        self.procs.update({f"worker {i}": psutil.Process(p) for i, p in enumerate(pids)})
        self.peak = {name: 0 for name in self.procs}
        self.marks: list[tuple[str, dict, dict]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _now(self) -> dict:
        out = {}
        for name, proc in self.procs.items():
            try:
                out[name] = proc.memory_info().rss
            except Exception:  # noqa: BLE001 - a worker that restarted is not sampled
                out[name] = 0
            self.peak[name] = max(self.peak[name], out[name])
        return out

    def _run(self) -> None:
        while not self._stop.wait(0.2):
            self._now()

    def mark(self, label: str) -> None:
        now = self._now()
        self.marks.append((label, now, dict(self.peak)))

    def __enter__(self):
        self._now()
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()


def _cpu(procs) -> dict:
    """CPU seconds (user + system) of each process so far."""
    out = {}
    for name, proc in procs.items():
        try:
            times = proc.cpu_times()
            out[name] = times.user + times.system
        except Exception:  # noqa: BLE001 - a worker that restarted is not counted
            out[name] = 0.0
    return out


def _timed(sweep, out: Path, cluster, memory: _Memory) -> dict:
    from cosim.sweep import runner

    bar = runner._bar
    runner._bar = lambda sw, total, done, enabled: _Meter(total, done, memory.mark)
    try:
        cpu0, load0 = _cpu(memory.procs), os.getloadavg()[0]
        t0 = time.perf_counter()
        result = runner.run_sweep(sweep, out, cluster, progress=True)
        wall = time.perf_counter() - t0
        cpu1, load1 = _cpu(memory.procs), os.getloadavg()[0]
    finally:
        runner._bar = bar
    memory.mark("table")
    cpu = {name: cpu1[name] - cpu0[name] for name in cpu0}
    return {"members": len(result.table), "ran": result.ran, "wall_s": wall,
            "per_s": result.ran / wall, "counts": result.counts(), "marks": memory.marks,
            "cpu_s": cpu, "load_1min": (load0, load1)}


def serial(sweep, out: Path) -> dict:
    from cosim.sweep.cluster import Cluster

    with _Memory() as memory:
        return {**_timed(sweep, out, Cluster(workers=0), memory), "load": _load()}


def on_cluster(sweep, out: Path, workers: int) -> dict:
    from cosim.sweep.cluster import Cluster, client_for

    t0 = time.perf_counter()
    with client_for(Cluster(workers=workers), len(sweep.members)) as client:
        client.wait_for_workers(workers)
        start = time.perf_counter() - t0
        pids = list(client.run(os.getpid).values())
        with _Memory(pids) as memory:
            fig = _timed(sweep, out, Cluster(client=client), memory)
    return {**fig, "cluster_start_s": start, "load": _load()}


# -- the report ------------------------------------------------------------------------------

def _mb(value: int) -> str:
    return f"{value / 1e6:6.0f}"


def report(steps: list, cold: list[dict], s: dict, c: dict, workers: int) -> None:
    print(f"a fresh process's first member, by stage; {os.cpu_count()} cores seen by the OS")
    for name, seconds in steps:
        print(f"  {seconds:6.3f} s  {name}")
    print("cold worker, 5 ms x 2 s Controller I member (record = \"summary\")")
    for fig in cold:
        print(f"  {'with' if fig['preload'] else 'no  '} preload: worker process start to its "
              f"first row {fig['start_to_row_s']:5.2f} s (submit to row "
              f"{fig['asked_to_row_s']:.2f} s; the member itself {fig['first_member_s']:.3f} "
              f"s, the next {fig['next_member_s']:.3f} s; {fig['status']})")
    print(f"summary sweep, members of 5 ms x 2 s; {c['load']}")
    print(f"  serial, this process   {s['ran']:7d} members  {s['wall_s']:8.1f} s  "
          f"{s['per_s']:7.1f} members/s   {s['counts']}")
    print(f"  LocalCluster, {workers} workers {c['ran']:7d} members  {c['wall_s']:8.1f} s  "
          f"{c['per_s']:7.1f} members/s   {c['counts']} (cluster start-up "
          f"{c['cluster_start_s']:.1f} s apart)")
    print(f"  ratio cluster / serial (members per second)   {c['per_s'] / s['per_s']:5.2f}x")
    per = {name: 1e3 * v / fig["ran"] for fig in (s, c) for name, v in fig["cpu_s"].items()
           if fig is c}
    serial_ms = 1e3 * s["cpu_s"]["client"] / s["ran"]
    total = sum(per.values())
    print(f"  CPU per member [ms]: serial {serial_ms:.1f}; cluster "
          + ", ".join(f"{name} {v:.1f}" for name, v in per.items())
          + f" (the client holds the LocalCluster's scheduler); on {workers} idle cores the "
          f"ratio could reach at most {serial_ms * workers / max(total, serial_ms):.2f}x")
    print(f"  1-minute load average at start and end: serial {s['load_1min'][0]:.2f} -> "
          f"{s['load_1min'][1]:.2f}, cluster {c['load_1min'][0]:.2f} -> "
          f"{c['load_1min'][1]:.2f} (each of our processes adds 1 while it runs)")
    for name, fig in (("serial", s), ("cluster", c)):
        print(f"  RSS, {name} [MB]: at, then each process's current / peak so far")
        for label, now, peak in fig["marks"]:
            cells = "   ".join(f"{p} {_mb(now[p])} / {_mb(peak[p])}" for p in now)
            print(f"    {label:>6}   {cells}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.sweep_scale",
                                     description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--members", type=int, default=100_000,
                        help="members of the summary sweep (default 100000)")
    parser.add_argument("--serial-members", type=int, default=None, metavar="M",
                        help="run only the first M members serially (default: all)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    args = parser.parse_args(argv)

    from fmus.bundled import ensure_bundled

    ensure_bundled("2.0")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        one = _sweep(tmp, 1)
        steps = stages()
        cold = [cold_worker(one, preload=False), cold_worker(one, preload=True)]
        sweep = _sweep(tmp, args.members)
        part = sweep if not args.serial_members else _sweep(tmp, args.serial_members)
        s = serial(part, tmp / "serial")
        c = on_cluster(sweep, tmp / "cluster", args.workers)
    report(steps, cold, s, c, args.workers)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
