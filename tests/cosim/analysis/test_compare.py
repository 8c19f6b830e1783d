"""The linear analysis held against co-simulation runs of the bundled plant."""

from __future__ import annotations

import dataclasses
import json

import control
import numpy as np
import pytest

from controller import linear
from cosim import analysis, api
from cosim.analysis import prediction
from cosim.cli import main
from cosim.plant import setup as plant_setup
from robocosim import runfolder
from robocosim.errors import ScenarioError


@pytest.fixture(scope="module")
def paper_ei(tmp_path_factory):
    """The paper's estimated-inertia run (lambda_c = alpha = 10), analysed."""
    folder = tmp_path_factory.mktemp("analysis") / "estimated_inertia"
    api.run(api.load_scenario("estimated_inertia"), folder)
    return folder, analysis.analyze(folder)


@pytest.fixture(scope="module")
def distinct_ei(tmp_path_factory):
    """The estimated-inertia run with distinct poles, lambda_c = 20, alpha = 10."""
    folder = tmp_path_factory.mktemp("analysis") / "ei_distinct"
    api.run(api.load_scenario("estimated_inertia", {"law.lambda_c": 20.0}), folder)
    return folder, analysis.analyze(folder)


def test_exact_parameter_estimated_inertia_run_decays_at_min_alpha_lambda_c(distinct_ei):
    _, a = distinct_ei
    assert a["measured_rate_per_s"] == pytest.approx(min(10.0, 20.0), rel=0.10)


def test_paper_estimated_inertia_run_decays_at_the_sampled_loops_rate_not_theorem3(paper_ei):
    """With lambda_c = alpha the hold splits the double pole: the 5 ms loop decays at
    about 8.7/s. The measured rate follows the sampled model, and misses Theorem 3's 10/s
    by more than 10 % (a disagreement the analysis reports)."""
    _, a = paper_ei
    assert a["measured_rate_per_s"] == pytest.approx(a["sampled_rate_per_s"], rel=0.02)
    assert a["predicted_rate_per_s"] == pytest.approx(10.0)
    assert a["measured_rate_per_s"] < 0.9 * a["predicted_rate_per_s"]
    assert any("splits the repeated pole" in s for s in a["linear_picture_fails"])


def _lag_ratios(folder, a):
    """RMS and peak of |plant's own jerk under the held torque| / |reference jerk| over
    the companion's error window."""
    sc = analysis.load_run_scenario(runfolder.RunFolder(folder))
    df = runfolder.RunFolder(folder / "companion").timeseries()
    lo, hi = a["error_window_s"]
    rows = df[(df.t >= lo) & (df.t <= hi)].iloc[::4]
    a_d, a_k = (np.asarray(a["true_parameters"][k]) for k in ("a_d", "a_k"))
    own, ref = [], []
    for _, row in rows.iterrows():
        q, qd, tau = (np.array([row[f"{s}1"], row[f"{s}2"]]) for s in ("q", "qd", "tau"))
        own.append(np.linalg.norm(linear.held_torque_jerk(sc.model, a_d, a_k, q, qd, tau)))
        r = sc.trajectory.sample([row.t - 1e-4, row.t + 1e-4])
        ref.append(np.linalg.norm((r[1, 4:] - r[0, 4:]) / 2e-4))
    own, ref = np.array(own), np.array(ref)
    return np.sqrt(np.mean(own**2) / np.mean(ref**2)), float(np.max(own / ref)), sc


def test_predicted_and_measured_floors_agree_within_the_held_torque_bound(paper_ei):
    """Tolerance: the linear model holds the task acceleration over a step, the plant holds
    the torque; the difference acts like the reference's jerk (the source of the floor)
    scaled by |own jerk| / |reference jerk|. The loop from an acceleration disturbance to
    the error is low-pass (checked below), so the error's deviation from the linear floor
    is at most that ratio of the floor: RMS ratio for the RMS, peak ratio for the peak."""
    folder, a = paper_ei
    rms_ratio, peak_ratio, sc = _lag_ratios(folder, a)
    assert 0.0 < rms_ratio < peak_ratio < 0.5
    loop = linear.frozen_loop("estimated_inertia", sc.params, sc.model,
                              a["true_parameters"]["a_d"], a["true_parameters"]["a_k"], sc.q0)
    Pd = control.c2d(loop.plant, sc.step, method="zoh")
    disturbance = control.ss(Pd.A - Pd.B @ loop.F, Pd.B, Pd.C, 0, sc.step)
    gains = [np.linalg.norm(disturbance(np.exp(1j * k * np.pi * sc.step)), 2)
             for k in range(1, 6)]
    assert np.all(np.diff(gains) < 0)
    floor = a["predicted_floor_m"]
    assert a["measured_floor_m"] == pytest.approx(floor, rel=rms_ratio)
    assert abs(a["measured_floor_max_m"] - a["predicted_floor_max_m"]) <= peak_ratio * floor


def test_analysis_json_follows_the_contract(paper_ei):
    folder, a = paper_ei
    on_disk = json.loads((folder / "analysis.json").read_text())
    assert on_disk["version"] == 1 and on_disk["scenario"] == "estimated_inertia"
    assert on_disk["law"] == "estimated_inertia" and on_disk["step_s"] == 0.005
    assert on_disk["design"]["alpha"] == 10.0 and on_disk["design"]["lambda_c"] == 10.0
    for plane in ("continuous", "discrete", "discretised_continuous"):
        assert len(on_disk["poles"][plane]) == 4
        assert all(len(p) == 2 for p in on_disk["poles"][plane])
    env = on_disk["envelope"]
    assert len(env["t_s"]) == len(env["err_m"]) == len(env["run_err_m"]) <= 1001
    assert env["t_s"][0] == 0.0 and env["t_s"][-1] <= 10.0
    assert isinstance(on_disk["linear_picture_fails"], list)
    assert on_disk["companion"]["folder"] == "companion"
    assert on_disk["measured_floor_m"] == on_disk["companion"]["metrics"]["rms_err_m"]


def test_companion_runs_with_exact_estimates_and_no_adaptation(paper_ei):
    folder, a = paper_ei
    comp = runfolder.RunFolder(folder / "companion")
    law, initial = comp.scenario["law"], comp.scenario["initial"]
    assert law["Gamma_d"] == 0.0 and law["Gamma_k"] == 0.0
    assert initial["ahat_d"] == pytest.approx(a["true_parameters"]["a_d"])
    assert initial["ahat_k"] == pytest.approx(a["true_parameters"]["a_k"])
    df = comp.timeseries()
    assert np.allclose(df[["ahat_d1", "ahat_k1"]].to_numpy(), df[["ahat_d1", "ahat_k1"]].iloc[0])


def test_linear_envelope_starts_at_the_runs_error_and_tracks_the_companion(paper_ei):
    _, a = paper_ei
    env = a["envelope"]
    lin, comp, run = (np.asarray(env[k]) for k in ("err_m", "companion_err_m", "run_err_m"))
    assert lin[0] == pytest.approx(run[0], rel=1e-12)
    assert np.max(np.abs(comp - lin)) < 0.02 * lin[0]
    # with adaptation on, the run leaves the linear envelope by far more
    assert np.max(env["distance_m"]) > 10 * np.max(np.abs(comp - lin))


def test_analysis_needs_the_plants_true_parameters():
    sc = api.load_scenario("estimated_inertia")
    setup = dataclasses.replace(plant_setup.prepare(sc), true_parameters=None)
    with pytest.raises(ScenarioError, match="does not declare the physical parameters"):
        analysis.true_parameters(sc, setup)


def test_servo_is_read_from_the_scenario_for_velocity_laws_only():
    sc = api.load_scenario("velocity_controller1", {"plant.parameters.servo_kv": 150.0})
    assert analysis.servo_of(sc, plant_setup.prepare(sc)) == linear.Servo(150.0, 0.0)
    torque = api.load_scenario("controller1")
    assert analysis.servo_of(torque, plant_setup.prepare(torque)) is None


def test_rate_bound_of_controller1_is_lambda_min_k_over_lambda_max_m():
    sc = api.load_scenario("controller1")
    a_d, a_k = sc.model.true_parameters()
    qs = np.array([[0.3, 0.0], [0.3, 1.0], [0.3, 2.0]])
    from controller import robots

    top = max(np.linalg.eigvalsh(robots.inertia(sc.model.token, q, a_d))[-1] for q in qs)
    bound = prediction.rate_bound(sc, a_d, a_k, qs)
    assert bound["s_rate_per_s"] == pytest.approx(30.0 / top)
    assert bound["outer_rate_per_s"] == 10.0 and bound["rate_per_s"] == bound["s_rate_per_s"]


def test_design_cli_prints_the_papers_gains_for_a_rate(capsys):
    assert main(["design", "--rate", "10"]) == 0
    out = capsys.readouterr().out
    assert "alpha = 10 1/s, lambda_c = 10 1/s" in out
    assert "k_p = alpha lambda_c = 100 1/s2" in out
    assert "rates 8.727, 12.07 1/s" in out


def test_design_cli_takes_poles_with_a_leading_minus(capsys):
    assert main(["design", "--poles", "-10", "-20"]) == 0
    assert "alpha = 10 1/s, lambda_c = 20 1/s" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["design", "--poles", "-10"], "error: --poles: expected two numbers"),
    (["design", "--poles=-1+2j,-1-2j"], "error: --poles: expected two numbers like"),
    (["design", "--rate", "-3"], "error: --rate: expected a positive rate"),
    (["design", "--poles=-1,-2", "--separation", "2"], "--separation applies to --rate"),
    (["design", "--rate", "10", "--sampled"], "give complex poles"),
])
def test_design_cli_rejects_bad_input_with_one_error_line(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_design_cli_refuses_rate_and_poles_together(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["design", "--rate", "10", "--poles=-1,-2"])
    assert exc.value.code == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_analyze_cli_runs_a_scenario_then_analyses_it(tmp_path, capsys):
    out = tmp_path / "ei"
    argv = ["analyze", "estimated_inertia", "--out", str(out), "--quiet",
            "--set", "duration=6.0", "--set", "error_window=[4.0, 6.0]"]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "decay rate of |dx| [1/s]: continuous model 10, sampled model 8.727" in text
    assert (out / "analysis.json").is_file() and (out / "companion" / "manifest.json").is_file()
    assert f"report: {out / 'report.html'}" in text and (out / "report.html").is_file()
    written = json.loads((out / "analysis.json").read_text())
    assert written["error_window_s"] == [4.0, 6.0]


def test_analyze_cli_refuses_set_on_a_run_folder(paper_ei, capsys):
    folder, _ = paper_ei
    assert main(["analyze", str(folder), "--set", "law.alpha=3"]) == 2
    assert "--set and --out apply to a scenario argument only" in capsys.readouterr().err
