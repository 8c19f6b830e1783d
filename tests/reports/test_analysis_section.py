"""The linear-analysis part of a run report, from a hand-made analysis.json."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from reports import analysis as analysis_file
from reports import write_run_report
from robocosim.runfolder import RunFolder
from tests.reports import pages


def analysis_for(folder, **changes) -> dict:
    """A version-1 analysis.json for the run in ``folder`` (numbers made up, not a model)."""
    t = RunFolder(folder).timeseries()["t"].to_numpy()[::10]
    data = {
        "version": 1, "scenario": "controller1", "law": "controller1", "step_s": 0.005,
        "design": {"alpha": 10.0, "lambda_c": None, "K": 30.0},
        "poles": {"continuous": [[-10.0, 0.0], [-10.0, 0.0], [-3.0, 4.0], [-3.0, -4.0]],
                  "discrete": [[0.95, 0.0], [0.95, 0.0], [0.98, 0.02], [0.98, -0.02]]},
        "predicted_rate_per_s": 3.0, "measured_rate_per_s": 2.5,
        "rate_fit_window_s": [0.5, 3.0],
        "predicted_floor_m": 2e-4, "measured_floor_m": 3e-4,
        "envelope": {"t_s": t.tolist(), "err_m": (0.06 * np.exp(-3.0 * t)).tolist()},
        "companion": {"folder": "companion", "metrics": {"status": "ok", "max_err_m": 3e-4}},
        "linear_picture_fails": ["The estimates move by 40 % <in> the first second & more."],
    }
    data.update(changes)
    return data


def write(folder, data) -> None:
    (folder / analysis_file.FILE_NAME).write_text(json.dumps(data), encoding="utf-8")


def test_analysis_draws_envelope_over_the_error_and_the_poles(run_copy, paper_suite):
    folder = run_copy("controller1")
    data = analysis_for(folder)
    write(folder, data)
    shutil.copytree(paper_suite / "transpose_jacobian", folder / "companion")
    page = pages.read(write_run_report(folder))
    env = page.figures["fig-envelope"]
    t, y = pages.trace(env, "linear prediction")
    np.testing.assert_allclose(t, data["envelope"]["t_s"], rtol=1e-6)
    np.testing.assert_allclose(y, 1e3 * np.array(data["envelope"]["err_m"]), rtol=1e-5)
    pages.trace(env, "|Δx| measured (this run)")
    _, comp = pages.trace(env, "|Δx| exact parameters, no adaptation (companion)")
    companion_df = RunFolder(folder / "companion").timeseries()
    np.testing.assert_allclose(comp.max(), 1e3 * np.hypot(companion_df["dx1"],
                                                          companion_df["dx2"]).max(), rtol=1e-5)
    re, im = pages.trace(page.figures["fig-poles"], "sampled poles z")
    np.testing.assert_allclose(re, [0.95, 0.95, 0.98, 0.98], rtol=1e-6)
    np.testing.assert_allclose(im, [0.0, 0.0, 0.02, -0.02], atol=1e-7)


def test_analysis_tables_compare_prediction_and_measurement(run_copy):
    folder = run_copy("controller1")
    write(folder, analysis_for(folder))
    text = pages.read(write_run_report(folder)).text
    assert "decay rate of |Δx| [1/s] (fit over 0.5-3 s) 3 2.5 0.833" in text
    assert "steady error floor from sampling [mm] 0.2 0.3 1.5" in text
    assert "ζ = 0.6" in text                                   # -3 + 4i: zeta = 3/5
    assert "The estimates move by 40 % <in> the first second & more." in text


def test_missing_companion_folder_is_said_not_drawn(run_copy):
    folder = run_copy("controller1")
    write(folder, analysis_for(folder))
    page = pages.read(write_run_report(folder))
    names = [t["name"] for t in page.figures["fig-envelope"]["data"]]
    assert not any("companion" in n for n in names)
    assert "companion run's folder companion is not at hand" in page.text


def test_unusable_analysis_json_is_shown_as_a_warning_not_a_crash(run_copy):
    folder = run_copy("controller1")
    write(folder, analysis_for(folder, version=2))
    page = pages.read(write_run_report(folder))
    assert "fig-envelope" not in page.figures
    assert "analysis.json is not usable" in page.text and "'version'" in page.text


@pytest.mark.parametrize("changes, key", [
    ({"poles": {"continuous": [[1.0]], "discrete": []}}, "poles.continuous"),
    ({"envelope": {"t_s": [0.0, 1.0], "err_m": [0.1]}}, "envelope"),
    ({"predicted_rate_per_s": "fast"}, "predicted_rate_per_s"),
    ({"linear_picture_fails": "one sentence"}, "linear_picture_fails"),
    ({"rate_fit_window_s": [1.0]}, "rate_fit_window_s"),
])
def test_analysis_check_names_the_bad_field(run_copy, changes, key):
    folder = run_copy("controller1")
    with pytest.raises(analysis_file.AnalysisFormatError, match=key.replace(".", r"\.")):
        analysis_file.check(analysis_for(folder, **changes))


def test_optional_analysis_fields_are_shown_when_present(run_copy):
    folder = run_copy("controller1")
    data = analysis_for(folder, sampled_rate_per_s=2.9, predicted_floor_max_m=4e-4,
                        measured_floor_max_m=6e-4)
    data["poles"]["discretised_continuous"] = [[0.951, 0.0], [0.951, 0.0], [0.985, 0.019],
                                               [0.985, -0.019]]
    write(folder, data)
    page = pages.read(write_run_report(folder))
    assert "decay rate, sampled loop [1/s] 2.9 2.5 0.862" in page.text
    assert "peak steady error [mm] 0.4 0.6 1.5" in page.text
    re, _ = pages.trace(page.figures["fig-poles"], "exp(s h) of the continuous poles")
    np.testing.assert_allclose(re, [0.951, 0.951, 0.985, 0.985], rtol=1e-6)


def test_report_of_a_real_analysis_shows_its_envelope_and_companion(run_copy):
    from cosim.analysis import analyze

    folder = run_copy("estimated_inertia")
    written = analyze(folder)
    page = pages.read(write_run_report(folder))
    _, env = pages.trace(page.figures["fig-envelope"], "linear prediction")
    np.testing.assert_allclose(env, 1e3 * np.asarray(written["envelope"]["err_m"], float),
                               rtol=1e-5)
    pages.trace(page.figures["fig-envelope"], "|Δx| exact parameters, no adaptation (companion)")
    for sentence in written["linear_picture_fails"]:
        assert " ".join(sentence.split()) in page.text
