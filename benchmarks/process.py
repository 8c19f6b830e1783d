"""Whole-process figures: peak memory of long runs, and `robocosim run` from process start."""

from __future__ import annotations

import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_CHILD = """
import json, sys, time
from cosim import api
duration, report = float(sys.argv[1]), sys.argv[3] == "report"
sc = api.load_scenario("controller1", {"duration": duration, "error_window": [0.0, duration]})
t0 = time.perf_counter()
result = api.run(sc, sys.argv[2], report=report)   # report: as `robocosim run` does
wall = time.perf_counter() - t0
# VmHWM is this process's own high-water mark; ru_maxrss would also count the parent's
# resident set at fork time (Linux keeps it across exec)
with open("/proc/self/status") as fh:
    hwm = next(int(line.split()[1]) for line in fh if line.startswith("VmHWM:"))
print(json.dumps({"status": result.status, "steps": result.metrics["steps"], "wall_s": wall,
                  "peak_rss_mb": hwm / 1024}))
"""


def long_run(duration_s: float, report: bool = True) -> dict:
    """Run Controller I for ``duration_s`` simulated seconds in a fresh process (with or
    without its HTML report); its peak resident memory (MB, VmHWM), steps and wall."""
    with tempfile.TemporaryDirectory() as tmp:
        argv = [sys.executable, "-c", _CHILD, str(duration_s), str(Path(tmp) / "r"),
                "report" if report else "no-report"]
        out = subprocess.run(argv, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def robocosim_command() -> list[str]:
    script = Path(sys.executable).with_name("robocosim")
    if script.exists():
        return [str(script)]
    found = shutil.which("robocosim")
    if not found:
        raise RuntimeError("the robocosim console script is not installed (pip install -e .)")
    return [found]


def cli_wall(repeat: int) -> dict:
    """Wall time of `robocosim run controller1` from process start to exit (s): the first
    run (may compile or load caches) and the median of ``repeat`` more."""
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeat + 1):
            cmd = robocosim_command() + ["run", "controller1", "--quiet", "--out",
                                         str(Path(tmp) / f"r{i}")]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            times.append(time.perf_counter() - t0)
    return {"first_s": times[0], "median_s": statistics.median(times[1:]),
            "max_s": max(times[1:])}
