"""The prose of the suite report: what the runs are, for a reader without the paper at hand.

Numbers in it (trajectory, initial error, step) are read from the run folders.
"""

from __future__ import annotations

import math

from reports.loading import RunData
from reports.page import millimetres, number

#: One sentence per law of the paper: what it does.
LAW_NOTES = {
    "controller1": "Adaptive Controller I: joint-space feedback −K s (constant K) around a "
                   "reference velocity built with the inverse of the estimated Jacobian Ĵ; it "
                   "adapts the dynamic and the kinematic parameters (eqs. 6-13).",
    "controller2": "Adaptive Controller II: the reference velocity corrects the error through "
                   "the transpose Ĵᵀ instead of the inverse (eqs. a8, 11, 12, a10); the paper "
                   "lowers α to 1.5 for it.",
    "transpose_jacobian": "The baseline the paper compares against (Cheah et al., 2006): "
                          "adaptive transpose-Jacobian feedback −Ĵᵀ K Ĵ s.",
    "estimated_inertia": "Controller I with the constant gain replaced by K = λ_c M̂(q), the "
                         "estimated inertia matrix (eqs. 21-22), so that every direction gets "
                         "the same closed-loop rate.",
    "velocity_controller1": "Kinematic-only scheme for a robot driven through its own "
                            "joint-velocity servo (Remark 3): it commands the reference joint "
                            "velocity of eq. (6) and adapts only the kinematics.",
    "velocity_controller2": "The same for Controller II's reference velocity (eq. a8), on the "
                            "joint-velocity servo (Remark 3).",
}


def law_line(run: RunData) -> str:
    law = run.law
    return f"{law.get('title') or law.get('name', '-')}"


def _trajectory(run: RunData) -> str:
    traj = run.scenario.get("trajectory") or {}
    if traj.get("kind") == "circle":
        c = traj.get("center") or []
        period = 2 * math.pi / traj["omega"] if traj.get("omega") else None
        return (f"a circle of radius {number(traj.get('radius'))} m about "
                f"({', '.join(number(v) for v in c)}) m, once every "
                f"{number(period, 3)} s")
    return f"a {traj.get('kind', 'given')} trajectory"


def _initial_error(run: RunData) -> str:
    from reports import series

    cols = run.indexed("dx")
    first = next(series.iter_parts(run.folder, cols))
    return millimetres(math.sqrt(sum(float(first[c][0]) ** 2 for c in cols)), 3)


def intro(runs: list[RunData]) -> list[str]:
    """Paragraphs that open the suite report."""
    first = runs[0]
    fmu = first.manifest.get("fmu") or {}
    step = first.scenario.get("step")
    text = [
        f"This page compares {len(runs)} co-simulation runs of the adaptive task-space "
        f"controllers of H. Wang, \"Adaptive Control of Robot Manipulators With Uncertain "
        f"Kinematics and Dynamics\" (Sec. V), each against the plant FMU "
        f"{fmu.get('model_name', '-')} ({fmu.get('description') or 'no description'}).",
        f"Each controller makes the tool tip follow {_trajectory(first)}, knowing neither the "
        f"arm's dynamic parameters (masses, inertias) nor its kinematic ones (the tool's length "
        f"and angle): it estimates both while it runs. The first run starts "
        f"{_initial_error(first)} mm off the trajectory. The controller samples the plant "
        f"every h = {number(1e3 * step) if step else '-'} ms and holds its command until the "
        f"next sample.",
    ]
    text.append("The paper's claims are tested first, against the numbers measured here, with "
                "the rules at the bottom of the page. A claim that is not reproduced is a "
                "finding about these equations as simulated, shown with its evidence.")
    return text


def law_notes(runs: list[RunData]) -> list[tuple[str, str]]:
    """(law, what it does) for the paper's laws among ``runs``."""
    names = dict.fromkeys(r.law.get("name") for r in runs)
    return [(name, LAW_NOTES[name]) for name in names if name in LAW_NOTES]


def summary(claims) -> dict[str, str]:
    """A one-line count of the verdicts, for the top of the page."""
    counts: dict[str, int] = {}
    for claim in claims:
        counts[claim.css] = counts.get(claim.css, 0) + 1
    words = {"reproduced": "reproduced", "partly": "partly reproduced",
             "not-reproduced": "not reproduced", "not-assessed": "not assessed"}
    parts = [f"{counts[k]} {w}" for k, w in words.items() if counts.get(k)]
    css = "ok" if counts.get("reproduced", 0) == len(claims) else "warning"
    return {"text": f"Of the paper's {len(claims)} claims tested below: {', '.join(parts)}.",
            "css": css}


def heading(runs: list[RunData], folder_name: str) -> str:
    if any(r.law.get("name") in LAW_NOTES for r in runs):
        return f"Wang's adaptive controllers (Sec. V), co-simulated: {len(runs)} runs"
    return f"Suite {folder_name}: {len(runs)} runs"


def run_note(runs: list[RunData]) -> str:
    windows = {tuple(r.metrics["error_window_s"]) for r in runs
               if r.metrics and r.metrics.get("error_window_s")}
    where = (f"over t in [{next(iter(windows))[0]:g}, {next(iter(windows))[1]:g}] s"
             if len(windows) == 1 else "over each run's error window")
    return (f"Errors (max, RMS) are taken {where}; final is the last recorded row. Torques "
            f"are over the whole run; the velocity-servo laws command joint velocities, so "
            f"they have no torque. Each run's name links to its own report.")
