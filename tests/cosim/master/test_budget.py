"""A run's size is estimated from the scenario before it starts: one that would write more
than max_data_bytes, or more than its disk has free, is refused before anything is
written, naming the key that raises the limit."""

from __future__ import annotations

import shutil
from collections import namedtuple

import pytest

from cosim import api
from cosim.cli import main
from cosim.master import budget, columns
from robocosim.errors import ScenarioError

SHORT = {"duration": 1.0, "error_window": [0.5, 1.0]}


def test_a_run_of_a_trillion_seconds_is_refused_at_once(tmp_path, capsys):
    code = main(["run", "controller1", "--set", "duration=1e12", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("error: --set duration=1000000000000.0: max_data_bytes: the run would "
                          "write about 5.44e+04 TB (200000000000001 rows of 34 columns, 8 bytes "
                          "each); the limit is 2 GB: shorten duration, lengthen step or raise "
                          "max_data_bytes"), err
    assert not (tmp_path / "r").exists()


def test_the_limit_is_a_scenario_key(tmp_path):
    sc = api.load_scenario("controller1", SHORT)
    rows, size = budget.estimate(sc, len(columns(sc)))
    assert rows == 201 and size == 201 * 34 * 8
    tight = api.load_scenario("controller1", {**SHORT, "max_data_bytes": size - 1})
    with pytest.raises(ScenarioError, match=r"max_data_bytes: the run would write about 54.7 kB"
                                            r" .*; the limit is 54.7 kB"):
        api.run(tight, tmp_path / "tight")
    assert not (tmp_path / "tight").exists()
    result = api.run(api.load_scenario("controller1", {**SHORT, "max_data_bytes": size}),
                     tmp_path / "enough", report=False)
    assert result.status == "ok"


def test_the_estimate_bounds_what_is_written(tmp_path):
    sc = api.load_scenario("controller1", {"duration": 20.0, "error_window": [10.0, 20.0]})
    result = api.run(sc, tmp_path / "run", report=False)
    written = sum(p.stat().st_size for p in (tmp_path / "run" / "timeseries").iterdir())
    rows, size = budget.estimate(sc, len(columns(sc)))
    assert result.metrics["rows"] == rows
    assert 0.5 * size < written <= size


def test_a_run_larger_than_the_free_space_is_refused(tmp_path, monkeypatch):
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**9, 10**9 - 30000, 30000))
    with pytest.raises(ScenarioError, match=r"the run would write about 54.7 kB into "
                                            rf"{tmp_path}, whose disk has 30 kB free: free "
                                            r"space, or write elsewhere with --out"):
        api.run(api.load_scenario("controller1", SHORT), tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_what_the_fmu_logs_is_written_up_to_a_limit(tmp_path):
    from cosim.fmu.logger import MessageLog

    log = MessageLog(keep=5)
    with open(tmp_path / "fmu.log", "w") as sink:
        log.attach(sink, limit=1000)
        for i in range(10_000):
            log.add(1, b"flood", f"message {i}".encode())
    text = (tmp_path / "fmu.log").read_text()
    assert len(text) < 1000 + 200
    assert text.splitlines()[-1].startswith("[robocosim] the FMU logged more than 1000 "
                                            "characters; the rest is not written here")
    assert list(log.messages)[-1] == "[WARNING] flood: message 9999"
