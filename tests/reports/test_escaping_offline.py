"""User strings stay text; pages reference nothing outside themselves."""

from __future__ import annotations

import re
from urllib.parse import urlsplit

import pytest

from cosim import api
from reports import write_run_report, write_suite_report
from tests.reports import pages

HOSTILE = "<script>alert(1)</script>"


@pytest.fixture(scope="module")
def hostile_suite(tmp_path_factory, bundled_fmus):
    """A suite whose one run has a hostile scenario name (written into its folder: a
    scenario takes plain names only) and folder name."""
    suite = tmp_path_factory.mktemp("hostile")
    scenario = api.load_scenario("controller1", {"duration": 7.0, "error_window": [6.0, 7.0],
                                                 "description": "<b>bold</b> & co"})
    run = api.run(scenario, suite / "<em>run&co", report=False)
    pages.rename_run(run.folder, HOSTILE)
    write_run_report(run.folder)
    write_suite_report(suite)
    return suite, run.folder


@pytest.mark.parametrize("page_name", ["run", "index"])
def test_a_script_in_a_scenario_name_is_shown_as_text(hostile_suite, page_name):
    suite, run = hostile_suite
    page = pages.read(run / "report.html" if page_name == "run" else suite / "index.html")
    assert HOSTILE in page.text
    assert HOSTILE not in page.html
    # only our own script elements: the figure data, plotly.js, the drawing script
    assert all(s.get("class") == "figure-spec" or not s for s in page.scripts)
    assert "b" not in page.tags and "em" not in page.tags


def test_a_hostile_folder_name_is_escaped_in_the_link(hostile_suite):
    suite, _ = hostile_suite
    page = pages.read(suite / "index.html")
    assert ("a", "href", "%3Cem%3Erun%26co/report.html") in page.references


def test_a_scenario_description_with_markup_is_text(hostile_suite):
    _, run = hostile_suite
    page = pages.read(run / "report.html")
    assert "<b>bold</b> & co" in page.text and "<b>bold</b>" not in page.html


def _external(value: str) -> bool:
    parts = urlsplit(value.strip())
    return bool(parts.scheme not in ("", "data") or parts.netloc)


@pytest.mark.parametrize("which", ["controller1/report.html", "controller2/report.html",
                                   "index.html"])
def test_pages_reference_no_external_url(paper_suite, which):
    page = pages.read(paper_suite / which)
    assert page.figures, "the page has figures"
    links = [(tag, attr, v) for tag, attr, v in page.references if attr != "style"]
    assert not [r for r in links if _external(r[2])]
    assert not [s for s in page.scripts if "src" in s]
    assert "link" not in page.tags and "iframe" not in page.tags and "img" not in page.tags
    styles = re.findall(r"<style>(.*?)</style>", page.html, flags=re.S)
    assert styles and not any("url(" in s or "@import" in s for s in styles)
