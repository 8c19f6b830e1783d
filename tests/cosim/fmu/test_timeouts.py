"""An isolated FMU that never returns from a call (asleep or spinning) ends the run as
failed after plant.step_timeout_s, with every row up to it kept; the doctor bounds its
checks the same way."""

from __future__ import annotations

import tempfile

import pytest

from cosim import api
from cosim.cli import main
from cosim.doctor import FAIL, SKIP, Options, diagnose

SHORT = {"duration": 1.0, "error_window": [0.5, 1.0]}


@pytest.mark.parametrize("model", ["SleepAt05s", "SpinAt05s"])
def test_a_hanging_isolated_fmu_ends_the_run_failed_with_its_data(model, test_fmus, tmp_path,
                                                                  monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    sc = api.load_scenario("controller1", {**SHORT, "plant.fmu": str(test_fmus[model]),
                                           "plant.isolate": True,
                                           "plant.step_timeout_s": 0.5})
    result = api.run(sc, tmp_path / "run")
    m = result.metrics
    assert result.status == "failed"
    assert m["message"].startswith(
        f"{model}.fmu: did not return from fmi2DoStep at t=0.5 s within 0.5 s "
        f"(plant.step_timeout_s); its worker process was stopped")
    assert m["stopped_at_s"] == 0.5
    assert m["rows"] == 101 and len(result.timeseries()) == 101
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("robocosim-")]


def test_the_default_timeout_is_at_most_a_minute():
    from cosim.scenario import keys

    (key,) = [k for k in keys.PLANT if k.name == "step_timeout_s"]
    assert 0 < key.default <= 60.0
    sc = api.load_scenario("controller1")
    assert sc.plant["step_timeout_s"] == key.default


def test_the_doctor_stops_waiting_for_a_hanging_fmu(test_fmus):
    rows = diagnose(test_fmus["SleepAt05s"], Options(run_steps=200, cost_steps=100,
                                                     timeout=0.5))
    by = {r.check: r for r in rows}
    assert by["step with zero input"].status != FAIL
    assert by["identical runs"].status == FAIL
    assert "did not return from fmi2DoStep at t=0.5 s within 0.5 s" in by["identical runs"].detail
    assert by["cost per step"].status == SKIP and by["finite outputs"].status == SKIP


def test_check_takes_a_timeout_option(test_fmus, capsys):
    assert main(["check", str(test_fmus["SpinAt05s"]), "--timeout", "0.5",
                 "--cost-steps", "100"]) == 1
    out = " ".join(capsys.readouterr().out.split())
    assert "did not return from fmi2DoStep at t=0.5 s within 0.5 s (--timeout)" in out
    assert main(["check", str(test_fmus["SpinAt05s"]), "--timeout", "0"]) == 2
