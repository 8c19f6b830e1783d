"""The reports in a real browser: headless Chromium opens them offline and draws them.

Needs Debian's ``chromium`` (.ci/run installs it); skipped, with the reason, without it.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.reports import browser

pytestmark = pytest.mark.skipif(browser.executable() is None,
                                reason="chromium is not installed (apt-get install chromium)")

#: For each figure: plotly's SVG exists and how many of its line paths have a drawn shape.
DRAWN = """(() => {
  const out = {};
  document.querySelectorAll("div.plot").forEach(div => {
    const paths = [...div.querySelectorAll(".scatterlayer path.js-line, .scatterlayer path.point")];
    out[div.id] = {svg: div.querySelectorAll("svg.main-svg").length,
                   drawn: paths.filter(p => (p.getAttribute("d") || "").length > 20).length,
                   flagged: div.dataset.drawn === "yes"};
  });
  return out;
})()"""
ALL_DRAWN = """(() => { const d = [...document.querySelectorAll("div.plot")];
  return d.length > 0 && d.every(x => x.dataset.drawn === "yes"); })()"""


def open_page(path, workdir):
    with browser.Browser(workdir) as b:
        b.open(path)
        finished = b.wait_for(ALL_DRAWN, timeout=60)
        figures = b.evaluate(DRAWN)
        heading = b.evaluate("document.querySelector('h1').innerText")
        b.pump(0.5)
        shot = b.screenshot(workdir / "screenshot.png")
        return finished, figures, heading, b.log, shot


def colour_fraction(png, rgb, tolerance=40) -> float:
    from PIL import Image

    pixels = np.asarray(Image.open(png).convert("RGB"), dtype=int)
    return float(np.mean(np.all(np.abs(pixels - np.array(rgb)) < tolerance, axis=-1)))


@pytest.mark.parametrize("which", ["controller1/report.html", "controller2/report.html",
                                   "index.html"])
def test_report_opens_offline_draws_every_figure_without_console_errors(paper_suite, tmp_path,
                                                                        which):
    finished, figures, _, log, shot = open_page(paper_suite / which, tmp_path)
    assert log.errors == []
    assert finished, figures
    assert figures and all(f["svg"] >= 1 and f["drawn"] >= 1 for f in figures.values()), figures
    outside = [u for u in log.requests if not u.startswith(("file:", "data:", "blob:", "about:"))]
    assert outside == []
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("L"), dtype=float)
    assert pixels.std() > 10.0                               # not one flat colour
    assert colour_fraction(shot, (0x1f, 0x77, 0xb4)) > 1e-4  # the first trace's blue is on it


def test_a_hostile_scenario_name_opens_no_dialog(tmp_path, bundled_fmus):
    from cosim import api

    from reports import write_run_report
    from tests.reports.pages import rename_run

    scenario = api.load_scenario("controller1", {"duration": 6.5, "error_window": [6.0, 6.5]})
    run = api.run(scenario, tmp_path / "run", report=False)
    rename_run(run.folder, "<script>alert(1)</script>")   # a folder edited by hand
    write_run_report(run.folder)
    finished, _, heading, log, _ = open_page(run.folder / "report.html", tmp_path)
    assert finished and log.dialogs == [] and log.errors == []
    assert heading == "<script>alert(1)</script>"
