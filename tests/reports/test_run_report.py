"""report.html of one run folder: figures, tables, the unusual runs, bad folders."""

from __future__ import annotations

import json

import numpy as np
import pytest

from reports import write_run_report
from robocosim.errors import RunFolderError
from robocosim.runfolder import RunFolder
from tests.reports import pages

RUN_FIGURES = {"fig-error", "fig-error-norm", "fig-command", "fig-ahat-d", "fig-ahat-k",
               "fig-det", "fig-s"}


def test_run_report_holds_every_figure_and_table(paper_suite):
    page = pages.read(paper_suite / "controller1" / "report.html")
    assert set(page.figures) == RUN_FIGURES
    assert RUN_FIGURES <= set(page.ids)                      # every figure has its place
    manifest = RunFolder(paper_suite / "controller1").manifest
    for needle in (manifest["fmu"]["sha256"], "FMI 2.0", "Adaptive Controller I",
                   f"numpy {manifest['packages']['numpy']}", manifest["created_utc"],
                   "Gamma_k", "max_err_m", "rms_tau_Nm", "min_abs_det_Jhat"):
        assert needle in page.text, needle


def test_error_figure_draws_the_recorded_error_with_its_peaks(paper_suite):
    folder = paper_suite / "controller1"
    df = RunFolder(folder).timeseries()
    fig = pages.read(folder / "report.html").figures["fig-error"]
    t, y = pages.trace(fig, "Δx1 = x1 − x_d1")
    mm = 1e3 * df["dx1"].to_numpy()
    np.testing.assert_allclose(y.max(), mm.max(), rtol=1e-6)
    np.testing.assert_allclose(y.min(), mm.min(), rtol=1e-6)
    # every drawn point is a recorded one (float32 precision)
    rows = np.searchsorted(df["t"].to_numpy(), t.astype(float) - 1e-6)
    np.testing.assert_allclose(y, mm[rows], rtol=1e-5, atol=1e-6)


def test_estimate_figures_carry_the_true_values(paper_suite):
    folder = paper_suite / "controller1"
    truth = RunFolder(folder).manifest["true_parameters"]
    page = pages.read(folder / "report.html")
    for kind, fig_id in (("d", "fig-ahat-d"), ("k", "fig-ahat-k")):
        for i, value in enumerate(truth[f"a_{kind}"]):
            _, y = pages.trace(page.figures[fig_id], f"a_{kind}{i + 1} true")
            np.testing.assert_allclose(y, value, rtol=1e-6)


def test_metrics_table_shows_the_error_in_millimetres(paper_suite):
    folder = paper_suite / "transpose_jacobian"
    metrics = RunFolder(folder).metrics
    text = pages.read(folder / "report.html").text
    assert f"max_err_m {1e3 * metrics['max_err_m']:.4g} mm" in text


def test_diverged_run_is_reported_with_its_time_and_without_the_unapplied_command(paper_suite):
    folder = paper_suite / "controller2"
    metrics = RunFolder(folder).metrics
    assert metrics["status"] == "diverged"
    page = pages.read(folder / "report.html")
    assert f"Diverged at t = {metrics['diverged_at_s']:.4g} s" in page.text
    shapes = page.figures["fig-error"]["layout"]["shapes"]
    assert any(s["type"] == "line" and s["x0"] == metrics["diverged_at_s"] for s in shapes)
    # the error window lies beyond where the run stopped: no band stretches the time axis
    assert not [s for s in shapes if s["type"] == "rect"]
    assert [s for s in pages.read(paper_suite / "controller1" / "report.html")
            .figures["fig-error"]["layout"]["shapes"] if s["type"] == "rect"]
    _, tau = pages.trace(page.figures["fig-command"], "τ1")
    assert np.nanmax(np.abs(tau)) <= metrics["peak_abs_tau_Nm"] * (1 + 1e-6)


def test_velocity_law_report_shows_commands_and_no_dynamic_estimates(paper_suite):
    page = pages.read(paper_suite / "velocity_controller1" / "report.html")
    assert "fig-ahat-d" not in page.figures
    assert "Joint velocity commands" in page.text
    pages.trace(page.figures["fig-command"], "q̇1,cmd")


def test_incomplete_run_still_gets_a_report(run_copy):
    folder = run_copy("controller1")
    (folder / "metrics.json").unlink()
    page = pages.read(write_run_report(folder))
    assert "Incomplete: the run did not finish" in page.text
    assert "fig-error" in page.figures


def test_missing_folder_is_a_run_folder_error(tmp_path):
    with pytest.raises(RunFolderError, match="no such folder"):
        write_run_report(tmp_path / "absent")


def test_folder_without_manifest_is_a_run_folder_error(tmp_path):
    with pytest.raises(RunFolderError, match="not a run folder"):
        write_run_report(tmp_path)


def test_corrupt_metrics_is_a_run_folder_error(run_copy):
    folder = run_copy("controller1")
    (folder / "metrics.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(RunFolderError, match="metrics.json: unreadable"):
        write_run_report(folder)


def test_run_without_time_series_is_a_run_folder_error(run_copy):
    folder = run_copy("controller1")
    for part in (folder / "timeseries").iterdir():
        part.unlink()
    with pytest.raises(RunFolderError, match="no recorded data"):
        write_run_report(folder)


def test_report_cli_rebuilds_a_run_report_and_exits_2_on_a_bad_folder(run_copy, tmp_path,
                                                                      capsys):
    from cosim.cli import main

    folder = run_copy("estimated_inertia")
    (folder / "report.html").unlink()
    assert main(["report", str(folder)]) == 0
    assert (folder / "report.html").is_file()
    bad = tmp_path / "broken"
    bad.mkdir()
    (bad / "manifest.json").write_text("[", encoding="utf-8")
    assert main(["report", str(bad)]) == 2
    assert "error:" in capsys.readouterr().err


def test_run_report_keeps_manifest_strings_as_text(run_copy):
    folder = run_copy("controller1")
    manifest = json.loads((folder / "manifest.json").read_text())
    manifest["fmu"]["description"] = 'Vendor arm <img src=x onerror="alert(2)">'
    (folder / "manifest.json").write_text(json.dumps(manifest))
    page = pages.read(write_run_report(folder))
    assert "img" not in page.tags
    assert 'Vendor arm <img src=x onerror="alert(2)">' in page.text


def test_report_cli_names_what_it_expected_for_a_missing_path(tmp_path, capsys):
    from cosim.cli import main

    assert main(["report", str(tmp_path / "nowhere")]) == 2
    assert "no such folder (expected a run, suite or sweep folder)" in capsys.readouterr().err


def test_report_of_a_sweep_folder_goes_to_the_sweep_report(tmp_path, monkeypatch):
    from reports import sweep_report, write_report

    (tmp_path / "sweep.json").write_text("{}", encoding="utf-8")
    seen = []
    monkeypatch.setattr(sweep_report, "write_report", lambda path: seen.append(path) or path)
    assert write_report(tmp_path) == tmp_path and seen == [tmp_path]
