"""The linear-analysis section of a run report, from the run's analysis.json.

Shows the linear certainty-equivalence prediction of |Δx|(t) over the measured error, the
exact-parameter companion run where its folder is at hand, the poles of the continuous and
the sampled loop, predicted against measured decay rate and error floor, and the
analysis's own sentences on where the linear picture fails.
"""

from __future__ import annotations

import numpy as np

from reports import analysis as analysis_file
from reports import plotly_spec as ps
from reports import series
from reports.loading import RunData, folder_error_columns, is_run_folder
from reports.page import Figures, millimetres, number
from reports.run_figures import marks

INTRO = ("With the parameters known exactly, the closed loop is linear in Δx; its poles set "
         "how fast |Δx| decays, and sampling the loop every h leaves a small steady error. "
         "Below, that prediction is drawn over what this run measured.")


def _companion_error(run: RunData) -> tuple[np.ndarray, np.ndarray] | None:
    folder = analysis_file.companion_folder(run.analysis, run.folder)
    if folder is None or not is_run_folder(folder):
        return None
    dx, _ = folder_error_columns(folder)
    err = lambda p: 1e3 * np.sqrt(sum(p[c] ** 2 for c in dx))  # noqa: E731
    return series.decimated(folder, {"err": err}, dx, 2000)["err"]


def envelope_figure(run: RunData, err, figs: Figures) -> dict:
    a = run.analysis
    traces = [ps.line(*err, "|Δx| measured (this run)", ps.COLORS[0])]
    companion = _companion_error(run)
    if companion is not None:
        traces.append(ps.line(*companion, "|Δx| exact parameters, no adaptation (companion)",
                              ps.COLORS[2]))
    if a.envelope is not None:
        t, e = a.envelope
        traces.append(ps.line(t, 1e3 * e, "linear prediction", ps.COLORS[1], dash="dash",
                              width=2))
    shapes = marks(run, window=False)
    if a.fit_window is not None:
        t0, t1 = a.fit_window
        shapes.append(ps.band(t0, t1, "rate fit window"))
    for key, label, color, at in (("predicted_floor_m", "predicted floor", ps.COLORS[1], "end"),
                                  ("measured_floor_m", "measured floor", ps.COLORS[2], "start")):
        if a.number(key):
            shapes.append(ps.hline(1e3 * a.number(key), label, color, at))
    caption = ("Measured |x − x_d| (solid) against the linear certainty-equivalence "
               "prediction from this run's initial error (dashed); dashed horizontal lines "
               "are the predicted and measured steady floors.")
    if a.companion and companion is None:
        caption += (f" The companion run's folder {a.companion['folder']} is not at hand, so "
                    f"its curve is not drawn.")
    return figs.add("fig-envelope", ps.figure(traces, xlabel="t [s]", ylabel="|Δx| [mm]",
                                              log_y=True, shapes=shapes),
                    "Linear prediction against the measured error", caption, wide=True)


def poles_figure(a: analysis_file.Analysis, figs: Figures) -> dict:
    sc, zd = a.poles_continuous, a.poles_discrete
    circle = np.linspace(0.0, 2.0 * np.pi, 181)
    traces = [ps.markers(sc.real, sc.imag, "continuous poles s", ps.COLORS[0]),
              ps.line(np.cos(circle), np.sin(circle), "unit circle", "#999", width=1,
                      xaxis="x2", yaxis="y2"),
              ps.markers(zd.real, zd.imag, "sampled poles z", ps.COLORS[3], xaxis="x2",
                         yaxis="y2")]
    if a.poles_mapped is not None:
        traces.append(ps.markers(a.poles_mapped.real, a.poles_mapped.imag,
                                 "exp(s h) of the continuous poles", ps.COLORS[0],
                                 "circle-open", xaxis="x2", yaxis="y2"))
    spec = ps.figure(traces, xlabel="Re s [1/s]", ylabel="Im s [1/s]", height=360)
    layout = spec["layout"]
    layout["xaxis"]["domain"] = [0.0, 0.44]
    layout["xaxis2"] = {**layout["xaxis"], "domain": [0.56, 1.0], "anchor": "y2",
                        "title": {"text": "Re z"}}
    layout["yaxis2"] = {**layout["yaxis"], "anchor": "x2", "scaleanchor": "x2",
                        "title": {"text": "Im z"}}
    if zd.size:
        reach = max(0.02, 1.25 * float(np.max(np.abs(zd - 1.0))))
        layout["xaxis2"]["range"] = [1.0 - reach, 1.0 + 0.25 * reach]
        layout["yaxis2"]["range"] = [-0.625 * reach, 0.625 * reach]
    return figs.add("fig-poles", spec, "Closed-loop poles",
                    "Left: the continuous-time loop (s-plane). Right: the same loop sampled "
                    "with the run's step (z-plane), zoomed on z = 1 where short steps put the "
                    "poles; the grey arc is the unit circle, inside it is stable.", wide=True)


def pole_rows(a: analysis_file.Analysis) -> list[tuple]:
    rows = []
    for p in a.poles_continuous:
        mod = abs(p)
        note = f"ζ = {-p.real / mod:.3g}" if mod > 0 else "at the origin"
        rows.append(("s-plane", number(p.real), number(p.imag), number(mod), note))
    for z in a.poles_discrete:
        rows.append(("z-plane", number(z.real), number(z.imag), number(abs(z)),
                     "stable (|z| < 1)" if abs(z) < 1 else "not stable (|z| ≥ 1)"))
    return rows


def _ratio(measured, predicted) -> str:
    if measured is None or not predicted:
        return "-"
    return number(measured / predicted, 3)


def compare_rows(a: analysis_file.Analysis) -> list[tuple]:
    pr, mr = a.number("predicted_rate_per_s"), a.number("measured_rate_per_s")
    pf, mf = a.number("predicted_floor_m"), a.number("measured_floor_m")
    window = a.fit_window
    fit = f" (fit over {window[0]:g}-{window[1]:g} s)" if window else ""
    rows = [(f"decay rate of |Δx| [1/s]{fit}", number(pr), number(mr), _ratio(mr, pr)),
            ("steady error floor from sampling [mm]", millimetres(pf), millimetres(mf),
             _ratio(mf, pf))]
    # optional fields analyze writes beyond the contract, shown when present
    sr = a.number("sampled_rate_per_s")
    if sr is not None:
        rows.insert(1, ("decay rate, sampled loop [1/s]", number(sr), number(mr),
                        _ratio(mr, sr)))
    pmax, mmax = a.number("predicted_floor_max_m"), a.number("measured_floor_max_m")
    if pmax is not None or mmax is not None:
        rows.append(("peak steady error [mm]", millimetres(pmax), millimetres(mmax),
                     _ratio(mmax, pmax)))
    return rows


def section(run: RunData, err, figs: Figures) -> dict | None:
    """The analysis part of the report context, or None without analysis.json."""
    a = run.analysis
    if a is None:
        return None
    design = [(k, number(v) if not isinstance(v, (list, dict)) else str(v))
              for k, v in a.design.items()]
    companion = a.companion
    if companion:
        cm = companion.get("metrics") or {}
        design.append(("companion run", f"{companion['folder']} (status "
                                        f"{cm.get('status', '-')}, max |Δx| in window "
                                        f"{millimetres(cm.get('max_err_m'))} mm)"))
    return {"intro": INTRO, "figures": [envelope_figure(run, err, figs), poles_figure(a, figs)],
            "compare_header": ("quantity", "predicted", "measured", "measured / predicted"),
            "compare_rows": compare_rows(a), "design_rows": design,
            "pole_header": ("plane", "Re", "Im", "modulus", "note"),
            "pole_rows": pole_rows(a), "fails": a.fails}
