"""index.html of a suite folder, and what `robocosim paper` / `robocosim run` leave."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from cosim import api
from reports import claims as paper_claims
from reports import write_suite_report
from reports.measures import error_measures
from robocosim.errors import RunFolderError
from robocosim.runfolder import RunFolder
from tests.reports import pages

NAMES = api.PAPER_SCENARIOS


def run_table_order(page) -> list[str]:
    """Run names in the order the runs table lists them."""
    table = page.text.split("min |det Ĵ| [m²]")[1].split("Errors (max, RMS)")[0]
    found = {name: table.find(f" {name} ") for name in NAMES if f" {name} " in table}
    return sorted(found, key=found.get)


def test_paper_leaves_an_index_and_a_report_per_run(paper_suite):
    assert (paper_suite / "index.html").is_file()
    page = pages.read(paper_suite / "index.html")
    links = {v for tag, attr, v in page.references if tag == "a" and attr == "href"
             and not v.startswith("#")}
    assert links == {f"{name}/report.html" for name in NAMES}
    assert all((paper_suite / link).is_file() for link in links)
    assert run_table_order(page) == list(NAMES)


def test_every_claim_links_to_figures_on_the_page(paper_suite):
    page = pages.read(paper_suite / "index.html")
    anchors = {v[1:] for tag, attr, v in page.references if tag == "a" and v.startswith("#fig")}
    assert {"fig-all-errors", "fig-convergence", "fig-axes", "fig-torque"} <= anchors
    assert anchors <= set(page.ids)


def test_index_puts_every_law_on_one_log_error_plot(paper_suite):
    fig = pages.read(paper_suite / "index.html").figures["fig-all-errors"]
    assert fig["layout"]["yaxis"]["type"] == "log"
    assert len(fig["data"]) == len(NAMES)
    for name in NAMES:
        m = RunFolder(paper_suite / name).metrics
        label = name if m["diverged_at_s"] is None else \
            f"{name} ({m['status']} at {m['diverged_at_s']:.3g} s)"
        _, y = pages.trace(fig, label)
        assert np.nanmax(y) >= 1e3 * m["final_err_m"] * (1 - 1e-6)


def test_claims_table_gives_the_verdict_the_rules_give(paper_suite):
    text = pages.read(paper_suite / "index.html").text
    metrics = {n: RunFolder(paper_suite / n).metrics for n in NAMES}
    c1 = metrics["controller1"]["max_err_m"]
    expect = paper_claims.REPRODUCED if 1e-3 <= c1 <= 2.25e-3 else paper_claims.NOT_REPRODUCED
    assert f"{1e3 * c1:.4g} mm is {c1 / 1.5e-3:.3g} × the claimed 1.5 mm" in text
    assert "claimed 1.5 mm; 'about' allows 1-2.25 mm. " in text
    row = text.split("Controller I: tracking error about 1.5 mm")[1].split("Adaptive transpose")[0]
    assert expect in row and (expect == paper_claims.NOT_REPRODUCED) == ("not reproduced" in row)
    c2 = metrics["controller2"]
    if c2["status"] == "diverged":
        assert f"not reproduced (diverged at t = {c2['diverged_at_s']:.4g} s)" in text
    for rule in paper_claims.RULES:
        assert " ".join(rule.split()) in text


def test_inertia_evidence_matches_the_measures(paper_suite):
    page = pages.read(paper_suite / "index.html")
    ei = error_measures(paper_suite / "estimated_inertia", (6.0, 10.0))
    c1 = error_measures(paper_suite / "controller1", (6.0, 10.0))
    for m in (ei, c1):
        assert m.convergence_s is None or f"{m.convergence_s:.3g} s" in page.text
    shapes = page.figures["fig-convergence"]["layout"]["shapes"]
    lines = [s["x0"] for s in shapes if s["type"] == "line" and s["xref"] == "x"]
    assert lines == [m.convergence_s for m in (ei, c1) if m.convergence_s is not None]
    assert {"fig-axes", "fig-torque"} <= set(page.figures)


def test_suite_order_follows_summary_and_missing_reports_are_written(paper_suite, tmp_path):
    suite = tmp_path / "suite"
    for name in ("transpose_jacobian", "controller1"):
        shutil.copytree(paper_suite / name, suite / name)
    (suite / "controller1" / "report.html").unlink()
    page = pages.read(write_suite_report(suite))
    assert (suite / "controller1" / "report.html").is_file()
    table = page.text.split("min |det Ĵ| [m²]")[1]
    assert table.find(" controller1 ") < table.find(" transpose_jacobian ")
    assert "The suite has no controller2 run." in page.text


def test_cli_report_on_a_suite_rebuilds_its_index(paper_suite, tmp_path):
    from cosim.cli import main

    suite = tmp_path / "suite"
    shutil.copytree(paper_suite, suite)
    (suite / "index.html").unlink()
    assert main(["report", str(suite)]) == 0
    assert (suite / "index.html").is_file()


def test_folder_with_no_runs_is_a_run_folder_error(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(RunFolderError, match="neither a run folder .* nor a suite folder"):
        write_suite_report(tmp_path)


def test_run_writes_its_report_and_can_skip_it(tmp_path, bundled_fmus):
    scenario = api.load_scenario("velocity_controller2", {"duration": 7.0,
                                                         "error_window": [6.0, 7.0]})
    assert (api.run(scenario, tmp_path / "with").folder / "report.html").is_file()
    assert not (api.run(scenario, tmp_path / "without", report=False).folder
                / "report.html").exists()
