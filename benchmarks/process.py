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
import json, resource, sys, time
from cosim import api
duration = float(sys.argv[1])
sc = api.load_scenario("controller1", {"duration": duration, "error_window": [0.0, duration]})
t0 = time.perf_counter()
result = api.run(sc, sys.argv[2])   # as `robocosim run`: the HTML report included
wall = time.perf_counter() - t0
print(json.dumps({"status": result.status, "steps": result.metrics["steps"], "wall_s": wall,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def long_run(duration_s: float) -> dict:
    """Run Controller I for ``duration_s`` simulated seconds in a fresh process; its peak
    resident memory (MB, ru_maxrss), steps and wall time."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([sys.executable, "-c", _CHILD, str(duration_s), str(Path(tmp) / "r")],
                             check=True, capture_output=True, text=True)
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
