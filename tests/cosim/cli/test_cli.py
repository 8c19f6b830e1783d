"""The command line in-process (main(argv) -> exit code), and a run killed mid-way."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from cosim.cli import main
from robocosim.runfolder import RunFolder, read_json


def test_run_prints_a_summary_and_exits_0(tmp_path, capsys):
    out = tmp_path / "c1"
    code = main(["run", "controller1", "--quiet", "--out", str(out), "--set", "duration=1.0",
                 "--set", "error_window=[0.5, 1.0]"])
    assert code == 0
    assert capsys.readouterr().out == ""  # --quiet
    assert read_json(out / "metrics.json")["status"] == "ok"


def test_run_that_diverges_exits_1_and_says_when(tmp_path, capsys):
    assert main(["run", "controller2", "--out", str(tmp_path / "c2")]) == 1
    out = capsys.readouterr().out
    assert "controller2: diverged" in out and "at t = 0.0" in out


def test_paper_runs_all_six_and_prints_the_table(tmp_path, capsys):
    assert main(["paper", "--quiet", "--out", str(tmp_path / "paper")]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[0].split()[:2] == ["scenario", "status"]
    names = [line.split()[0] for line in lines[2:8]]
    assert names == ["controller1", "controller2", "transpose_jacobian", "estimated_inertia",
                     "velocity_controller1", "velocity_controller2"]
    summary = read_json(tmp_path / "paper" / "summary.json")
    assert [r["scenario"] for r in summary["runs"]] == names
    row = lines[2].split()
    assert float(row[2]) == pytest.approx(1e3 * summary["runs"][0]["max_err_m"], abs=1e-3)


def test_scenarios_lists_and_show_prints_a_loadable_file(tmp_path, capsys):
    assert main(["scenarios"]) == 0
    listing = capsys.readouterr().out
    assert "controller1" in listing and "velocity_controller2" in listing
    assert main(["scenario", "show", "estimated_inertia"]) == 0
    text = capsys.readouterr().out
    copy = tmp_path / "copy.toml"
    copy.write_text(text.replace("lambda_c = 10.0", "lambda_c = 5.0"))
    from cosim import scenario

    assert scenario.load(copy).params.lambda_c == 5.0


def test_inspect_lists_variables_without_loading_the_binary(bundled_fmus, tmp_path, capsys):
    import zipfile

    broken = tmp_path / "nobinary.fmu"
    with zipfile.ZipFile(bundled_fmus["3.0"]) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            if not item.filename.startswith("binaries/"):
                dst.writestr(item, src.read(item))
    assert main(["inspect", str(broken)]) == 0
    out = capsys.readouterr().out
    assert "FMI 3.0" in out and "CoSimulation" in out
    assert "tool_length" in out and "q1_start" in out and "rad" in out


def test_debug_shows_a_traceback_and_plain_errors_do_not(capsys):
    assert main(["run", "controller1", "--set", "law.alpha=-1"]) == 2
    assert "Traceback" not in capsys.readouterr().err
    assert main(["run", "controller1", "--set", "law.alpha=-1", "--debug"]) == 2
    assert "Traceback" in capsys.readouterr().err


def test_a_run_killed_with_sigkill_keeps_its_time_series(tmp_path):
    out = tmp_path / "long"
    cmd = [sys.executable, "-c", "from cosim.cli import entrypoint; entrypoint()", "run",
           "controller1", "--quiet", "--out", str(out), "--set", "duration=3000.0",
           "--set", "error_window=[0.0, 3000.0]"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    parts = out / "timeseries"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(parts.glob("part-*.parquet"))) < 3:
        assert proc.poll() is None, proc.stderr.read().decode()
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    df = pd.read_parquet(parts)                         # the documented one-liner
    df = df.sort_values("step", ignore_index=True)
    assert len(df) >= 3 * 256
    np.testing.assert_array_equal(df["step"], np.arange(len(df)))   # no gap, no torn row
    assert df.notna().all().all()
    assert len(df) < 600_001                            # it was killed before the end
    assert RunFolder(out).metrics["status"] == "incomplete"


def test_the_parser_built_once_keeps_nothing_from_one_command_line_to_the_next():
    from cosim import cli

    first = cli._parser().parse_args(["run", "controller1", "--set", "duration=1"])
    again = cli._parser().parse_args(["run", "controller1", "--set", "duration=2"])
    plain = cli._parser().parse_args(["run", "controller1"])
    assert (first.sets, again.sets, plain.sets) == (["duration=1"], ["duration=2"], [])
    assert cli._parser() is cli._parser()
