"""run_metrics runs a scenario for its metrics alone: the same dict as the metrics.json of a
normal run of the same scenario, to the bit (but for the wall time), with no folder."""

from __future__ import annotations

import pytest

from cosim import scenario
from cosim.master import loop
from cosim.master.loop import run_metrics
from cosim.master.native_loop import NativeLoop
from robocosim.runfolder import read_json

SHORT = {"duration": 2.0, "error_window": [1.0, 2.0]}


def _both(sc, folder):
    """(run_metrics, the run's metrics.json), each without its wall time."""
    alone = run_metrics(sc)
    written = read_json(loop.run(sc, folder, progress=False).folder / "metrics.json")
    assert alone.pop("wall_s") > 0 and written.pop("wall_s") > 0
    return alone, written


@pytest.mark.parametrize("name, overrides, status", [
    ("controller1", SHORT, "ok"),
    ("controller2", {}, "diverged"),                       # the paper's diverging scheme
    ("velocity_controller1", SHORT, "ok"),
    ("controller1", {**SHORT, "plant.isolate": True}, "ok"),   # the per-step loop
])
def test_the_metrics_are_the_runs_to_the_bit(name, overrides, status, tmp_path):
    alone, written = _both(scenario.load(name, overrides), tmp_path / "run")
    assert alone == written
    assert alone["status"] == status and alone["rows"] > 1


def test_the_compiled_loop_runs_it(monkeypatch):
    used = []
    monkeypatch.setattr(loop.native_loop, "NativeLoop",
                        lambda *a: used.append(1) or NativeLoop(*a))
    assert run_metrics(scenario.load("controller1", SHORT))["status"] == "ok"
    assert used == [1]


def test_a_failing_plant_gives_its_status_and_message(test_fmus, tmp_path):
    sc = scenario.load("controller1", {**SHORT, "plant.fmu": str(test_fmus["ErrorAt1s"])})
    alone, written = _both(sc, tmp_path / "run")
    assert alone == written
    assert alone["status"] == "failed" and alone["stopped_at_s"] == 1.0
    assert "fmi2DoStep" in alone["message"] and "returned ERROR" in alone["message"]


def test_nothing_is_recorded(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(loop, "Recorder", None)          # the folder path's recorder
    assert run_metrics(scenario.load("controller1", SHORT))["rows"] == 401
    assert list(tmp_path.iterdir()) == []
