"""plant.isolate = "auto" (the default): an FMU runs in robocosim's own process only when
robocosim built it, judged by its content (the archive's SHA-256 in the build record), not
by what its XML claims; every other FMU runs in a worker process."""

from __future__ import annotations

import zipfile

import pytest

from cosim import api
from cosim.plant import setup
from tests.cosim.conftest import _rewrite

SHORT = {"duration": 0.05, "error_window": [0.0, 0.05]}


def _decision(fmu_path, **more):
    sc = api.load_scenario("controller1", {**SHORT, "plant.fmu": str(fmu_path), **more})
    return setup.prepare(sc)


def test_fmus_robocosim_built_run_in_process(bundled_fmus, test_fmus):
    assert api.load_scenario("controller1").plant["isolate"] == "auto"
    bundled = setup.prepare(api.load_scenario("controller1"))
    assert bundled.isolate is False and "built by robocosim" in bundled.isolate_reason
    assert _decision(test_fmus["CrashAt05s"]).isolate is False    # a test model it built


def test_a_foreign_fmu_is_isolated_even_when_its_xml_claims_robocosim(bundled_fmus, tmp_path):
    good = bundled_fmus["2.0"]
    with zipfile.ZipFile(good) as archive:
        xml = archive.read("modelDescription.xml").decode()
    assert 'generationTool="robocosim fmus/build.py"' in xml
    copy = _rewrite(good, tmp_path / "Planar2R.fmu", {"documentation/notes.txt": b"hello\n"})
    decided = _decision(copy)
    assert decided.isolate is True
    assert "not built by robocosim" in decided.isolate_reason


@pytest.mark.parametrize("value, expected", [(True, True), (False, False)])
def test_an_explicit_choice_wins(value, expected, bundled_fmus, tmp_path):
    copy = _rewrite(bundled_fmus["2.0"], tmp_path / "Planar2R.fmu", {"extra/x": b"x"})
    assert _decision(copy, **{"plant.isolate": value}).isolate is expected
    assert _decision(bundled_fmus["2.0"], **{"plant.isolate": value}).isolate is expected


def test_the_manifest_records_the_decision_and_why(bundled_fmus, tmp_path):
    copy = _rewrite(bundled_fmus["2.0"], tmp_path / "Planar2R.fmu", {"extra/x": b"x"})
    result = api.run(api.load_scenario("controller1", {**SHORT, "plant.fmu": str(copy)}),
                     tmp_path / "run", report=False)
    fmu = result.folder.joinpath("manifest.json").read_text()
    assert '"isolated": true' in fmu and "not built by robocosim" in fmu
