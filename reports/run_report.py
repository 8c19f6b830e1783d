"""``report.html`` of one run folder: header, the paper's figures, linear analysis, metrics.

>>> from reports.run_report import write_run_report
>>> write_run_report("runs/controller1")        # -> runs/controller1/report.html
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from reports import analysis_section, page, run_figures
from reports.loading import RunData, load_run
from reports.page import Figures, millimetres, number
from robocosim.runfolder import stopped_at

FILE_NAME = "report.html"

#: metrics.json keys: (how to show the value, unit, meaning).
METRICS = {
    "status": ("text", "", "ok, diverged (the state left the limits; data kept), failed (an "
                           "FMU error) or incomplete (killed or still running)"),
    "message": ("text", "", "why the run stopped early"),
    "stopped_at_s": ("num", "s", "time at which the run stopped early (the failing call or the "
                     "row that diverged)"),
    "diverged_at_s": ("num", "s", "time of the row at which the run diverged"),
    "error_window_s": ("text", "s", "window over which the error metrics are taken"),
    "max_err_m": ("mm", "mm", "largest |x − x_d| in the error window"),
    "rms_err_m": ("mm", "mm", "RMS of |x − x_d| in the error window"),
    "final_err_m": ("mm", "mm", "|x − x_d| on the last recorded row"),
    "max_err_rad": ("mm", "mrad", "orientation: largest angle |φ| of R R_dᵀ in the error "
                                  "window"),
    "rms_err_rad": ("mm", "mrad", "orientation: RMS of |φ| in the error window"),
    "final_err_rad": ("mm", "mrad", "orientation: |φ| on the last recorded row"),
    "min_abs_det_Jhat": ("num", "m²", "smallest |det Ĵ| over the run"),
    "peak_abs_tau_Nm": ("num", "N·m", "largest joint torque |τ_i| over the run"),
    "peak_abs_tau_Nm_in_window": ("num", "N·m", "largest |τ_i| in the error window"),
    "rms_tau_Nm": ("num", "N·m", "RMS of the joint torques over the run and the joints"),
    "peak_abs_qd_cmd_rad_s": ("num", "rad/s", "largest joint velocity command over the run"),
    "peak_abs_qd_cmd_rad_s_in_window": ("num", "rad/s", "largest velocity command in the window"),
    "rms_qd_cmd_rad_s": ("num", "rad/s", "RMS of the velocity commands over the run and joints"),
    "steps": ("num", "", "communication steps (doStep calls) completed"),
    "rows": ("num", "", "rows recorded in the time series"),
    "step_s": ("num", "s", "communication step h"),
    "duration_s": ("num", "s", "scheduled duration"),
    "wall_s": ("num", "s", "wall-clock time of the simulation loop"),
    "realtime_factor": ("num", "", "paced run: simulated seconds per wall-clock second"),
    "wall_period_s": ("num", "s", "paced run: wall-clock time between two deadlines"),
    "overrun_policy": ("text", "", "paced run: what overruns do (continue, or fail after N "
                                   "in a row)"),
    "lateness_p50_s": ("num", "s", "paced run: median lateness of a step's start against "
                                   "its deadline"),
    "lateness_p99_s": ("num", "s", "paced run: 99th percentile of the lateness"),
    "lateness_max_s": ("num", "s", "paced run: largest lateness"),
    "compute_p50_s": ("num", "s", "median compute time of a step (paced) or an exchange "
                                  "(served)"),
    "compute_p99_s": ("num", "s", "99th percentile of the compute time"),
    "compute_max_s": ("num", "s", "largest compute time"),
    "overruns": ("num", "", "paced run: steps whose work ended after the next deadline"),
    "overruns_max_in_row": ("num", "", "paced run: most overruns in a row"),
    "fifo_priority": ("num", "", "paced run: SCHED_FIFO priority (0: the normal scheduler)"),
    "requests_received": ("num", "", "served: datagrams received"),
    "exchanges": ("num", "", "served: requests answered (rows)"),
    "dropped": ("text", "", "served: requests dropped, by reason"),
    "silences": ("num", "", "served: timeouts (serve.timeout_s without a request)"),
    "longest_silence_s": ("num", "s", "served: longest time between two requests"),
}
SHOWN_ELSEWHERE = {"scenario", "law", "final_ahat_d", "final_ahat_k"}
SUFFIX_UNITS = (("_Nm", "N·m"), ("_rad_s", "rad/s"), ("_m", "m"), ("_s", "s"))


def status_text(run: RunData) -> str:
    """One sentence on how the run ended."""
    m = run.metrics
    if m is None or run.status == "incomplete":
        return "Incomplete: the run did not finish; what was recorded is shown."
    when = stopped_at(m)
    at = f" at t = {when:.4g} s" if when is not None else ""
    if run.status == "ok":
        w0, w1 = m.get("error_window_s") or (None, None)
        err = millimetres(m.get("max_err_m"))
        turn = (f", max angle of R R_dᵀ {millimetres(m['max_err_rad'])} mrad"
                if m.get("max_err_rad") is not None else "")
        return (f"Finished: {m.get('steps')} steps of h = {number(1e3 * m['step_s'])} ms; "
                f"max |x − x_d| over [{w0:g}, {w1:g}] s = {err} mm{turn}.") if w0 is not None \
            else f"Finished: {m.get('steps')} steps."
    return (f"{run.status.capitalize()}{at}: {m.get('message') or 'no message'}. Every row up "
            f"to that step is kept and drawn below.")


def _fmt(value: Any) -> str:
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    if isinstance(value, dict):
        return ", ".join(f"{k} = {_fmt(v)}" for k, v in value.items()) or "-"
    return number(value, 6)


def header_rows(run: RunData) -> list[tuple[str, str]]:
    man, sc, law = run.manifest, run.scenario, run.law
    fmu = man.get("fmu") or {}
    pkgs = ", ".join(f"{k} {v}" for k, v in (man.get("packages") or {}).items() if v)
    plat = man.get("platform") or {}
    traj = sc.get("trajectory") or {}
    return [
        ("Scenario", run.name), ("Source", (man.get("scenario") or {}).get("source", "-")),
        ("Law", f"{law.get('title', '-')} ({law.get('name', '-')}), paper eqs. "
                f"{law.get('equations', '-')}; commands {law.get('command', '-')}"),
        ("Robot model", (man.get("robot") or {}).get("model", "-")),
        ("Trajectory", _fmt(traj)),
        ("Step, duration", f"h = {_fmt(sc.get('step'))} s, {_fmt(sc.get('duration'))} s from "
                           f"t0 = {_fmt(sc.get('start_time', 0.0))} s"),
        ("Loop order", man.get("step_order", "-")),
        *_plant_rows(man, fmu),
        ("Status", run.status), ("Created (UTC)", man.get("created_utc", "-")),
        ("Packages", pkgs or "-"),
        ("Platform", f"Python {plat.get('python', '-')} on {plat.get('system', '-')} "
                     f"{plat.get('machine', '')}".strip()),
    ]


def _plant_rows(man: dict, fmu: dict) -> list[tuple[str, str]]:
    service = man.get("service")
    if service:                       # a served session: the plant is the client's
        return [("Plant", f"the client's, served over UDP at {service.get('address', '-')} "
                          f"(packet version {service.get('packet_version', '-')}; "
                          f"docs/serve.md)")]
    return [("Plant FMU", f"{fmu.get('name', '-')} (model {fmu.get('model_name', '-')}, FMI "
                          f"{fmu.get('fmi_version', '-')}, {fmu.get('interface', '-')})"),
            ("FMU SHA-256", fmu.get("sha256", "-"))]


#: Matrices with more rows than this are summarised (scenario.toml keeps every entry).
SHOWN_ROWS = 4


def _gain(value: Any) -> str:
    """A gain for the table: a small one in full, a large matrix by its shape, whether it
    is diagonal, and its diagonal's or its eigenvalues' range."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return _fmt(value)
    if a.ndim != 2 or a.shape[0] <= SHOWN_ROWS or a.shape[0] != a.shape[1]:
        return _fmt(value)
    shape = f"{a.shape[0]} × {a.shape[1]}"
    d = np.diag(a)
    if np.count_nonzero(a - np.diag(d)) == 0:
        if np.all(d == d[0]):
            return f"{number(d[0], 6)} I ({shape})"
        return f"diagonal {shape}: [{', '.join(number(v, 6) for v in d)}]"
    if np.allclose(a, a.T, rtol=0, atol=1e-12 * max(1.0, float(np.max(np.abs(a))))):
        eig = np.linalg.eigvalsh(0.5 * (a + a.T))
        return (f"symmetric {shape}, eigenvalues {number(eig[0], 4)} to {number(eig[-1], 4)} "
                f"(every entry in scenario.toml)")
    return f"{shape} matrix (every entry in scenario.toml)"


def gain_rows(run: RunData) -> list[tuple[str, str]]:
    law = run.scenario.get("law") or {}
    rows = [(k, _gain(v)) for k, v in law.items() if k != "name"]
    initial = run.scenario.get("initial") or {}
    rows += [(f"initial {k}", _fmt(v)) for k, v in initial.items()]
    return rows


def plant_rows(run: RunData) -> list[tuple[str, str]]:
    fmu = run.manifest.get("fmu") or {}
    return [("FMU file", fmu.get("path", "-")), ("Description", fmu.get("description") or "-"),
            ("GUID / token", fmu.get("guid", "-")),
            ("Generation tool", fmu.get("generation_tool") or "-"),
            ("Port map", fmu.get("port_map", "-")),
            ("Parameters set", _fmt(fmu.get("parameters") or {})),
            ("Platform", _fmt(run.manifest.get("platform") or {}))]


def metric_rows(run: RunData) -> list[tuple[str, str, str, str]]:
    rows = []
    for key, value in (run.metrics or {}).items():
        if key in SHOWN_ELSEWHERE:
            continue
        how, unit, meaning = METRICS.get(key, ("num", next(
            (u for s, u in SUFFIX_UNITS if key.endswith(s)), ""), ""))
        shown = millimetres(value) if how == "mm" else _fmt(value) if value is not None else "-"
        rows.append((key, shown, unit, meaning))
    return rows


def parameter_rows(run: RunData) -> list[tuple]:
    rows = []
    true = run.manifest.get("true_parameters") or {}
    names = run.manifest.get("robot") or {}
    for kind in ("d", "k"):
        final = (run.metrics or {}).get(f"final_ahat_{kind}")
        initial = (run.scenario.get("initial") or {}).get(f"ahat_{kind}")
        if not final and not initial:
            continue
        labels = names.get(f"a{kind}_names") or []
        real = true.get(f"a_{kind}") or []
        for i in range(max(len(final or []), len(initial or []))):
            f = final[i] if final and i < len(final) else None
            r = real[i] if i < len(real) else None
            rows.append((f"a_{kind}{i + 1}", labels[i] if i < len(labels) else "",
                         number((initial or [None] * (i + 1))[i]), number(f), number(r),
                         number(f - r) if f is not None and r is not None else "-"))
    return rows


def write_run_report(folder: str | Path) -> Path:
    """Write ``folder/report.html`` from the run folder; return its path."""
    run = load_run(folder)
    figs = Figures()
    data = run_figures.read(run)
    sections = run_figures.sections(run, data, figs)
    analysis = analysis_section.section(run, data["err"], figs)
    toc = [("run", "The run"), *((s["anchor"], s["title"]) for s in sections)]
    toc += [("analysis", "Linear analysis")] if analysis else []
    toc += [("metrics", "Metrics"), ("plant", "Plant and environment")]
    return page.render(
        "run.html", run.folder / FILE_NAME, title=f"{run.name}: robocosim run report",
        figures=figs, run={"name": run.name, "status": run.status, "status_text": status_text(run),
                           "description": run.scenario.get("description") or ""},
        warnings=run.warnings, toc=toc, header_rows=header_rows(run), gain_rows=gain_rows(run),
        sections=sections, analysis=analysis, metric_rows=metric_rows(run),
        parameter_rows=parameter_rows(run), plant_rows=plant_rows(run))
