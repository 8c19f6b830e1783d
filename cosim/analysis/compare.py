"""The linear certainty-equivalence analysis held against a run (``robocosim analyze``).

For a run folder RUN:

1. the law's linear model with the plant's true parameters at q0, sampled in the master's
   exchange order (:mod:`cosim.analysis.prediction`): poles, rates, the floor sampling leaves;
2. the companion run, RUN/companion/: the same scenario with exact estimates and the
   adaptation off (Gamma_d = Gamma_k = 0), through the ordinary master; its decay rate is
   fitted (:mod:`cosim.analysis.ratefit`) and its error over the error window is the measured floor;
3. the linear envelope: the sampled model started from the run's own initial state, at the
   run's sample times, against the run's |dx|;
4. RUN/analysis.json (the contract below) with plain sentences on where the linear picture
   fails (:mod:`cosim.analysis.notes`).

analysis.json: version, scenario, law, step_s, design {alpha, lambda_c, gains...}, poles
{continuous, discrete (the sampled loop), discretised_continuous (exp(s h))} as [re, im],
predicted_rate_per_s (continuous model), sampled_rate_per_s, measured_rate_per_s,
rate_fit_window_s, predicted_floor_m (sampled model, RMS), continuous_floor_m,
measured_floor_m (companion RMS), envelope {t_s, err_m, run_err_m, companion_err_m,
distance_m}, companion {folder (relative to RUN), metrics}, run_metrics, rate_bound (the V1
bounds), frozen_rate_range_per_s (slowest rate of the model frozen at the configurations the
companion visits), frozen_rate_mean_in_fit_per_s (its mean over the fit window),
true_parameters, linear_picture_fails.
"""

from __future__ import annotations

import numpy as np

from controller import linear
from cosim import master
from cosim import scenario as scenarios
from cosim.analysis import notes as linear_notes
from cosim.analysis import prediction, ratefit
from cosim.plant import setup as plant_setup
from cosim.scenario import Scenario
from robocosim import runfolder
from robocosim.errors import ScenarioError

VERSION = 1
FILE = "analysis.json"
COMPANION = "companion"
#: At most this many points in the envelope and in the configurations sampled along a run.
ENVELOPE_POINTS = 1001
CONFIGURATIONS = 41


def load_run_scenario(folder: runfolder.RunFolder, overrides=None) -> Scenario:
    """The run's resolved scenario, its plant and port map located through the manifest."""
    data, fmu = folder.scenario, folder.manifest["fmu"]
    fixed = {}
    plant = data.get("plant", {})
    if fmu is None and (plant.get("fmu", "bundled"), plant.get("ports", "bundled")) != (
            "bundled", "bundled"):
        raise ScenarioError(f"{folder.path}: a served session (robocosim serve) of a scenario "
                            f"with its own plant FMU; its manifest names no FMU to rerun: "
                            f"analyze the scenario file instead")
    if data.get("plant", {}).get("fmu", "bundled") != "bundled":
        fixed["plant.fmu"] = fmu["path"]
    if data.get("plant", {}).get("ports", "bundled") != "bundled":
        fixed["plant.ports"] = fmu["port_map"]
    return scenarios.load(folder.path / "scenario.toml", {**fixed, **(overrides or {})})


def true_parameters(scenario: Scenario, setup: plant_setup.PlantSetup):
    """(a_d, a_k) of the plant; ScenarioError when the FMU does not declare them."""
    truth = setup.true_parameters
    if truth is None:
        raise ScenarioError(
            f"{scenario.source}: plant: {setup.info.name} does not declare the physical "
            f"parameters {sorted(scenario.model.physical_defaults)} of robot "
            f"{scenario.model.name}; the certainty-equivalence analysis needs the true "
            f"a_d and a_k")
    return np.asarray(truth["a_d"], float), np.asarray(truth["a_k"], float)


def servo_of(scenario: Scenario, setup: plant_setup.PlantSetup) -> linear.Servo | None:
    """The plant's joint-velocity servo for velocity laws (None for torque laws); an FMU
    without ``servo_kv`` is taken as an ideal velocity source."""
    if scenario.law.command != "velocity":
        return None

    def value(name):
        if name in setup.parameters:
            return float(setup.parameters[name])
        var = setup.info.variables.get(name)
        return None if var is None or var.start is None else float(var.start)

    return linear.Servo(value("servo_kv"), value("servo_ki") or 0.0)


def companion_overrides(scenario: Scenario, a_d, a_k) -> dict:
    """Exact estimates and no adaptation, for the scenario's law."""
    out = {"law.Gamma_k": 0.0, "initial.ahat_k": [float(v) for v in a_k]}
    if scenario.law.adapts_dynamics:
        out.update({"law.Gamma_d": 0.0, "initial.ahat_d": [float(v) for v in a_d]})
    return out


def run_companion(folder: runfolder.RunFolder, a_d, a_k, *, progress=False):
    """Run the exact-parameter, adaptation-off companion into RUN/companion/."""
    base = load_run_scenario(folder)
    companion = load_run_scenario(folder, companion_overrides(base, a_d, a_k))
    return master.run(companion, folder.path / COMPANION, progress=progress)


def _errors(df, m: int):
    """Times (s) and dx rows (m, rad) of the rows a law computed (status 0, finite)."""
    dx = df[[f"dx{i}" for i in range(1, m + 1)]].to_numpy(float)
    ok = (df["status"].to_numpy() == 0) & np.all(np.isfinite(dx), axis=1)
    return df["t"].to_numpy(float)[ok], dx[ok]


def measure_rate(pred: prediction.Prediction, scenario: Scenario, df):
    """Fit the companion's decay rate, from when the linear model's slowest modes carry
    its transient (the model started from the companion's initial error).

    Returns
    -------
    fit : RateFit
    left : float or None
        The transient (m) still left at the start of the error window, extrapolated from
        the end of the fit window at the fitted rate.
    """
    m = scenario.model.m
    t, dx = _errors(df, m)
    if t.size < ratefit.MIN_POINTS:
        return ratefit.RateFit(None, None, int(t.size), "the companion has too few rows"), None
    zeta0 = pred.loop.state(*_error_state(df, m))
    sampled = pred.sampled
    start = ratefit.modal_start(sampled.A, sampled.C, zeta0, scenario.step, t[0],
                                t[-1] - t[0])
    tr = ratefit.transient(t, dx, scenario.trajectory)
    fit = ratefit.fit_rate(tr, start)
    if fit.rate is None:
        return fit, None
    end = int(np.searchsorted(tr.t, fit.window[1]))
    lag = scenario.data["error_window"][0] - fit.window[1]
    return fit, float(np.linalg.norm(tr.d[end]) * np.exp(-fit.rate * lag))


def envelope(pred: prediction.Prediction, scenario: Scenario, df, companion_df) -> dict:
    """The sampled model from the run's initial state, at the run's times, against it."""
    m = scenario.model.m
    dx0, dxd0 = _error_state(df, m)
    r0 = pred.r[0]
    rows = min(len(df), pred.r.shape[0])
    lin = linear.tracking_error(pred.sampled, pred.r[:rows],
                                pred.loop.state(r0[:m] + dx0, r0[m:2 * m] + dxd0))
    run_dx = df[[f"dx{i}" for i in range(1, m + 1)]].to_numpy(float)[:rows]
    comp = np.full((rows, m), np.nan)
    if companion_df is not None:
        got = companion_df[[f"dx{i}" for i in range(1, m + 1)]].to_numpy(float)[:rows]
        comp[:got.shape[0]] = got
    pick = np.arange(0, rows, max(1, int(np.ceil(rows / ENVELOPE_POINTS))))
    mp = scenario.model.m_pos     # positions only (m), as the run's metrics

    def norm(rows):
        return np.linalg.norm(rows[pick][:, :mp], axis=1)

    return {"t_s": pred.t[pick], "err_m": norm(lin), "run_err_m": norm(run_dx),
            "companion_err_m": norm(comp), "distance_m": norm(run_dx - lin)}


def _error_state(df, m: int):
    """The first row's task error and its rate (dx, dx'): the linear model's coordinates
    of the run's start, relative to the reference (an orientation's are the rotation vector
    of R R_d^T and omega - omega_d, as the laws compute them)."""
    return (df[[f"dx{i}" for i in range(1, m + 1)]].to_numpy(float)[0],
            df[[f"dxd{i}" for i in range(1, m + 1)]].to_numpy(float)[0])


def _configurations(df, n: int, window=None) -> np.ndarray:
    """Up to CONFIGURATIONS joint configurations of ``df``, evenly spread (within
    ``window`` (s) if given)."""
    q = df[[f"q{i}" for i in range(1, n + 1)]].to_numpy(float)
    keep = np.all(np.isfinite(q), axis=1)
    if window is not None:
        t = df["t"].to_numpy(float)
        keep &= (t >= window[0]) & (t <= window[1])
    q = q[keep]
    return q[np.linspace(0, len(q) - 1, min(CONFIGURATIONS, len(q))).astype(int)]


def _poles(values) -> list[list[float]]:
    return [[float(p.real), float(p.imag)] for p in values]


def _design(scenario: Scenario, servo) -> dict:
    gains = {k: v for k, v in scenario.data["law"].items() if k != "name"}
    out = {"alpha": float(scenario.params.alpha),
           "lambda_c": getattr(scenario.params, "lambda_c", None), **gains}
    if servo is not None:
        out.update({"servo_kv": servo.kv, "servo_ki": servo.ki})
    return out


def analyze(run_dir, *, progress: bool = False) -> dict:
    """Analyse the run folder ``run_dir``; write and return its analysis.json."""
    folder = runfolder.RunFolder(run_dir)
    scenario = load_run_scenario(folder)
    setup = plant_setup.prepare(scenario)
    a_d, a_k = true_parameters(scenario, setup)
    servo = servo_of(scenario, setup)
    pred = prediction.predict(scenario, a_d, a_k, servo)
    comp = run_companion(folder, a_d, a_k, progress=progress)
    comp_df = comp.timeseries()
    df = folder.timeseries()
    qs = _configurations(comp_df, scenario.model.n)
    fit, left = measure_rate(pred, scenario, comp_df)
    frozen = prediction.frozen_rates(scenario, a_d, a_k, servo, qs)
    in_fit = (prediction.frozen_rates(scenario, a_d, a_k, servo,
                                      _configurations(comp_df, scenario.model.n, fit.window))
              if fit.window else None)
    result = {
        "version": VERSION, "scenario": scenario.name, "law": scenario.law.name,
        "step_s": scenario.step, "design": _design(scenario, servo),
        "poles": {"continuous": _poles(pred.poles_s), "discrete": _poles(pred.poles_z),
                  "discretised_continuous": _poles(pred.poles_exp)},
        "model_configuration_rad": scenario.q0.tolist(),
        "predicted_rate_per_s": pred.continuous_rate,
        "sampled_rate_per_s": pred.sampled_rate,
        "measured_rate_per_s": fit.rate,
        "rate_fit_window_s": list(fit.window) if fit.window else None,
        "predicted_floor_m": pred.floor_rms, "predicted_floor_max_m": pred.floor_max,
        "continuous_floor_m": pred.continuous_floor_rms,
        "measured_floor_m": comp.metrics.get("rms_err_m"),
        "measured_floor_max_m": comp.metrics.get("max_err_m"),
        "transient_at_window_m": left,
        "error_window_s": scenario.data["error_window"],
        "envelope": envelope(pred, scenario, df, comp_df),
        "companion": {"folder": COMPANION, "metrics": comp.metrics},
        "run_metrics": folder.metrics,
        "rate_bound": prediction.rate_bound(scenario, a_d, a_k, qs),
        "frozen_rate_range_per_s": [float(frozen.min()), float(frozen.max())],
        "frozen_rate_mean_in_fit_per_s": float(in_fit.mean()) if in_fit is not None else None,
        "true_parameters": {"a_d": a_d, "a_k": a_k},
    }
    notes = linear_notes.Facts(scenario, pred, fit, result, comp_df, df, a_d, a_k, servo)
    result["linear_picture_fails"] = linear_notes.sentences(notes)
    runfolder.write_json(folder.path / FILE, result)
    return result
