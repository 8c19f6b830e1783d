"""Where the linear certainty-equivalence picture fails for a run, in plain sentences.

Each check compares one thing the linear model says with what the runs show (or with a
term the model drops) and writes a sentence only when they differ by more than its
threshold, with the numbers. The sentences go into analysis.json's
``linear_picture_fails``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller import linear, robots
from cosim.analysis.prediction import Prediction
from cosim.analysis.ratefit import RateFit
from cosim.scenario import Scenario
from robocosim.runfolder import stopped_at

#: Relative differences that earn a sentence.
RATE_TOLERANCE = 0.10
FLOOR_TOLERANCE = 0.10
DRIFT_TOLERANCE = 0.05
SAMPLING_TOLERANCE = 0.02
NEGLECTED_TOLERANCE = 0.05


@dataclass(frozen=True)
class Facts:
    """What the checks read: the scenario, the prediction, the fit, analysis.json so far,
    the companion's and the run's time series, the true parameters and the servo."""

    scenario: Scenario
    pred: Prediction
    fit: RateFit
    result: dict
    companion: object
    run: object
    a_d: np.ndarray
    a_k: np.ndarray
    servo: linear.Servo | None


def _pct(a: float, b: float) -> str:
    return f"{100.0 * (a / b - 1.0):+.1f} %"


def _mm(v: float) -> str:
    return f"{1e3 * v:.3g} mm"


def sampling(f: Facts) -> list[str]:
    p, h = f.pred, f.scenario.step
    if p.sampled_rate <= 0:
        return [f"The sampled linear loop itself is unstable at h = {h:g} s (largest |z| = "
                f"{abs(p.poles_z[0]):.4f})."]
    if abs(p.sampled_rate / p.continuous_rate - 1.0) <= SAMPLING_TOLERANCE:
        return []
    slow = p.poles_s[0]
    repeated = np.sum(np.abs(p.poles_s - slow) < 1e-6 * max(1.0, abs(slow))) > p.loop.n
    rates = sorted(set(np.round(p.sampled_rates, 2)))
    why = (f": the hold splits the repeated pole at {slow.real:.4g}/s into rates "
           f"{', '.join(f'{r:g}' for r in rates[:2])}/s" if repeated else "")
    shift = float(np.max(np.abs(p.poles_z - p.poles_exp)))
    return [f"Sampled at h = {h:g} s (u held over the step, no extra delay) the loop's "
            f"slowest pole is z = {abs(p.poles_z[0]):.4f}, a rate of {p.sampled_rate:.3g}/s "
            f"against {p.continuous_rate:.3g}/s of the continuous model "
            f"({_pct(p.sampled_rate, p.continuous_rate)}){why}; the sampled poles lie up "
            f"to {shift:.2g} from exp(s h)."]


def rate(f: Facts) -> list[str]:
    p, fit = f.pred, f.fit
    if fit.rate is None:
        return [f"No decay rate could be fitted on the companion run: {fit.reason}."]
    if abs(fit.rate / p.continuous_rate - 1.0) <= RATE_TOLERANCE:
        return []
    sampled = ("the sampled model accounts for it" if abs(fit.rate / p.sampled_rate - 1.0)
               <= RATE_TOLERANCE else f"the sampled model's {p.sampled_rate:.3g}/s does not "
                                      f"account for it either")
    return [f"The exact-parameter companion's error decays at {fit.rate:.3g}/s (fit over "
            f"t = {fit.window[0]:.3g} to {fit.window[1]:.3g} s) against the continuous "
            f"certainty-equivalence rate {p.continuous_rate:.3g}/s "
            f"({_pct(fit.rate, p.continuous_rate)}); {sampled}."]


def floor(f: Facts) -> list[str]:
    measured, p = f.result.get("measured_floor_m"), f.pred
    out = []
    if measured is not None and abs(measured / p.floor_rms - 1.0) > FLOOR_TOLERANCE:
        lo, hi = f.scenario.data["error_window"]
        out.append(f"The companion's RMS error over t = {lo:g} to {hi:g} s is "
                   f"{_mm(measured)} against the sampled model's floor {_mm(p.floor_rms)} "
                   f"({_pct(measured, p.floor_rms)}).")
    if f.servo is not None and p.continuous_floor_rms > 0.1 * p.floor_rms:
        out.append(f"Part of the floor is not sampling: the servo's lag alone leaves "
                   f"{_mm(p.continuous_floor_rms)} (continuous model) of the sampled model's "
                   f"{_mm(p.floor_rms)}.")
    return out


def drift(f: Facts) -> list[str]:
    lo, hi = f.result["frozen_rate_range_per_s"]
    if hi - lo <= DRIFT_TOLERANCE * max(abs(hi), 1e-12):
        return []
    mean = f.result.get("frozen_rate_mean_in_fit_per_s")
    tail = (f"; averaged over the fit window it is {mean:.3g}/s, against "
            f"{f.fit.rate:.3g}/s measured" if mean is not None and f.fit.rate else "")
    return [f"The model is frozen at q0, but its poles drift along the run: the slowest "
            f"rate of the frozen model ranges from {lo:.3g} to {hi:.3g}/s over the "
            f"configurations the companion visits{tail}."]


def gains(f: Facts) -> list[str]:
    sc, law = f.scenario, f.scenario.law.name
    alpha_P, Lam = linear.task_gains(law, sc.params, sc.model, f.a_d, f.a_k, sc.q0)
    out = []
    if law in ("controller2", "velocity_controller2"):
        ev = np.linalg.eigvalsh(alpha_P)
        out.append(f"The kinematic loop's gain alpha J J^T is not alpha I: its eigenvalues "
                   f"at q0 are {ev[0]:.3g} and {ev[-1]:.3g}/s for alpha = "
                   f"{sc.params.alpha:g}, and they move with q.")
    bound = f.result.get("rate_bound")
    if Lam is not None and law != "estimated_inertia":
        ev = np.sort(np.linalg.eigvals(Lam).real)
        need = ("its feedback J^T K J cannot be lambda_c M (the paper's remark)"
                if law == "transpose_jacobian" else "the law would need K = lambda_c M")
        out.append(f"The s loop's task-space gain is not lambda_c I: at q0 its eigenvalues "
                   f"are {ev[0]:.3g} to {ev[-1]:.3g}/s; the V1 bound along the run is "
                   f"{bound['s_rate_per_s']:.3g}/s, so Theorem 3's min(lambda_c, alpha) "
                   f"does not apply ({need}).")
    return out


def _window_rows(df, scenario: Scenario):
    lo, hi = scenario.data["error_window"]
    t = df["t"].to_numpy(float)
    ok = (t >= lo) & (t <= hi) & (df["status"].to_numpy() == 0)
    rows = df[ok]
    return rows.iloc[np.linspace(0, len(rows) - 1, min(200, len(rows))).astype(int)]


def _cols(row, name: str, n: int) -> np.ndarray:
    return np.array([row[f"{name}{i}"] for i in range(1, n + 1)], dtype=float)


def neglected(f: Facts) -> list[str]:
    """Terms the model drops, measured on the companion's steady path."""
    sc, n, m = f.scenario, f.scenario.model.n, f.scenario.model.m
    rows = _window_rows(f.companion, sc)
    if len(rows) == 0:
        return []
    ratios = []
    for _, row in rows.iterrows():
        q, qd = _cols(row, "q", n), _cols(row, "qd", n)
        ref = linear.reference_samples(sc.trajectory, [row["t"] - 1e-4, row["t"] + 1e-4])
        if sc.law.command == "torque":
            jerk = (ref[1, 2 * m:] - ref[0, 2 * m:]) / 2e-4
            own = linear.held_torque_jerk(sc.model, f.a_d, f.a_k, q, qd, _cols(row, "tau", n))
        else:
            jerk = 0.5 * (ref[0, 2 * m:] + ref[1, 2 * m:])
            own = robots.jacobian_dot(sc.model.token, q, qd, f.a_k) @ qd
        scale = np.linalg.norm(jerk[:sc.model.m_pos])     # position rows, in m/s3
        if scale > 0:
            ratios.append(np.linalg.norm(own[:sc.model.m_pos]) / scale)
    if not ratios or max(ratios) <= NEGLECTED_TOLERANCE:
        return []
    top = max(ratios)
    peak = (f" (peak error {_mm(f.result['measured_floor_max_m'])} measured against "
            f"{_mm(f.pred.floor_max)} predicted)")
    if sc.law.command == "torque":
        return [f"Holding the joint torque is not holding the task acceleration: on the "
                f"companion's path the plant's own jerk under the held torque reaches "
                f"{100 * top:.0f} % of the reference's jerk, which the linear model leaves "
                f"out; the error swings around the linear floor{peak}."]
    return [f"The task-space servo model drops J' qd: on the companion's path it reaches "
            f"{100 * top:.0f} % of the reference's acceleration; the error swings around "
            f"the linear floor{peak}."]


def settling(f: Facts) -> list[str]:
    left, lo = f.result.get("transient_at_window_m"), f.scenario.data["error_window"][0]
    if left is None or left <= FLOOR_TOLERANCE * f.pred.floor_rms:
        return []
    return [f"The companion's transient has not died by t = {lo:g} s: about {_mm(left)} of "
            f"it is left at the start of the error window (measured rate "
            f"{f.fit.rate:.3g}/s), so the measured floor is not the sampling floor alone."]


def servo(f: Facts) -> list[str]:
    if f.servo is None:
        return []
    if f.servo.kv is None:
        return ["The FMU declares no servo_kv: the model takes an ideal velocity source."]
    p, alpha = f.pred, f.scenario.params.alpha
    return [f"The velocity servo (kv = {f.servo.kv:g}/s) is part of the loop: the model's "
            f"slowest pole is {p.poles_s[0].real:.4g}/s, not -alpha = {-alpha:g}/s, and "
            f"the fastest {p.poles_s[-1].real:.4g}/s."]


def adaptation(f: Facts) -> list[str]:
    run, comp = f.result["run_metrics"], f.result["companion"]["metrics"]
    out = []
    if comp["status"] != "ok":
        out.append(f"Even with exact parameters and no adaptation the loop ended "
                   f"{comp['status']} at t = {stopped_at(comp)} s ({comp['message']}): "
                   f"the linear model does not describe it.")
    if run["status"] == "failed":
        return out + [f"The run failed ({run['message']}); the envelope covers its rows up to "
                      f"then."]
    if run["status"] != "ok":
        cause = (": its exact-parameter companion stays stable, so the adaptation, not the "
                 "certainty-equivalence loop, drove it" if comp["status"] == "ok" else "")
        return out + [f"The run ended {run['status']} at t = {stopped_at(run)} s "
                      f"({run['message']}), which the linear model (slowest rate "
                      f"{f.pred.sampled_rate:.3g}/s sampled) cannot show{cause}."]
    env = f.result["envelope"]
    dist = np.asarray(env["distance_m"], dtype=float)
    if run.get("rms_err_m") and dist.size and np.isfinite(dist).any():
        k = int(np.nanargmax(dist))
        ratio = run["rms_err_m"] / f.pred.floor_rms
        below = " (less than with exact parameters)" if ratio < 1 else ""
        out.append(f"With adaptation the run's RMS error over the error window is "
                   f"{_mm(run['rms_err_m'])}, {ratio:.3g} times the linear floor{below}; it "
                   f"is farthest from the linear envelope "
                   f"({_mm(dist[k])}) at t = {env['t_s'][k]:.3g} s{_estimates(f, run)}.")
    return out


def _estimates(f: Facts, run: dict) -> str:
    parts = []
    for name, truth, unit in (("ahat_k", f.a_k, " m"), ("ahat_d", f.a_d, "")):
        if run.get(f"final_{name}") is not None:
            gap = float(np.linalg.norm(np.asarray(run[f"final_{name}"], float) - truth))
            parts.append(f"|{name} - a_{name[-1]}| = {gap:.3g}{unit}")
    return f"; at the end {' and '.join(parts)} from the truth" if parts else ""


CHECKS = (sampling, rate, floor, settling, drift, gains, servo, neglected, adaptation)


def sentences(f: Facts) -> list[str]:
    """Every check's sentences, in the order of :data:`CHECKS`."""
    return [s for check in CHECKS for s in check(f)]
