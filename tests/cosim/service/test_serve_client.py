"""docs/examples/serve_client.py, the bundled plant stepped with fmpy in another process,
against `robocosim serve` in a third: the served loop is robocosim run's to the bit; in real
time it is the same up to the client's first deadline miss. Loopback only (127.0.0.1), every
process bounded in time."""

from __future__ import annotations

import contextlib
import json
import re
import selectors
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from tests.cosim.service.conftest import Y, Client

EXAMPLE = Path(__file__).resolve().parents[3] / "docs" / "examples" / "serve_client.py"
CLI = [sys.executable, "-c", "from cosim.cli import entrypoint; entrypoint()"]


def _first_line(proc, timeout: float) -> str:
    with selectors.DefaultSelector() as sel:
        sel.register(proc.stdout, selectors.EVENT_READ)
        if not sel.select(timeout):
            raise AssertionError(f"robocosim serve printed nothing in {timeout} s")
    return proc.stdout.readline()


@contextlib.contextmanager
def serving(folder: Path, *sets: str):
    """`robocosim serve controller1` on a free port of 127.0.0.1: (HOST:PORT, process)."""
    argv = [*CLI, "serve", "controller1", "--udp", "127.0.0.1:0", "--out", str(folder),
            "--no-report"]
    for item in sets:
        argv += ["--set", item]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = _first_line(proc, 120.0)
        found = re.search(r"on udp (127\.0\.0\.1:\d+):", line)
        assert found, (line, proc.stderr.read() if proc.poll() is not None else "")
        yield found.group(1), proc
    finally:
        if proc.poll() is None:
            proc.terminate()
        proc.communicate(timeout=60)


def client(udp: str, *flags: str) -> list[str]:
    out = subprocess.run([sys.executable, str(EXAMPLE), "--udp", udp, *flags],
                         capture_output=True, text=True, timeout=180, check=True).stdout
    return out.strip().splitlines()


def served_rows(folder: Path) -> pd.DataFrame:
    return pd.read_parquet(folder / "timeseries").sort_values("step", ignore_index=True)


def test_the_example_client_against_the_service_is_robocosim_run_to_the_bit(reference_runs,
                                                                            tmp_path):
    folder = tmp_path / "served"
    with serving(folder) as (udp, proc):
        lines = client(udp)
        assert proc.wait(timeout=60) == 0                 # the session ended at t = 10 s
    assert lines[-1] == "max error 9.507 mm"
    assert lines[-2].startswith("steps 2000, deadline misses 0, round trip p50 ")
    run = reference_runs("controller1")
    want = run.timeseries()
    got = served_rows(folder)
    np.testing.assert_array_equal(got[want.columns].to_numpy(), want.to_numpy())
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["max_err_m"] == run.metrics["max_err_m"]
    assert f"{1e3 * run.metrics['max_err_m']:.3f}" == "9.507"


def test_in_real_time_the_loop_is_the_same_up_to_the_first_deadline_miss(reference_runs,
                                                                        tmp_path):
    folder = tmp_path / "served"
    with serving(folder, "duration=2.0", "error_window=[1.0, 2.0]") as (udp, proc):
        lines = client(udp, "--steps", "400", "--realtime")
        assert proc.wait(timeout=60) == 0
    found = re.match(r"steps 400, deadline misses (\d+)(?: \(first at step (\d+)\))?,",
                     lines[-2])
    assert found, lines
    misses = int(found.group(1))
    first = int(found.group(2)) if misses else None
    want = reference_runs("controller1", duration=2.0, error_window=[1.0, 2.0]).timeseries()
    got = served_rows(folder)
    assert len(got) == len(want) == 401                 # every request answered
    same = len(want) if first is None else first + 1     # row `first` still saw the run's y
    np.testing.assert_array_equal(got[want.columns].to_numpy()[:same],
                                  want.to_numpy()[:same])
    if first is not None and first + 1 < len(want):      # then the plant went its own way
        assert not np.array_equal(got[Y].to_numpy()[first + 1:], want[Y].to_numpy()[first + 1:])


def test_sigterm_ends_a_session_as_failed_with_its_rows_kept(reference_runs, tmp_path):
    folder = tmp_path / "served"
    df = reference_runs("controller1").timeseries()
    with serving(folder) as (udp, proc):
        host, port = udp.rsplit(":", 1)
        c = Client((host, int(port)))
        try:
            for k in range(5):
                assert c.ask(k, df["t"][k], df[Y].to_numpy()[k])[0] == k
        finally:
            c.close()
        proc.terminate()
        assert proc.wait(timeout=60) == 1
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["status"] == "failed" and metrics["message"] == "terminated (SIGTERM)"
    assert metrics["rows"] == 5 and metrics["stopped_at_s"] == df["t"][4]
    assert len(served_rows(folder)) == 5
