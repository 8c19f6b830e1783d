"""The sweep report: one offline page, escaped user text, and figures whose numbers are the
sweep table's (distribution of max error per law, heatmap of a 2-D grid, fraction not ok)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cosim.sweep.runner import write_table
from reports.sweep_report import write_report
from robocosim.runfolder import write_json
from tests.reports import browser, pages
from tests.reports.pages import values

EVIL = "<script>alert('x')</script>"
K = [10.0, 20.0]
ALPHA = [5.0, 10.0]


def _outcome(base: str, k: float, alpha: float, sample: int):
    """(status, max error in m): base B diverges at K = 20, alpha = 10; A fails once."""
    if base == "transpose_jacobian" and k == 20.0 and alpha == 10.0:
        return "diverged", None
    if base == "controller1" and k == 10.0 and alpha == 10.0 and sample == 0:
        return "failed", None
    scale = 1.0 if base == "controller1" else 10.0
    return "ok", 1e-3 * scale * (sample + 1) * (k / 10.0) * (alpha / 5.0)


def make_folder(tmp_path, grid_keys=("law.K", "law.alpha")):
    members, rows = [], []
    for base in ("controller1", "transpose_jacobian"):
        for k in K:
            for alpha in ALPHA if len(grid_keys) == 2 else [5.0]:
                for sample in range(3):
                    index = len(members)
                    varied = {"law.K": k, "law.alpha": alpha, "initial.q": [0.1 * sample, 1.0]}
                    varied = {key: varied[key] for key in (*grid_keys, "initial.q")}
                    members.append({"index": index, "id": f"{index:04d}-0000", "base": base,
                                    "label": base, "law": base, "overrides": varied,
                                    "varied": varied})
                    status, err = _outcome(base, k, alpha, sample)
                    rows.append({"index": index, "member": f"{index:04d}-0000", "base": base,
                                 "law": base, "status": status,
                                 "message": None if status == "ok" else f"{EVIL} went wrong",
                                 "diverged_at_s": 0.5 if status == "diverged" else None,
                                 "max_err_m": err, "window_t0_s": 6.0, "window_t1_s": 10.0,
                                 "reused": False})
    write_json(tmp_path / "sweep.json", {
        "robocosim_sweep": 1, "name": "synthetic", "description": f"a sweep {EVIL}",
        "source": "synthetic.toml", "seed": 3, "grid_keys": list(grid_keys),
        "random_keys": ["initial.q"], "members": members})
    (tmp_path / "sweep.toml").write_text(f"description = \"{EVIL}\"\n")
    write_table(tmp_path, rows)
    return tmp_path


@pytest.fixture
def page(tmp_path):
    return pages.read(write_report(make_folder(tmp_path)))


def test_report_is_one_offline_file_with_escaped_user_text(page):
    assert page.references == []
    assert all("src" not in attrs for attrs in page.scripts)
    assert EVIL not in page.html and f"a sweep {EVIL}" in page.text
    assert f"{EVIL} went wrong" in page.text       # the member's message, as text


@pytest.mark.skipif(browser.executable() is None, reason="chromium is not installed")
def test_report_draws_every_figure_offline_in_a_browser(tmp_path):
    (tmp_path / "sweep").mkdir()
    path = write_report(make_folder(tmp_path / "sweep"))
    drawn = """(() => { const d = [...document.querySelectorAll("div.plot")];
      return d.length === 5 && d.every(x => x.dataset.drawn === "yes"); })()"""
    with browser.Browser(tmp_path) as b:
        b.open(path)
        assert b.wait_for(drawn, timeout=60)
        b.pump(0.5)
        log = b.log
    assert log.errors == [] and log.dialogs == []
    assert [u for u in log.requests if not u.startswith(("file:", "data:", "blob:",
                                                          "about:"))] == []


def test_heatmap_cells_are_median_errors_of_the_ok_members(page):
    specs = page.figures
    a, b = specs["heatmap-0"]["data"][0], specs["heatmap-1"]["data"][0]
    assert a["x"] == ["10", "20"] and a["y"] == ["5", "10"]
    # controller1 at K = 10, alpha = 5: 1, 2, 3 mm; at K = 10, alpha = 10 the first failed
    assert a["z"][0][0] == pytest.approx(2.0)
    assert a["z"][1][0] == pytest.approx(np.median([4.0, 6.0]))
    assert "1/3 not ok" in a["text"][1][0]
    assert b["z"][0][1] == pytest.approx(40.0)
    assert b["z"][1][1] is None and "3/3 not ok" in b["text"][1][1]


def test_box_shows_every_ok_member_once(page):
    boxes = page.figures["box"]["data"]
    assert [t["name"] for t in boxes] == ["controller1", "transpose_jacobian"]
    assert [values(t["y"]).size for t in boxes] == [11, 9]
    assert np.sort(values(boxes[0]["y"]))[:3] == pytest.approx([1.0, 2.0, 2.0], rel=1e-6)


def test_not_ok_fraction_per_grid_point_and_per_law(page):
    bars = page.figures["not-ok"]["data"]
    assert values(bars[0]["y"]) == pytest.approx([0, 1 / 3, 0, 0])
    assert values(bars[1]["y"]) == pytest.approx([0, 0, 0, 1.0])
    ecdf = page.figures["ecdf"]["data"]
    assert values(ecdf[1]["y"]).max() == pytest.approx(9 / 12)  # stops at the ok fraction


def test_a_one_dimensional_grid_gets_no_heatmap(tmp_path):
    specs = pages.read(write_report(make_folder(tmp_path, grid_keys=("law.K",)))).figures
    assert not [fig_id for fig_id in specs if fig_id.startswith("heatmap")]
    assert [t["x"] for t in specs["not-ok"]["data"]][0] == ["10", "20"]


def test_a_folder_without_results_is_refused(tmp_path):
    from robocosim.errors import RunFolderError

    with pytest.raises(RunFolderError, match="sweep.json: missing"):
        write_report(tmp_path)


def test_grid_points_keep_their_order_when_the_first_law_has_no_error_there(tmp_path):
    folder = make_folder(tmp_path, grid_keys=("law.K",))
    table = pd.read_parquet(folder / "results.parquet")
    first = (table["base"] == "controller1") & (table["index"] < 3)     # K = 10
    table.loc[first, "status"], table.loc[first, "max_err_m"] = "diverged", None
    table.to_parquet(folder / "results.parquet", index=False)
    spec = pages.read(write_report(folder)).figures["box"]
    assert spec["layout"]["xaxis"]["categoryarray"] == ["10", "20"]
    assert set(spec["data"][0]["x"]) == {"20"}
