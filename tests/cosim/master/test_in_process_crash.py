"""A crash of an FMU loaded in the master's own process (plant.isolate = false) kills the
process; the run folder still holds every row older than the flush period (0.1 s of wall
time), says incomplete, and the user reads one line saying what happened and how to
isolate the FMU."""

from __future__ import annotations

import signal
import subprocess
import sys

import pandas as pd

from robocosim.runfolder import read_json

COMMAND = [sys.executable, "-c", "from cosim.cli import entrypoint; entrypoint()", "run",
           "controller1", "--set", "plant.isolate=false", "--set", "duration=1.0", "--set",
           "error_window=[0.5, 1.0]", "--quiet"]


def test_rows_before_the_crash_are_on_disk_and_the_user_is_told(test_fmus, tmp_path):
    out = tmp_path / "run"
    done = subprocess.run([*COMMAND, "--plant", str(test_fmus["StallThenCrash"]), "--out",
                           str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == -signal.SIGSEGV
    lines = [line for line in done.stderr.splitlines() if line.startswith("robocosim: ")]
    assert len(lines) == 1, done.stderr
    line = lines[0]
    assert "died of SIGSEGV during the run of controller1" in line
    assert "StallThenCrash.fmu ran in this process (plant.isolate = false)" in line
    assert f"rows up to t = 0.25 s are in {out}" in line
    assert "--isolate" in line and "plant.isolate" in line
    # the step at t = 0.25 s stalled 0.3 s, longer than the flush period: every row up to
    # it (t = 0 .. 0.25 s) was flushed before the crash at t = 0.5 s
    df = pd.read_parquet(out / "timeseries")
    assert df["t"].max() >= 0.25 and len(df) >= 51
    metrics = read_json(out / "metrics.json")
    assert metrics["status"] == "incomplete"
    assert "died of SIGSEGV" in metrics["message"]
    assert metrics["stopped_at_s"] == df["t"].max() and metrics["rows"] == len(df)
    assert read_json(out / "manifest.json")["status"] == "incomplete"


def test_a_run_that_ends_normally_says_nothing_more(tmp_path):
    done = subprocess.run([*COMMAND, "--out", str(tmp_path / "run")], capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0
    assert "robocosim: " not in done.stderr
    assert read_json(tmp_path / "run" / "metrics.json")["status"] == "ok"
