"""``index.html`` of a suite folder: every run linked and compared, the paper's claims judged.

>>> from reports.suite_report import write_suite_report
>>> write_suite_report("runs/paper")            # -> runs/paper/index.html
"""

from __future__ import annotations

import json
from pathlib import Path
from urllib.parse import quote

import numpy as np

from reports import claims as paper_claims
from reports import measures as run_measures
from reports import page, series
from reports import plotly_spec as ps
from reports.loading import RunData, load_run, runs_in_suite
from reports.page import Figures, millimetres, number
from reports.run_report import FILE_NAME as RUN_REPORT
from reports.run_report import write_run_report
from reports.suite_text import heading, intro, law_line, law_notes, run_note, summary
from robocosim.runfolder import stopped_at

FILE_NAME = "index.html"
RUN_HEADER = ("run", "law", "status", "max |Δx| [mm]", "RMS |Δx| [mm]", "final |Δx| [mm]",
              "peak |τ| [N·m]", "RMS τ [N·m]", "min |det Ĵ| [m²]")
LINEAR_HEADER = ("run", "predicted rate [1/s]", "measured rate [1/s]", "predicted floor [mm]",
                 "measured floor [mm]")


def _dx_columns(run: RunData) -> list[str]:
    return run.error_columns[0]


def error_norm(run: RunData) -> tuple[np.ndarray, np.ndarray]:
    cols = _dx_columns(run)
    return series.decimated(run.folder, {"err": lambda p: 1e3 * np.sqrt(
        sum(p[c] ** 2 for c in cols))}, cols)["err"]


def torque_peak(run: RunData) -> tuple[np.ndarray, np.ndarray]:
    cols = run.indexed("tau")
    return series.decimated(run.folder, {"tau": lambda p: np.where(
        p["status"] == 0, np.max(np.abs(np.vstack([p[c] for c in cols])), axis=0), np.nan)},
        [*cols, "status"])["tau"]


def _label(run: RunData) -> str:
    m = run.metrics or {}
    if stopped_at(m) is not None:
        return f"{run.name} ({run.status} at {stopped_at(m):.3g} s)"
    return run.name


def _window_band(runs: list[RunData]) -> list[dict]:
    windows = {tuple(r.metrics["error_window_s"]) for r in runs
               if r.metrics and r.metrics.get("error_window_s")}
    return [ps.band(*next(iter(windows)), "error window")] if len(windows) == 1 else []


def overview_figure(runs: list[RunData], errors: dict, figs: Figures) -> dict:
    traces = [ps.line(*errors[r.name], _label(r), ps.COLORS[i % len(ps.COLORS)])
              for i, r in enumerate(runs)]
    laws = {r.law.get("name") for r in runs}
    shapes = _window_band(runs) + [
        ps.hline(1e3 * paper_claims.CLAIMED_M[law], f"paper: {label}")
        for law, label in ((paper_claims.C1, "Controller I ≈ 1.5 mm"),
                           (paper_claims.TJ, "baseline ≈ 6 mm")) if law in laws]
    return figs.add("fig-all-errors", ps.figure(traces, xlabel="t [s]", ylabel="|x − x_d| [mm]",
                                                log_y=True, shapes=shapes, height=460),
                    "|x − x_d| of every run (log scale)",
                    "The tracking error of each law against time. The dashed lines are the "
                    "levels the paper reports after t = 6 s; the grey band is the error window "
                    "the metrics use. A run that diverged stops where it diverged.", wide=True)


def convergence_figure(by_law: dict, errors: dict, measure, figs: Figures) -> dict | None:
    laws = (paper_claims.EI, paper_claims.C1)
    if not all(law in by_law and by_law[law].status == "ok" for law in laws):
        return None
    traces, shapes = [], []
    for i, law in enumerate(laws):
        run, m = by_law[law], measure(law)
        color = ps.COLORS[2 if i == 0 else 0]
        traces.append(ps.line(*errors[run.name], run.name, color))
        shapes.append(ps.hline(1e3 * m.level_m, f"{run_measures.SETTLE_FRACTION:g} × |Δx(0)|"))
        if m.convergence_s is not None:
            shapes.append(ps.vline(m.convergence_s, f"{run.name}: {m.convergence_s:.3g} s",
                                   color, at="start"))
    return figs.add("fig-convergence", ps.figure(traces, xlabel="t [s]",
                                                 ylabel="|x − x_d| [mm]", log_y=True,
                                                 shapes=shapes),
                    "Convergence: estimated-inertia feedback against Controller I",
                    "Vertical lines: the convergence time, after which |x − x_d| stays below "
                    "the dashed level (a fixed fraction of the initial error).")


def components_figure(by_law: dict, figs: Figures) -> dict | None:
    laws = (paper_claims.EI, paper_claims.C1)
    if not all(law in by_law and by_law[law].status == "ok" for law in laws):
        return None
    window = by_law[laws[0]].metrics.get("error_window_s")
    traces, peak = [], 0.0
    for i, law in enumerate(laws):
        run = by_law[law]
        cols = _dx_columns(run)
        data = series.decimated(run.folder, {c: (lambda p, c=c: 1e3 * p[c]) for c in cols},
                                cols)
        for j, c in enumerate(cols):
            t, y = data[c]
            inside = (t >= window[0]) & (t <= window[1]) if window else np.ones(t.size, bool)
            peak = max(peak, float(np.nanmax(np.abs(y[inside]), initial=0.0)))
            traces.append(ps.line(t, y, f"{run.name}: Δx{j + 1}", ps.COLORS[2 if i == 0 else 0],
                                  dash=None if j == 0 else "dot"))
    spec = ps.figure(traces, xlabel="t [s]", ylabel="Δx_i [mm]",
                     shapes=_window_band([by_law[law] for law in laws]))
    if window and peak > 0:
        spec["layout"]["xaxis"]["range"] = list(window)
        spec["layout"]["yaxis"]["range"] = [-1.1 * peak, 1.1 * peak]
    return figs.add("fig-axes", spec, "Uniformity: the error along each task axis",
                    "Each task axis's error over the error window (solid: axis 1, dotted: "
                    "axis 2; zoom out for the whole run). The axis imbalance is the ratio of "
                    "the two axes' peaks in this window.")


def torque_figure(by_law: dict, figs: Figures) -> dict | None:
    laws = (paper_claims.C1, paper_claims.TJ)
    if not all(law in by_law and by_law[law].torque for law in laws):
        return None
    traces = [ps.line(*torque_peak(by_law[law]), by_law[law].name, ps.COLORS[i * 3])
              for i, law in enumerate(laws)]
    return figs.add("fig-torque", ps.figure(traces, xlabel="t [s]", ylabel="max_i |τ_i| [N·m]"),
                    "Torque: Controller I against the baseline",
                    "The larger of the two joint torques at each step, as in the paper's "
                    "Figs. 2 and 6.")


def _status(run: RunData) -> str:
    m = run.metrics or {}
    when = stopped_at(m)
    return run.status + (f" at {when:.4g} s" if when is not None else "")


def run_rows(runs: list[RunData]) -> list[tuple]:
    from markupsafe import Markup

    rows = []
    for r in runs:
        m = r.metrics or {}
        link = Markup('<a href="{}">{}</a>').format(f"{quote(r.folder.name)}/{RUN_REPORT}",
                                                     r.name)
        rows.append((link, law_line(r), _status(r), millimetres(m.get("max_err_m")),
                     millimetres(m.get("rms_err_m")), millimetres(m.get("final_err_m")),
                     number(m.get("peak_abs_tau_Nm")), number(m.get("rms_tau_Nm")),
                     number(m.get("min_abs_det_Jhat"))))
    return rows


def linear_rows(runs: list[RunData]) -> list[tuple]:
    return [(r.name, number(a.number("predicted_rate_per_s")),
             number(a.number("measured_rate_per_s")), millimetres(a.number("predicted_floor_m")),
             millimetres(a.number("measured_floor_m")))
            for r in runs if (a := r.analysis) is not None]


#: The figures of the index that hold the evidence for each kind of claim.
EVIDENCE = {"level": (("fig-all-errors", "error of every law"),),
            "accuracy": (("fig-all-errors", "error of every law"),),
            "inertia": (("fig-convergence", "convergence"), ("fig-axes", "uniformity")),
            "torque": (("fig-torque", "torque"),)}


def evidence_links(claim, by_law: dict, figs: Figures):
    """Links to the figures and the run reports a claim's verdict rests on."""
    from markupsafe import Markup

    links = [Markup('<a href="#{}">{}</a>').format(fig, label)
             for fig, label in EVIDENCE.get(claim.kind, ()) if fig in figs.specs]
    links += [Markup('<a href="{}">{} report</a>').format(
        f"{quote(by_law[law].folder.name)}/{RUN_REPORT}", by_law[law].name)
        for law in claim.laws if law in by_law]
    return Markup(", ").join(links) if links else "-"


def _pick(runs: list[RunData]) -> tuple[dict[str, RunData], list[str]]:
    """Law name -> the run the claims use (the one named after the law if several)."""
    by_law, notes = {}, []
    for law in {r.law.get("name") for r in runs}:
        same = [r for r in runs if r.law.get("name") == law]
        named = [r for r in same if r.folder.name == law]
        by_law[law] = (named or same)[0]
        if len(same) > 1:
            notes.append(f"Several runs use the law {law}; the claims use {by_law[law].name}.")
    return by_law, notes


def _order(folder: Path, order: list[Path] | None) -> list[Path]:
    if order is not None:
        return [Path(p) for p in order]
    runs = runs_in_suite(folder)
    summary = folder / "summary.json"
    try:
        names = [r["scenario"] for r in json.loads(summary.read_text("utf-8"))["runs"]]
    except (OSError, ValueError, KeyError, TypeError):
        return runs
    rank = {name: i for i, name in enumerate(names)}
    return sorted(runs, key=lambda p: (rank.get(p.name, len(rank)), p.name))


def write_suite_report(folder: str | Path, runs: list[Path] | None = None, *,
                       rebuild_runs: bool = False) -> Path:
    """Write ``folder/index.html`` for the run folders in ``folder`` (or ``runs``, in order).

    A run whose report.html is missing gets one (``rebuild_runs`` rewrites every one).
    """
    folder = Path(folder)
    loaded = [load_run(p) for p in _order(folder, runs)]
    for r in loaded:
        if rebuild_runs or not (r.folder / RUN_REPORT).is_file():
            write_run_report(r.folder)
    by_law, notes = _pick(loaded)
    cache: dict[str, run_measures.ErrorMeasures] = {}

    def measure(law: str) -> run_measures.ErrorMeasures:
        if law not in cache:
            run = by_law[law]
            cache[law] = run_measures.error_measures(run.folder, run.metrics["error_window_s"])
        return cache[law]

    claims = paper_claims.assess({law: (r.name, r.metrics) for law, r in by_law.items()},
                                 measure)
    errors = {r.name: error_norm(r) for r in loaded}
    figs = Figures()
    overview = [overview_figure(loaded, errors, figs)]
    evidence_figs = [f for f in (convergence_figure(by_law, errors, measure, figs),
                                 components_figure(by_law, figs), torque_figure(by_law, figs))
                     if f]
    warnings = notes + [f"{r.name}: {w}" for r in loaded for w in r.warnings]
    links = [evidence_links(c, by_law, figs) for c in claims]
    return page.render(
        "suite.html", folder / FILE_NAME, title=f"{folder.name}: robocosim suite report",
        figures=figs, suite=True, heading=heading(loaded, folder.name), folder=str(folder),
        intro=intro(loaded), summary=summary(claims), laws=law_notes(loaded), warnings=warnings,
        claims=list(zip(claims, links)), run_header=RUN_HEADER,
        run_rows=run_rows(loaded), run_note=run_note(loaded), linear_header=LINEAR_HEADER,
        linear_rows=linear_rows(loaded), overview=overview, evidence=evidence_figs,
        rules=paper_claims.RULES)
