"""The figures of one run: the paper's error and torque plots, estimates, det(J_hat), |s|.

Signals are decimated (:mod:`reports.series`) to a few thousand points per trace; the
command recorded on the row where a run stopped was never applied, so it is not drawn.
"""

from __future__ import annotations

import numpy as np

from reports import plotly_spec as ps
from reports import series, timing_figures
from reports.loading import RunData
from reports.page import Figures
from robocosim.runfolder import stopped_at

#: The paper's figure numbers (error, torque) for the laws it plots.
PAPER_FIGURES = {"controller1": (1, 2), "controller2": (3, 4), "transpose_jacobian": (5, 6),
                 "estimated_inertia": (7, None)}
MAX_POINTS = 2000


def _norm(cols: list[str], scale: float = 1.0):
    return lambda p: scale * np.sqrt(sum(p[c] ** 2 for c in cols))


def _applied(col: str):
    return lambda p: np.where(p["status"] == 0, p[col], np.nan)


def signals(run: RunData) -> tuple[dict, list[str]]:
    """What to draw for ``run``: derivations by name, and the columns they read."""
    (pos, rot), s = run.error_columns, run.indexed("s")
    dx = pos + rot
    u = run.indexed("tau") if run.torque else run.indexed("qd_cmd")
    est = run.indexed("ahat_d") + run.indexed("ahat_k")
    sig = {c: (lambda p, c=c: 1e3 * p[c]) for c in dx}      # mm and mrad
    sig["err"] = _norm(pos, 1e3)
    if rot:
        sig["rot"] = _norm(rot, 1e3)
    sig.update({c: _applied(c) for c in u})
    sig.update({c: (lambda p, c=c: p[c]) for c in est})
    det = run.column("det_J_hat")
    if det is not None:
        sig["det"] = lambda p: np.abs(p[det])
    if s:
        sig["s"] = _norm(s)
    return sig, [*dx, *u, *est, *s, "status", *([det] if det is not None else [])]


def read(run: RunData) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The decimated signals of ``run``."""
    sig, cols = signals(run)
    return series.decimated(run.folder, sig, cols, MAX_POINTS)


def recorded_end(run: RunData) -> float | None:
    """Time of the last recorded row, from the metrics (None when unknown)."""
    m = run.metrics or {}
    if m.get("rows") is None or m.get("step_s") is None:
        return None
    return float(run.scenario.get("start_time", 0.0)) + (m["rows"] - 1) * m["step_s"]


def marks(run: RunData, window: bool = True) -> list[dict]:
    """Shapes every time plot of the run carries: the error window (as far as the run got),
    the time a run diverged or failed."""
    shapes = []
    m = run.metrics or {}
    end = recorded_end(run)
    if window and m.get("error_window_s"):
        w0, w1 = m["error_window_s"]
        if end is None or end > w0:
            shapes.append(ps.band(w0, w1 if end is None else min(w1, end), "error window"))
    when = stopped_at(m)
    if m.get("status") in ("diverged", "failed") and when is not None:
        shapes.append(ps.vline(when, f"{m['status']} at {when:.4g} s", at="start",
                               anchor="right"))
    return shapes


def _paper_ref(run: RunData, which: int) -> str:
    fig = PAPER_FIGURES.get(run.law.get("name"), (None, None))[which]
    return f" Compare the paper's Fig. {fig}." if fig else ""


def error_figures(run: RunData, data, figs: Figures) -> list[dict]:
    pos, rot = run.error_columns
    traces = [ps.line(*data[c], f"Δx{i + 1} = x{i + 1} − x_d{i + 1}", ps.COLORS[i])
              for i, c in enumerate(pos)]
    comp = figs.add("fig-error", ps.figure(traces, xlabel="t [s]", ylabel="Δx [mm]",
                                           shapes=marks(run)),
                    "Task-space tracking error, components",
                    "Δx = x − x_d, the tool tip's position minus the desired one, per task "
                    "axis. The grey band is the error window of the metrics." + _paper_ref(run, 0))
    out = [comp]
    if rot:
        traces = [ps.line(*data[c], f"φ{axis} (Δx{len(pos) + i + 1})", ps.COLORS[len(pos) + i])
                  for i, (c, axis) in enumerate(zip(rot, "xyz"))]
        traces.append(ps.line(*data["rot"], "|φ|, the angle", ps.COLORS[7], dash="dot"))
        out.append(figs.add("fig-orientation", ps.figure(
            traces, xlabel="t [s]", ylabel="φ [mrad]", shapes=marks(run)),
            "Orientation error",
            "φ, the rotation vector of R R_dᵀ (base frame): the axis times the angle that "
            "turns the desired orientation into the tool's. Its norm is the angle between "
            "them; these are the task error's orientation rows, which the laws feed back."))
    norm = figs.add("fig-error-norm", ps.figure(
        [ps.line(*data["err"], "|Δx|", ps.COLORS[0])], xlabel="t [s]", ylabel="|Δx| [mm]",
        log_y=True, shapes=marks(run)), "Task-space tracking error, norm (log scale)",
        "|x − x_d| of the position on a log scale: exponential convergence is a straight line "
        "here.", wide=True)
    return [*out, norm]


def command_figure(run: RunData, data, figs: Figures) -> dict:
    cols = run.indexed("tau") if run.torque else run.indexed("qd_cmd")
    label = "τ{i}" if run.torque else "q̇{i},cmd"
    traces = [ps.line(*data[c], label.format(i=i + 1), ps.COLORS[i])
              for i, c in enumerate(cols)]
    if run.torque:
        title, ylabel = "Joint torques", "τ [N·m]"
        caption = "The torques the law commanded, held over each step." + _paper_ref(run, 1)
    else:
        title, ylabel = "Joint velocity commands", "q̇_cmd [rad/s]"
        caption = ("This law commands joint velocities to the FMU's own velocity servo "
                   "(paper Remark 3); the servo's torques are not recorded.")
    return figs.add("fig-command", ps.figure(traces, xlabel="t [s]", ylabel=ylabel,
                                             shapes=marks(run, window=False)), title, caption)


def estimate_figure(run: RunData, data, figs: Figures, kind: str) -> dict | None:
    cols = run.indexed(f"ahat_{kind}")
    if not cols:
        return None
    names = (run.manifest.get("robot") or {}).get(f"a{kind}_names") or []
    true = ((run.manifest.get("true_parameters") or {}).get(f"a_{kind}")) or None
    traces, shapes = [], marks(run, window=False)
    for i, c in enumerate(cols):
        color = ps.COLORS[i % len(ps.COLORS)]
        label = f"â_{kind}{i + 1}" + (f" ({names[i]})" if i < len(names) else "")
        traces.append(ps.line(*data[c], label, color))
        if true and i < len(true) and true[i] is not None:
            t = data[c][0]
            span = [t[0], t[-1]] if t.size else [0.0, 0.0]
            traces.append(ps.line(span, [true[i]] * 2, f"a_{kind}{i + 1} true", color,
                                  dash="dash", width=1))
    what = "dynamic" if kind == "d" else "kinematic"
    caption = (f"Estimated {what} parameters (solid) and their true values (dashed, same "
               f"colour)." if true else f"Estimated {what} parameters; the plant's true "
               f"values are not known to robocosim for this FMU.")
    unit = "[m]" if kind == "k" else "[model units]"
    spec = ps.figure(traces, xlabel="t [s]", ylabel=f"â_{kind} {unit}", shapes=shapes)
    return figs.add(f"fig-ahat-{kind}", spec, f"{what.capitalize()} parameter estimates â_{kind}",
                    caption)


def diagnostic_figures(run: RunData, data, figs: Figures) -> list[dict]:
    out = []
    if "det" in data:
        det = run.column("det_J_hat")
        unit = (run.unit(det) or "m2").replace("m2", "m²").replace("m3", "m³")
        redundant = run.manifest.get("robot", {}).get("redundant")
        what = ("det(Ĵ Ĵᵀ)^½, the estimated Jacobian's manipulability" if redundant else
                "|det Ĵ|, the estimated Jacobian's determinant")
        out.append(figs.add("fig-det", ps.figure(
            [ps.line(*data["det"], "|det Ĵ|", ps.COLORS[4])], xlabel="t [s]",
            ylabel=f"|det Ĵ| [{unit}]", shapes=marks(run, window=False)),
            what,
            "The laws invert Ĵ(q, â_k) (a redundant arm: Ĵ Ĵᵀ): a value near zero means the "
            "estimated kinematics are near-singular."))
    if "s" in data:
        out.append(figs.add("fig-s", ps.figure(
            [ps.line(*data["s"], "|s|", ps.COLORS[5])], xlabel="t [s]", ylabel="|s| [rad/s]",
            log_y=True, shapes=marks(run, window=False)),
            "|s|, the sliding vector (log scale)",
            "s = q̇ − q̇_r, the joint velocity minus the reference velocity of eq. (6)."))
    return out


def sections(run: RunData, data, figs: Figures) -> list[dict]:
    """The figure sections of a run report, in page order (``data`` from :func:`read`)."""
    errors = error_figures(run, data, figs)
    command = command_figure(run, data, figs)
    timing = timing_figures.figures(run, figs)      # paced runs and served sessions
    estimates = [f for f in (estimate_figure(run, data, figs, "d"),
                             estimate_figure(run, data, figs, "k")) if f]
    return [
        {"anchor": "tracking", "title": "Tracking error and command", "intro": "",
         "figures": [*errors[:-1], command, *timing, errors[-1]]},
        {"anchor": "estimates", "title": "Parameter estimates and diagnostics", "intro": "",
         "figures": [*estimates, *diagnostic_figures(run, data, figs)]},
    ]
