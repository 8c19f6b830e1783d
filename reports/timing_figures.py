"""The timing figures of a paced run or a served session, beside the tracking plots.

A paced run (``robocosim run --realtime``) records each step's lateness (its start against
its wall-clock deadline) and compute time; a served session (``robocosim serve``) records
the service's time from a request's arrival to its reply. Each gets a histogram on
logarithmic bins, read part by part (never the whole series at once), and the same signal
over the run's time, decimated so that the late steps survive.
"""

from __future__ import annotations

import numpy as np

from reports import plotly_spec as ps
from reports import series
from reports.loading import RunData
from reports.page import Figures, number

#: Histogram bin edges (s): [0, 1 us), then ten a decade from 1 us to 10 s, then beyond.
EDGES = np.concatenate([[0.0], np.logspace(-6, 1, 71), [np.inf]])
MAX_POINTS = 2000


def timed_columns(run: RunData) -> list[str]:
    """The timing columns of ``run``: lateness and compute (paced), compute (served)."""
    return [c for c in ("lateness", "compute") if run.column(c) is not None]


def histogram(run: RunData, column: str) -> np.ndarray:
    """Counts of ``column`` in the bins of :data:`EDGES`."""
    counts = np.zeros(EDGES.size - 1, dtype=np.int64)
    for part in series.iter_parts(run.folder, [column]):
        values = part[column][np.isfinite(part[column])]
        counts += np.histogram(values, EDGES)[0]
    return counts


def _steps(counts: np.ndarray, name: str, color: str) -> dict:
    """The histogram as a stepped line over the bins, in microseconds (the first bin drawn
    from 0.5 us, the last to 20 s); empty bins are gaps on the log scale."""
    lo = np.where(EDGES[:-1] > 0, EDGES[:-1], 0.5e-6) * 1e6
    y = np.where(counts > 0, counts, np.nan).astype(float)
    last = max(int(np.flatnonzero(counts).max()) + 2, 2) if counts.any() else 2
    x, y = lo[:last], np.append(y, np.nan)[:last]
    trace = ps.line(x, y, name, color, width=2)
    trace["line"]["shape"] = "hv"
    return trace


def _caption(run: RunData, paced: bool) -> str:
    m = run.metrics or {}

    def us(key):
        value = m.get(key)
        return "-" if value is None else number(1e6 * value, 4)
    if paced:
        return (f"Each step's lateness (its start against its deadline, every "
                f"{number(1e3 * (m.get('wall_period_s') or 0.0), 4)} ms of wall clock at "
                f"real-time factor {number(m.get('realtime_factor'))}) and compute time "
                f"(plant read, law step, plant write and doStep). Lateness p50 "
                f"{us('lateness_p50_s')} µs, p99 {us('lateness_p99_s')} µs, max "
                f"{us('lateness_max_s')} µs; {m.get('overruns', '-')} overruns (a step "
                f"whose work ended after the next deadline), policy: "
                f"{m.get('overrun_policy', '-')}.")
    return (f"The service's time from a request's arrival to its reply sent, per exchange: "
            f"p50 {us('compute_p50_s')} µs, p99 {us('compute_p99_s')} µs, max "
            f"{us('compute_max_s')} µs over {m.get('exchanges', '-')} exchanges.")


def figures(run: RunData, figs: Figures) -> list[dict]:
    """The histogram and the time plot of the run's timing; none for an unpaced run."""
    cols = timed_columns(run)
    if not cols:
        return []
    paced = "lateness" in cols
    names = {"lateness": "lateness", "compute": "compute time" if paced else "service time"}
    traces = [_steps(histogram(run, run.column(c)), names[c], ps.COLORS[i])
              for i, c in enumerate(cols)]
    spec = ps.figure(traces, xlabel="duration [µs]", ylabel="steps", log_y=True)
    spec["layout"]["xaxis"]["type"] = "log"
    title = "Lateness and compute time of the paced steps" if paced else \
        "Service time of the exchanges"
    hist = figs.add("fig-timing", spec, title, _caption(run, paced))
    signals = {c: (lambda p, c=run.column(c): 1e6 * p[c]) for c in cols}
    data = series.decimated(run.folder, signals, [run.column(c) for c in cols], MAX_POINTS)
    lines = [ps.line(*data[c], names[c], ps.COLORS[i], mode="markers")
             for i, c in enumerate(cols)]
    over_t = figs.add("fig-timing-t", ps.figure(lines, xlabel="t [s]", ylabel="[µs]",
                                                log_y=True),
                      "Lateness and compute time over the run" if paced else
                      "Service time over the session",
                      "The same per step, against the simulated time; the smallest and the "
                      "largest of each stretch of steps are drawn.")
    return [hist, over_t]
