"""`robocosim run --realtime [FACTOR]`: a paced run from the command line; a bad factor, a
factor given twice or one for an SSP system is one error line, and nothing is written."""

from __future__ import annotations

import json

import pytest

from cosim.cli import main

SHORT = ["--set", "duration=0.05", "--set", "error_window=[0.0, 0.05]"]


def test_realtime_without_a_value_is_real_time_and_records_the_timing(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "controller1", "--realtime", "--out", str(out), *SHORT]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["realtime_factor"] == 1.0 and metrics["wall_period_s"] == 0.005
    assert "paced x1: lateness p99 " in capsys.readouterr().out
    assert "lateness" in json.loads((out / "manifest.json").read_text())["columns"]


def test_realtime_half_speed_doubles_the_wall_period(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "controller1", "--realtime", "0.5", "--quiet", "--out", str(out),
                 *SHORT]) == 0
    assert json.loads((out / "metrics.json").read_text())["wall_period_s"] == 0.01


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "-inf", "1e9", "0.0001", "abc",
                                   "", "1,5", "0x10"])
def test_a_bad_factor_is_one_error_line_and_writes_nothing(value, tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "controller1", f"--realtime={value}", "--out", str(out), *SHORT]) == 2
    err = capsys.readouterr().err
    assert err == (f"error: --realtime: expected a number in [0.001, 1000] (1 is real time, "
                   f"0.5 half speed), got {value!r}\n")
    assert not out.exists()


def test_realtime_and_set_realtime_factor_together_are_refused(tmp_path, capsys):
    argv = ["run", "controller1", "--realtime", "2", "--set", "realtime.factor=1",
            "--out", str(tmp_path / "run")]
    assert main(argv) == 2
    assert "--realtime and --set realtime.factor=... both set" in capsys.readouterr().err


def test_realtime_for_an_ssp_system_is_refused(tmp_path, capsys):
    assert main(["run", str(tmp_path / "system.ssp"), "--realtime"]) == 2
    assert capsys.readouterr().err == (f"error: --realtime applies to scenarios; an SSP system "
                                       f"({tmp_path / 'system.ssp'}) runs as fast as it can\n")
