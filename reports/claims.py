"""The paper's Sec. V claims, tested against the measured runs with rules fixed in advance.

The rules (:data:`RULES`) were written down before the verdicts were computed and are
printed in the report. A run that diverged makes a claim about it "not reproduced"; a
claim whose run is absent, failed (FMU error) or unfinished is "not assessed".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from reports.measures import SETTLE_FRACTION, ErrorMeasures
from reports.page import millimetres, number

REPRODUCED, PARTLY, NOT_REPRODUCED, NOT_ASSESSED = (
    "reproduced", "partly reproduced", "not reproduced", "not assessed")
#: "about X" holds for X / ABOUT_FACTOR <= measured <= ABOUT_FACTOR * X. With 1.5 the
#: paper's two levels (1.5 mm and 6 mm) cannot both match one number.
ABOUT_FACTOR = 1.5
#: "comparable to Y" holds for Y / COMPARABLE_FACTOR <= measured <= COMPARABLE_FACTOR * Y.
COMPARABLE_FACTOR = 2.0
C1, C2, TJ, EI = "controller1", "controller2", "transpose_jacobian", "estimated_inertia"
CLAIMED_M = {C1: 1.5e-3, TJ: 6e-3}

RULES = (
    f"'About X' means within a factor {ABOUT_FACTOR:g} of X: from X/{ABOUT_FACTOR:g} to "
    f"{ABOUT_FACTOR:g}·X (so 1.5 mm means {1.5 / ABOUT_FACTOR:.3g}-{1.5 * ABOUT_FACTOR:.3g} mm "
    f"and 6 mm means {6 / ABOUT_FACTOR:.3g}-{6 * ABOUT_FACTOR:.3g} mm).",
    "'Tracking error after t = 6 s' is the largest |x − x_d| over the run's error window "
    "(6-10 s in the paper's scenarios), taken from metrics.json.",
    f"'Comparable to the baseline' means the two largest errors over the window are within a "
    f"factor {COMPARABLE_FACTOR:g} of each other.",
    f"'Converges faster': the convergence time, the first time after which |x − x_d| stays "
    f"below {SETTLE_FRACTION:g} × its initial value until the end of the run, is shorter. A "
    f"run that is still above that level at its end never converged.",
    "'More uniform': the axis imbalance, the larger over the smaller of max |Δx1| and "
    "max |Δx2| over the error window, is closer to 1 (1 = the same error along both task "
    "axes). Estimated-inertia feedback K = λ_c M̂(q) is meant to give every direction the same "
    "closed-loop rate; constant K does not.",
    "'Uses the torques more adequately': both the peak |τ_i| and the RMS torque over the "
    "whole run are lower. One of the two lower makes the claim partly reproduced.",
    "A run that diverged makes a claim about it not reproduced, with the time it diverged; "
    "a claim whose run is missing, failed (FMU error) or unfinished is not assessed.",
)


@dataclass
class Claim:
    """One claim with what was measured and the verdict."""

    text: str
    measure: str
    measured: str
    verdict: str
    why: str
    kind: str = ""                 # level, accuracy, inertia or torque
    laws: tuple[str, ...] = ()     # the laws whose runs it compares (subject first)

    @property
    def css(self) -> str:
        for verdict, css in ((PARTLY, "partly"), (NOT_REPRODUCED, "not-reproduced"),
                             (REPRODUCED, "reproduced")):
            if self.verdict.startswith(verdict):
                return css
        return "not-assessed"


#: A suite run as the claims see it: name and metrics (None when unfinished).
Runs = dict[str, tuple[str, dict | None]]


def _blocked(runs: Runs, law: str, subject: bool) -> tuple[str, str] | None:
    """(verdict, why) when the run of ``law`` cannot support its claim, else None."""
    if law not in runs:
        return NOT_ASSESSED, f"The suite has no {law} run."
    name, m = runs[law]
    status = (m or {}).get("status", "incomplete")
    if status == "ok":
        return None
    if status == "diverged":
        at = f"diverged at t = {m['diverged_at_s']:.4g} s"
        if subject:
            return f"{NOT_REPRODUCED} ({at})", f"{name} {at} ({m.get('message')})."
        return NOT_ASSESSED, f"The reference run {name} {at}."
    return NOT_ASSESSED, f"The run {name} is {status}: {(m or {}).get('message') or '-'}."


def _window(m: dict) -> str:
    w = m.get("error_window_s") or ("?", "?")
    return f"[{w[0]:g}, {w[1]:g}] s"


def level_claim(runs: Runs, law: str, text: str) -> Claim:
    measure = "max |x − x_d| over the error window"
    claimed = CLAIMED_M[law]
    blocked = _blocked(runs, law, subject=True)
    if blocked:
        return Claim(text, measure, "-", *blocked)
    name, m = runs[law]
    value = m["max_err_m"]
    lo, hi = claimed / ABOUT_FACTOR, claimed * ABOUT_FACTOR
    ok = lo <= value <= hi
    return Claim(text, measure, f"{millimetres(value)} mm over {_window(m)} (RMS "
                                f"{millimetres(m.get('rms_err_m'))} mm)",
                 REPRODUCED if ok else NOT_REPRODUCED,
                 f"{millimetres(value)} mm is {number(value / claimed, 3)} × the claimed "
                 f"{millimetres(claimed)} mm; 'about' allows {millimetres(lo, 3)}-"
                 f"{millimetres(hi, 3)} mm.")


def accuracy_claim(runs: Runs, subject: str, reference: str, text: str, comparable: bool
                   ) -> Claim:
    measure = "max |x − x_d| over the error window, both runs"
    blocked = _blocked(runs, subject, True) or _blocked(runs, reference, False)
    if blocked:
        return Claim(text, measure, "-", *blocked)
    (sn, sm), (rn, rm) = runs[subject], runs[reference]
    ratio = sm["max_err_m"] / rm["max_err_m"]
    measured = (f"{sn}: {millimetres(sm['max_err_m'])} mm; {rn}: "
                f"{millimetres(rm['max_err_m'])} mm (ratio {number(ratio, 3)})")
    if comparable:
        ok = 1 / COMPARABLE_FACTOR <= ratio <= COMPARABLE_FACTOR
        why = f"comparable means a ratio within 1/{COMPARABLE_FACTOR:g} to {COMPARABLE_FACTOR:g}."
    else:
        ok = ratio < 1
        why = f"{sn} is {'more' if ok else 'less'} accurate than {rn} over the window."
    return Claim(text, measure, measured, REPRODUCED if ok else NOT_REPRODUCED,
                 f"Ratio {number(ratio, 3)}: {why}")


def _both(parts: list[bool]) -> str:
    return REPRODUCED if all(parts) else PARTLY if any(parts) else NOT_REPRODUCED


def _seconds(value: float | None) -> str:
    return "never (still above the level at the end)" if value is None else f"{value:.3g} s"


def inertia_claim(runs: Runs, measures: Callable[[str], ErrorMeasures], text: str) -> Claim:
    measure = (f"convergence time to {SETTLE_FRACTION:g} × |Δx(0)|, and axis imbalance over "
               f"the error window")
    blocked = _blocked(runs, EI, True) or _blocked(runs, C1, False)
    if blocked:
        return Claim(text, measure, "-", *blocked)
    e, c = measures(EI), measures(C1)
    inf = float("inf")
    faster = (e.convergence_s if e.convergence_s is not None else inf) < \
             (c.convergence_s if c.convergence_s is not None else inf)
    uniform = e.imbalance is not None and c.imbalance is not None and e.imbalance < c.imbalance
    measured = (f"convergence: {EI} {_seconds(e.convergence_s)}, {C1} "
                f"{_seconds(c.convergence_s)}; imbalance: {EI} {number(e.imbalance, 3)}, "
                f"{C1} {number(c.imbalance, 3)}")
    why = (f"{'Faster' if faster else 'Not faster'} and "
           f"{'more uniform' if uniform else 'not more uniform'} than {C1}.")
    return Claim(text, measure, measured, _both([faster, uniform]), why)


def torque_claim(runs: Runs, text: str) -> Claim:
    measure = "peak |τ_i| and RMS τ over the whole run, both runs"
    blocked = _blocked(runs, C1, True) or _blocked(runs, TJ, False)
    if blocked:
        return Claim(text, measure, "-", *blocked)
    (cn, cm), (tn, tm) = runs[C1], runs[TJ]
    peak = cm["peak_abs_tau_Nm"] < tm["peak_abs_tau_Nm"]
    rms = cm["rms_tau_Nm"] < tm["rms_tau_Nm"]
    measured = (f"peak: {cn} {number(cm['peak_abs_tau_Nm'])} N·m, {tn} "
                f"{number(tm['peak_abs_tau_Nm'])} N·m; RMS: {cn} {number(cm['rms_tau_Nm'])} "
                f"N·m, {tn} {number(tm['rms_tau_Nm'])} N·m")
    why = (f"Peak {'lower' if peak else 'not lower'}, RMS {'lower' if rms else 'not lower'} "
           f"than the baseline's.")
    return Claim(text, measure, measured, _both([peak, rms]), why)


def _tag(claim: Claim, kind: str, *laws: str) -> Claim:
    claim.kind, claim.laws = kind, laws
    return claim


def assess(runs: Runs, measures: Callable[[str], ErrorMeasures]) -> list[Claim]:
    """Every claim, in the paper's order; ``runs`` maps law name -> (run name, metrics)."""
    return [
        _tag(level_claim(runs, C1, "Controller I: tracking error about 1.5 mm after t = 6 s "
                                   "(Fig. 1)."), "level", C1),
        _tag(level_claim(runs, TJ, "Adaptive transpose-Jacobian baseline: about 6 mm after "
                                   "t = 6 s (Fig. 5)."), "level", TJ),
        _tag(accuracy_claim(runs, C1, TJ, "Controller I tracks better than the baseline after "
                                          "t = 6 s.", comparable=False), "accuracy", C1, TJ),
        _tag(accuracy_claim(runs, C2, TJ, "Controller II (α = 1.5): accuracy after t = 6 s "
                                          "comparable to the baseline's (Figs. 3, 5).",
                            comparable=True), "accuracy", C2, TJ),
        _tag(inertia_claim(runs, measures, "Estimated-inertia feedback: the errors converge "
                                           "faster and more uniformly than under Controller I "
                                           "(Figs. 7, 1)."), "inertia", EI, C1),
        _tag(torque_claim(runs, "Controller I uses the joint torques more adequately than the "
                                "baseline (Figs. 2, 6)."), "torque", C1, TJ),
    ]
