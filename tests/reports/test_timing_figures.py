"""The timing figures beside the tracking plots: a paced run's lateness and compute-time
histogram, a served session's service time; none for an unpaced run."""

from __future__ import annotations

import numpy as np
import pandas as pd

from cosim import api
from reports import timing_figures, write_run_report
from reports.loading import load_run

SHORT = {"duration": 0.1, "error_window": [0.05, 0.1]}


def test_a_paced_run_report_has_the_lateness_histogram_beside_the_tracking(tmp_path):
    result = api.run(api.load_scenario("controller1", {**SHORT, "realtime.factor": 1.0}),
                     tmp_path / "paced")
    page = (result.folder / "report.html").read_text()
    assert page.index('id="tracking"') < page.index("fig-timing") < page.index('id="estimates"')
    assert "Lateness and compute time of the paced steps" in page
    assert "overruns (a step whose work ended after the next deadline), policy: continue" in page
    run = load_run(result.folder)
    lateness = pd.read_parquet(result.folder / "timeseries")["lateness"].to_numpy()
    counts = timing_figures.histogram(run, "lateness")
    assert counts.sum() == lateness.size == 21
    first = np.searchsorted(timing_figures.EDGES, lateness.max(), side="right") - 1
    assert counts[first] >= 1 and counts[first + 1:].sum() == 0


def test_an_unpaced_run_report_has_no_timing_figures(tmp_path):
    result = api.run(api.load_scenario("controller1", SHORT), tmp_path / "free", report=False)
    assert timing_figures.timed_columns(load_run(result.folder)) == []
    write_run_report(result.folder)
    assert "fig-timing" not in (result.folder / "report.html").read_text()
