"""How a run ended is machine-readable: the status in both metrics.json and manifest.json,
and stopped_at_s (the time of the failing call, or of the row that diverged) for every
early stop; the terminal summary, the run report and the sweep table read it."""

from __future__ import annotations

import pytest

from cosim import api
from cosim.cli.summary import one_line
from robocosim.runfolder import read_json

SHORT = {"duration": 2.0, "error_window": [1.0, 2.0]}


def _both(result):
    return result.metrics, read_json(result.folder / "manifest.json")


def test_a_failed_run_says_when_in_both_files(test_fmus, tmp_path):
    result = api.run(api.load_scenario("controller1", {
        **SHORT, "plant.fmu": str(test_fmus["ErrorAt1s"])}), tmp_path / "run")
    metrics, manifest = _both(result)
    assert metrics["status"] == manifest["status"] == "failed"
    assert metrics["stopped_at_s"] == manifest["stopped_at_s"] == 1.0
    assert metrics["diverged_at_s"] is None
    assert "(ErrorAt1s.fmu: fmi2DoStep: t=1 s: returned ERROR" in one_line(result)
    assert one_line(result).endswith(" at t = 1.000 s)")
    page = (result.folder / "report.html").read_text()
    assert "Failed at t = 1 s:" in page


def test_a_diverged_run_stops_where_it_diverged(tmp_path):
    result = api.run(api.load_scenario("controller2"), tmp_path / "run", report=False)
    metrics, manifest = _both(result)
    assert metrics["status"] == manifest["status"] == "diverged"
    assert metrics["stopped_at_s"] == metrics["diverged_at_s"] == manifest["stopped_at_s"]
    assert metrics["stopped_at_s"] == pytest.approx(0.085)


def test_a_run_that_finished_has_no_stop_time(tmp_path):
    result = api.run(api.load_scenario("controller1", SHORT), tmp_path / "run", report=False)
    metrics, manifest = _both(result)
    assert metrics["status"] == manifest["status"] == "ok"
    assert metrics["stopped_at_s"] is None and manifest["stopped_at_s"] is None


def test_the_sweep_table_has_the_stop_time(test_fmus, tmp_path):
    from cosim.sweep import definition, runner
    from cosim.sweep.cluster import Cluster

    text = (f'name = "stops"\nbase = "controller1"\n[set]\nduration = 1.5\n'
            f'error_window = [1.0, 1.5]\n[grid]\n"plant.fmu" = ["bundled", '
            f'"{test_fmus["ErrorAt1s"]}"]\n')
    (tmp_path / "stops.toml").write_text(text)
    sweep = definition.load(tmp_path / "stops.toml")
    table = runner.run_sweep(sweep, tmp_path / "out", Cluster(workers=0),
                             progress=False).table
    assert sorted(table["status"]) == ["failed", "ok"]
    failed = table[table["status"] == "failed"].iloc[0]
    assert failed["stopped_at_s"] == 1.0
