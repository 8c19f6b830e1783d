"""python -m benchmarks.realtime [--seconds S] [--exchanges N] [--fifo P]: real-time figures.

- Paced runs of Controller I at h = 5 ms (`robocosim run --realtime`, factor 1) for S
  seconds (default 60), in a fresh process each: lateness p50, p99 and max, overruns,
  compute time; idle, and with one core loaded by a busy loop in another process.
- The controller service's round trip over loopback (`robocosim serve` in one process, the
  docs' fmpy client, docs/examples/serve_client.py, in another): p50 and p99 over N exchanges
  back to back, and over the same client stepping in real time at 5 ms. With --fifo P, each
  is measured again with the paced loop, the service and the client under SCHED_FIFO P.

Targets (issue 23): p99 lateness under 1 ms and no overruns idle; p99 round trip under
200 us. Nothing is asserted: the machine is shared. Each figure is printed with the load
average seen before and after it, so that a loaded measurement can be told from a quiet one.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import os
import re
import selectors
import subprocess
import sys
import tempfile
import time
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "examples" / "serve_client.py"
CLI = [sys.executable, "-c", "from cosim.cli import entrypoint; entrypoint()"]

_PACED = """
import json, sys
from cosim import api
seconds, fifo = float(sys.argv[1]), int(sys.argv[3])
sc = api.load_scenario("controller1", {"duration": seconds, "error_window": [0.6 * seconds,
                       seconds], "realtime.factor": 1.0, "realtime.fifo_priority": fifo})
m = api.run(sc, sys.argv[2], report=False).metrics
print(json.dumps({k: m[k] for k in ("status", "rows", "lateness_p50_s", "lateness_p99_s",
                  "lateness_max_s", "compute_p50_s", "compute_p99_s", "compute_max_s",
                  "overruns", "overruns_max_in_row", "wall_s")}))
"""


@contextlib.contextmanager
def one_core_loaded(on: bool):
    """A busy loop in another process while inside (nothing when ``on`` is False)."""
    if not on:
        yield
        return
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.5)
        yield
    finally:
        busy.terminate()
        busy.wait(10)


def _load() -> float:
    return round(os.getloadavg()[0], 2)


def paced_run(seconds: float, loaded: bool, fifo: int = 0) -> dict:
    """A paced run of Controller I for ``seconds`` in a fresh process: its timing metrics."""
    with tempfile.TemporaryDirectory() as tmp, one_core_loaded(loaded):
        before = _load()
        out = subprocess.run([sys.executable, "-c", _PACED, str(seconds), str(Path(tmp) / "r"),
                              str(fifo)], check=True, capture_output=True, text=True)
        figures = json.loads(out.stdout.strip().splitlines()[-1])
    return {**figures, "load_before": before, "load_after": _load(), "loaded": loaded,
            "fifo_priority": fifo}


def _example():
    spec = importlib.util.spec_from_file_location("serve_client", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _first_line(proc, timeout: float = 120.0) -> str:
    """The first line the service prints (its address), waiting at most ``timeout``."""
    with selectors.DefaultSelector() as sel:
        sel.register(proc.stdout, selectors.EVENT_READ)
        if not sel.select(timeout):
            raise RuntimeError(f"robocosim serve printed nothing in {timeout} s")
    return proc.stdout.readline()


def round_trip(exchanges: int, realtime: bool, fifo: int = 0) -> dict:
    """p50 and p99 round trip (us) of the docs' client against `robocosim serve` on
    127.0.0.1, for ``exchanges`` steps of the bundled plant."""
    from fmus.bundled import ensure_bundled

    client, h = _example(), 0.005
    seconds = exchanges * h
    argv = [*CLI, "serve", "controller1", "--udp", "127.0.0.1:0", "--no-report", "--quiet",
            "--set", f"duration={seconds}", "--set", f"error_window=[0.0, {seconds}]",
            "--set", f"serve.fifo_priority={fifo}"]
    with tempfile.TemporaryDirectory() as tmp:
        proc = subprocess.Popen([*argv, "--out", str(Path(tmp) / "s")],
                                stdout=subprocess.PIPE, text=True)
        try:
            port = int(re.search(r"udp 127\.0\.0\.1:(\d+)", _first_line(proc)).group(1))
            from cosim.master.pacing import Fifo

            before = _load()
            with Fifo(fifo, "benchmarks.realtime", "--fifo"):
                _, misses, rtts = client.run(("127.0.0.1", port), str(ensure_bundled("2.0")),
                                             exchanges, realtime)
            after = _load()
            proc.wait(60)
            with open(Path(tmp) / "s" / "metrics.json") as fh:
                served = json.load(fh)
        finally:
            if proc.poll() is None:
                proc.terminate()
                proc.wait(30)

    def pick(q):
        return 1e6 * rtts[min(len(rtts) - 1, int(q * len(rtts)))]
    return {"exchanges": exchanges, "realtime": realtime, "p50_us": pick(0.5),
            "p99_us": pick(0.99), "max_us": 1e6 * rtts[-1], "deadline_misses": len(misses),
            "service_p50_us": 1e6 * served["compute_p50_s"],
            "service_p99_us": 1e6 * served["compute_p99_s"],
            "load_before": before, "load_after": after, "fifo_priority": fifo}


def report(fig: dict) -> None:
    def us(v):
        return f"{1e6 * v:8.1f}" if v is not None else "       -"
    print("paced runs of controller1, h = 5 ms, factor 1 (us; load average before/after)")
    for r in fig["paced"]:
        what = ("one core loaded" if r["loaded"] else "idle") + (
            f", SCHED_FIFO {r['fifo_priority']}" if r["fifo_priority"] else "")
        print(f"  {what:28s} {r['rows']:6d} steps: lateness p50 {us(r['lateness_p50_s'])} "
              f"p99 {us(r['lateness_p99_s'])} max {us(r['lateness_max_s'])}; overruns "
              f"{r['overruns']:3d}; compute p50 {us(r['compute_p50_s'])} p99 "
              f"{us(r['compute_p99_s'])}   (load {r['load_before']} / {r['load_after']})")
    print("service round trip over 127.0.0.1, docs/examples/serve_client.py (us)")
    for r in fig["round_trip"]:
        what = ("stepping at 5 ms" if r["realtime"] else "back to back") + (
            f", SCHED_FIFO {r['fifo_priority']}" if r["fifo_priority"] else "")
        print(f"  {what:28s} {r['exchanges']:6d} exchanges: p50 {r['p50_us']:8.1f} p99 "
              f"{r['p99_us']:8.1f} max {r['max_us']:9.1f}; service p50 "
              f"{r['service_p50_us']:6.1f} p99 {r['service_p99_us']:8.1f}; deadline misses "
              f"{r['deadline_misses']}   (load {r['load_before']} / {r['load_after']})")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.realtime", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=60.0,
                        help="length of each paced run (s, default 60)")
    parser.add_argument("--exchanges", type=int, default=20000,
                        help="exchanges of each round-trip measurement (default 20000)")
    parser.add_argument("--fifo", type=int, default=0, metavar="P",
                        help="also measure under SCHED_FIFO at priority P (needs CAP_SYS_NICE)")
    parser.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = parser.parse_args(argv)
    fifos = [0] + ([args.fifo] if args.fifo else [])
    fig = {"paced": [paced_run(args.seconds, loaded, fifo) for fifo in fifos
                     for loaded in (False, True)],
           "round_trip": [round_trip(n, realtime, fifo) for fifo in fifos
                          for n, realtime in ((args.exchanges, False),
                                              (min(args.exchanges, int(args.seconds / 0.005)),
                                               True))]}
    report(fig)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(fig, fh, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
