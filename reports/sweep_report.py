"""``report.html`` of a sweep folder: outcomes per law, error distributions, heatmaps.

>>> from reports.sweep_report import write_report
>>> write_report("runs/paper_sensitivity")      # -> runs/paper_sensitivity/report.html

Reads ``sweep.json`` and ``results.parquet`` only (nothing is rerun). The page follows the run
reports' rules (:mod:`reports.page`): one self-contained file, plotly.js inlined, every string
autoescaped, figure data embedded as script-safe JSON. For each base (law): the distribution
of the maximum tracking error over the error window (box with every member, and its empirical
distribution function), the fraction of members that diverged or failed, a table per grid
point and, for a grid of two scalar keys, heatmaps of the median error over the grid.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reports import page
from reports import plotly_spec as ps
from reports.page import Figures, millimetres
from robocosim import sweepfolder as summary

FILE_NAME = "report.html"
#: Members listed by name in the "did not end ok" table, at most.
LISTED = 50



def _pct(fraction: float) -> str:
    return "-" if not np.isfinite(fraction) else f"{100 * fraction:.0f} %"


def _stats(g: summary.Group) -> list[str]:
    return [str(g.n), str(g.counts["ok"]), str(g.counts["diverged"]), str(g.counts["failed"]),
            _pct(g.not_ok_fraction), *(millimetres(g.quantile(q), 3)
                                       for q in (0.0, 0.5, 0.9, 1.0))]


STAT_HEADER = ("members", "ok", "diverged", "failed", "not ok", "min [mm]", "median [mm]",
               "90 % [mm]", "max [mm]")


def _log_axis(gs: list[summary.Group]) -> bool:
    errors = np.concatenate([g.errors_m for g in gs]) if gs else np.array([])
    errors = errors[errors > 0]
    return errors.size > 1 and errors.max() / errors.min() > 20


def _categories(gs: list[summary.Group], by_grid: bool) -> dict:
    """An x axis of categories in grid order, empty categories kept."""
    names = [", ".join(v for _, v in g.point) if by_grid else g.base for g in gs]
    return {"type": "category", "categoryorder": "array",
            "categoryarray": [ps.text(v) for v in dict.fromkeys(names)]}


def box_figure(gs: list[summary.Group], bases: list[str], figs: Figures) -> dict:
    """Max error per member, one box (with every point) per base and grid point."""
    by_grid = bool(gs and gs[0].point)
    traces = []
    for i, base in enumerate(bases):
        mine = [g for g in gs if g.base == base]
        x = [", ".join(v for _, v in g.point) if by_grid else base
             for g in mine for _ in g.errors_m]
        y = np.concatenate([g.errors_m for g in mine]) * 1e3 if mine else []
        traces.append({"type": "box", "name": ps.text(base), "x": [ps.text(v) for v in x],
                       "y": ps.typed(y), "boxpoints": "all", "jitter": 0.4, "pointpos": 0,
                       "marker": {"color": ps.COLORS[i % len(ps.COLORS)], "size": 4},
                       "line": {"width": 1.2}})
    xlabel = ", ".join(k for k, _ in gs[0].point) if by_grid else "base"
    spec = ps.figure(traces, xlabel=xlabel, ylabel="max |x − x_d| over the window [mm]",
                     log_y=_log_axis(gs), height=380)
    spec["layout"]["boxmode"] = "group"
    spec["layout"]["xaxis"].update(_categories(gs, by_grid))
    return figs.add("box", spec, "Maximum tracking error over the error window",
                    "One point per member that ended ok; the box spans the quartiles, the "
                    "line is the median. Diverged and failed members have no error over the "
                    "window and are counted in the next figure.", wide=True)


def ecdf_figure(totals: list[summary.Group], figs: Figures) -> dict:
    """The empirical distribution of the max error, over all members of each base."""
    traces = []
    for i, g in enumerate(totals):
        err = np.sort(g.errors_m) * 1e3
        frac = np.arange(1, err.size + 1) / g.n
        trace = ps.line(err, frac, g.base, ps.COLORS[i % len(ps.COLORS)], width=2)
        trace["line"]["shape"] = "hv"
        traces.append(trace)
    spec = ps.figure(traces, xlabel="max |x − x_d| over the window [mm]",
                     ylabel="fraction of members at or below", height=340)
    if _log_axis(totals):
        spec["layout"]["xaxis"]["type"] = "log"
    return figs.add("ecdf", spec, "Distribution of the maximum error, per law",
                    "Fraction of all members of a base whose max error is at most x. A curve "
                    "that stops below 1 does so by the fraction that diverged or failed.")


def not_ok_figure(gs: list[summary.Group], bases: list[str], figs: Figures) -> dict:
    """Fraction of members that diverged or failed, per base (and grid point)."""
    by_grid = bool(gs and gs[0].point)
    traces = []
    for i, base in enumerate(bases):
        mine = [g for g in gs if g.base == base]
        x = [ps.text(", ".join(v for _, v in g.point) if by_grid else base) for g in mine]
        hover = [ps.text(f"{g.counts['diverged']} diverged, {g.counts['failed']} failed of "
                         f"{g.n}") for g in mine]
        traces.append({"type": "bar", "name": ps.text(base), "x": x,
                       "y": [g.not_ok_fraction for g in mine], "hovertext": hover,
                       "marker": {"color": ps.COLORS[i % len(ps.COLORS)]}})
    spec = ps.figure(traces, xlabel=", ".join(k for k, _ in gs[0].point) if by_grid else "base",
                     ylabel="fraction diverged or failed", height=320)
    spec["layout"].update(barmode="group")
    spec["layout"]["yaxis"]["range"] = [0, 1.05]
    spec["layout"]["xaxis"].update(_categories(gs, by_grid))
    return figs.add("not-ok", spec, "Fraction that diverged or failed",
                    "Diverged: the run left the scenario's limits; failed: the FMU reported "
                    "an error (for instance a non-finite state) or the member's scenario was "
                    "invalid. The split is in the tables.")


def heatmap_figures(gs: list[summary.Group], bases: list[str], keys: list[str],
                    figs: Figures) -> list[dict]:
    """For a grid of two scalar keys: the median max error over the grid, per base."""
    if len(keys) != 2 or any(v is None for g in gs for v in g.values):
        return []
    xs = sorted({g.values[0] for g in gs})
    ys = sorted({g.values[1] for g in gs})
    out = []
    for base in bases:
        z = [[None] * len(xs) for _ in ys]
        text = [[""] * len(xs) for _ in ys]
        for g in (g for g in gs if g.base == base):
            i, j = ys.index(g.values[1]), xs.index(g.values[0])
            median = g.quantile(0.5)
            z[i][j] = None if median is None else 1e3 * median
            bad = g.n - g.counts["ok"]
            text[i][j] = ps.text(f"{millimetres(median, 3)} mm" + (f"<br>{bad}/{g.n} not ok"
                                                                   if bad else ""))
        trace = {"type": "heatmap", "x": [summary.label(v) for v in xs],
                 "y": [summary.label(v) for v in ys], "z": z, "text": text,
                 "texttemplate": "%{text}", "colorscale": "Viridis",
                 "colorbar": {"title": {"text": "median [mm]"}}, "hoverongaps": False}
        spec = ps.figure([trace], xlabel=keys[0], ylabel=keys[1], height=380)
        for axis in ("xaxis", "yaxis"):
            spec["layout"][axis]["type"] = "category"
        out.append(figs.add(f"heatmap-{len(out)}", spec, f"{base}: median max error",
                            "Median over the members that ended ok at each grid point; an "
                            "empty cell has none. 'not ok' counts diverged and failed."))
    return out


def _bad_rows(table) -> tuple[list[tuple], int]:
    bad = table[table["status"] != "ok"]
    rows = [(r["member"], r["base"], r["status"], page.number(_finite(r["diverged_at_s"])),
             r["message"] if isinstance(r["message"], str) else "")
            for _, r in bad.head(LISTED).iterrows()]
    return rows, max(0, len(bad) - LISTED)


def _finite(value):
    return float(value) if value is not None and np.isfinite(value) else None


def _header_rows(meta: dict, table) -> list[tuple[str, str]]:
    members = {m["index"]: m for m in meta["members"]}
    windows = set()
    if "window_t0_s" in table:
        windows = {(a, b) for a, b in zip(table["window_t0_s"], table["window_t1_s"])
                   if np.isfinite(a) and np.isfinite(b)}
    rows = [("members", str(len(table))), ("grid keys", ", ".join(meta["grid_keys"]) or "none"),
            ("random keys", ", ".join(meta["random_keys"]) or "none"),
            ("seed", page.number(meta.get("seed"))), ("source", meta.get("source", "")),
            ("bases", ", ".join(dict.fromkeys(m["label"] for m in members.values())))]
    if windows:
        rows.append(("error window [s]", "; ".join(f"[{a:g}, {b:g}]" for a, b in sorted(windows))))
    return rows


def write_report(folder: str | Path) -> Path:
    """Write ``folder/report.html`` for the sweep folder; return its path."""
    folder = Path(folder)
    meta, table = summary.read_folder(folder)
    keys = list(meta["grid_keys"])
    totals = summary.groups(meta, table, by_grid=False)
    points = summary.groups(meta, table) if keys else []
    bases = [g.base for g in totals]
    figs = Figures()
    figures = [box_figure(points or totals, bases, figs), ecdf_figure(totals, figs),
               not_ok_figure(points or totals, bases, figs)]
    heatmaps = heatmap_figures(points, bases, keys, figs)
    bad_rows, bad_more = _bad_rows(table)
    n_bad = int((table["status"] != "ok").sum())
    sweep_file = folder / "sweep.toml"
    return page.render(
        "sweep.html", folder / FILE_NAME, title=f"{meta['name']}: robocosim sweep report",
        figures=figs, suite=True,
        heading=meta["name"], description=meta.get("description") or "",
        banner=f"{len(table) - n_bad} of {len(table)} members ended ok; {n_bad} diverged "
               f"or failed.", banner_class="ok" if n_bad == 0 else "warning",
        header_rows=_header_rows(meta, table),
        law_header=("base", "law", *STAT_HEADER),
        law_rows=[(g.base, g.law, *_stats(g)) for g in totals],
        error_note="Errors are max |x − x_d| over each run's error window, among the members "
                   "that ended ok; 'not ok' is the fraction that diverged or failed.",
        law_figures=figures, heatmaps=heatmaps,
        point_header=("base", *keys, *STAT_HEADER),
        point_rows=[(g.base, *(v for _, v in g.point), *_stats(g)) for g in points],
        point_numeric=tuple(range(1, len(keys) + 1 + len(STAT_HEADER))),
        bad_rows=bad_rows, bad_more=bad_more,
        sweep_text=sweep_file.read_text(encoding="utf-8") if sweep_file.is_file() else "")
