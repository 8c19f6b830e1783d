"""The co-simulation master against an independent loop, across FMI versions and scenarios."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller import laws
from cosim import api, scenario
from fmus.twin import Planar2RTwin
from robocosim.runfolder import RunFolder


def python_loop(sc, duration):
    """The paper's loop written out in plain Python: the Python twin as the plant and the
    law's pure ``step``; the same exchange order as docs/step-contract.md, nothing shared with the master
    but the law itself."""
    twin = Planar2RTwin({**sc.plant["parameters"], "q1_start": sc.q0[0], "q2_start": sc.q0[1],
                         "qd1_start": sc.qd0[0], "qd2_start": sc.qd0[1],
                         "input_mode": 1 if sc.law.command == "velocity" else 0})
    n_ad = sc.model.n_ad if sc.law.adapts_dynamics else 0
    state = laws.Estimates(sc.theta0[:n_ad], sc.theta0[n_ad:])
    h, steps = sc.step, int(round(duration / sc.step))
    rows = []
    for k in range(steps + 1):
        t = sc.start_time + k * h
        y = twin.outputs()
        r = sc.trajectory.sample(t)[0]
        res = laws.step(sc.params, state, y, r, h)
        rows.append(np.concatenate([[t], y, res.command]))
        if k == steps:
            break
        key = "tau" if sc.law.command == "torque" else "qd_cmd"
        twin.set_inputs(**{key: res.command})
        twin.do_step(t, h)
        state = res.state
    return np.array(rows)


@pytest.mark.parametrize("name", ["controller1", "velocity_controller2"])
def test_master_with_fmu_matches_python_twin_loop_to_1e_9(name, tmp_path):
    sc = api.load_scenario(name, {"duration": 2.0, "error_window": [1.0, 2.0]})
    result = api.run(sc, tmp_path / "run")
    assert result.status == "ok"
    df = result.timeseries()
    ref = python_loop(sc, 2.0)
    cmd = ["tau1", "tau2"] if sc.law.command == "torque" else ["qd_cmd1", "qd_cmd2"]
    got = df[["t", "q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2", *cmd]].to_numpy()
    assert got.shape == ref.shape == (401, 11)
    np.testing.assert_allclose(got[:, 1:3], ref[:, 1:3], rtol=0, atol=1e-9)   # joint angles
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9)


def test_fmi2_and_fmi3_plants_give_the_same_run(tmp_path):
    runs = {}
    for version in ("2.0", "3.0"):
        sc = api.load_scenario("transpose_jacobian", {"plant.fmi_version": version,
                                                      "duration": 3.0,
                                                      "error_window": [2.0, 3.0]})
        runs[version] = api.run(sc, tmp_path / version)
    a, b = (runs[v].timeseries() for v in ("2.0", "3.0"))
    np.testing.assert_allclose(a.to_numpy(), b.to_numpy(), rtol=0, atol=1e-12)
    assert RunFolder(runs["3.0"].folder).manifest["fmu"]["fmi_version"] == "3.0"
    assert runs["2.0"].metrics["max_err_m"] == pytest.approx(runs["3.0"].metrics["max_err_m"],
                                                             abs=1e-12)


#: How each bundled scenario ends with the paper's gains: Controller II diverges within 0.1 s
#: at 5 ms (docs/results.md), every other one runs its 10 s.
EXPECTED_STATUS = {"controller1": "ok", "controller2": "diverged", "estimated_inertia": "ok",
                   "transpose_jacobian": "ok", "velocity_controller1": "ok",
                   "velocity_controller2": "ok"}


def test_every_bundled_scenario_has_an_expected_status():
    assert sorted(EXPECTED_STATUS) == scenario.bundled_names()


@pytest.mark.parametrize("name", sorted(EXPECTED_STATUS))
def test_every_bundled_scenario_ends_as_expected(name, tmp_path):
    result = api.run(api.load_scenario(name), tmp_path / name)
    m = result.metrics
    df = result.timeseries()
    assert m["status"] == EXPECTED_STATUS[name], m["message"]
    if m["status"] == "ok":
        assert m["steps"] == 2000 and len(df) == 2001
        assert df["t"].iloc[-1] == pytest.approx(10.0, abs=1e-12)
        assert 0 < m["rms_err_m"] <= m["max_err_m"] < 0.1
        assert (df["status"] == 0).all()
    else:
        assert m["diverged_at_s"] == pytest.approx(df["t"].iloc[-1], abs=1e-12)
        assert 0 < m["diverged_at_s"] < 0.1
        assert df["status"].iloc[-1] != 0 and (df["status"].iloc[:-1] == 0).all()
        assert m["message"]


def test_time_is_an_integer_step_count_not_an_accumulated_sum(tmp_path):
    sc = api.load_scenario("velocity_controller1", {"step": 0.001, "duration": 3.0,
                                                    "error_window": [2.0, 3.0]})
    df = api.run(sc, tmp_path / "run").timeseries()
    k = np.arange(len(df))
    np.testing.assert_array_equal(df["step"].to_numpy(), k)
    np.testing.assert_array_equal(df["t"].to_numpy(), 0.0 + k * 0.001)


def test_a_diverging_run_ends_with_status_time_and_data(tmp_path):
    result = api.run(api.load_scenario("controller2"), tmp_path / "c2")
    m = result.metrics
    assert m["status"] == "diverged"
    assert 0.0 < m["diverged_at_s"] < 10.0
    df = result.timeseries()
    assert len(df) == m["rows"] == round(m["diverged_at_s"] / 0.005) + 1
    assert m["max_err_m"] is None  # the error window was never reached
    assert m["message"] in ("a command beyond limits.max_abs_command", "near-singular J_hat",
                            "a joint speed beyond limits.max_joint_speed_rad_s",
                            "non-finite command or estimate")


def test_divergence_limits_come_from_the_scenario(tmp_path):
    sc = api.load_scenario("controller1", {"limits.max_task_error_m": 0.05})
    m = api.run(sc, tmp_path / "run").metrics
    assert m["status"] == "diverged"
    assert m["message"] == "|x - x_d| beyond limits.max_task_error_m"
    # the initial error is 0.06 m: the very first sample is beyond a 0.05 m limit
    assert m["diverged_at_s"] == 0.0


def test_run_folder_holds_resolved_scenario_manifest_and_metrics(tmp_path):
    result = api.run(api.load_scenario("controller1", {"duration": 1.0,
                                                       "error_window": [0.5, 1.0]}),
                     tmp_path / "run")
    folder = RunFolder(result.folder)
    resolved = scenario.load(result.folder / "scenario.toml")
    assert resolved.data == scenario.load("controller1", {"duration": 1.0,
                                                          "error_window": [0.5, 1.0]}).data
    man = folder.manifest
    assert len(man["fmu"]["sha256"]) == 64 and man["fmu"]["guid"].startswith("{")
    assert man["fmu"]["fmi_version"] == "2.0"
    assert man["packages"]["numpy"] and man["platform"]["python"]
    np.testing.assert_allclose(man["true_parameters"]["a_k"], [2.0, 3.385640646, 0.8],
                               rtol=1e-9)
    df = folder.timeseries()
    assert list(df.columns) == list(man["columns"])
    assert man["columns"]["tau1"] == "N.m" and man["columns"]["x1"] == "m"
    m = folder.metrics
    for key in ("status", "diverged_at_s", "error_window_s", "max_err_m", "rms_err_m",
                "peak_abs_tau_Nm", "min_abs_det_Jhat", "final_ahat_d", "final_ahat_k",
                "steps", "wall_s"):
        assert key in m
    err = np.hypot(df["x1"] - df["x_d1"], df["x2"] - df["x_d2"])
    window = (df["t"] >= 0.5) & (df["t"] <= 1.0)
    assert m["max_err_m"] == pytest.approx(err[window].max(), rel=1e-12)
    assert m["rms_err_m"] == pytest.approx(math.sqrt((err[window] ** 2).mean()), rel=1e-12)
    assert m["peak_abs_tau_Nm"] == pytest.approx(df[["tau1", "tau2"]].abs().max().max())
    assert m["final_ahat_k"] != [4.0, 5.0, 2.0]


def test_recorded_state_is_the_estimate_before_the_update(tmp_path):
    sc = api.load_scenario("controller1", {"duration": 0.01, "error_window": [0.0, 0.01]})
    df = api.run(sc, tmp_path / "run").timeseries()
    np.testing.assert_array_equal(df.loc[0, ["ahat_k1", "ahat_k2", "ahat_k3"]], [4.0, 5.0, 2.0])
    assert (df.loc[1, ["ahat_d1", "ahat_d2"]] != 0).all()


def test_a_runaway_command_is_a_divergence_not_sent_to_the_plant(tmp_path):
    """Controller II with Gamma_d = 20 commands torques that would make the FMU's own state
    non-finite within one step; the limit on |u| catches it first: diverged, not failed."""
    result = api.run(api.load_scenario("controller2", {"law.Gamma_d": 20.0}), tmp_path / "r")
    m = result.metrics
    assert m["status"] == "diverged", m["message"]
    df = result.timeseries()
    last = df.iloc[-1]
    assert m["message"] == "a command beyond limits.max_abs_command"
    assert last["status"] == 6 and max(abs(last["tau1"]), abs(last["tau2"])) > 1e6
    assert max(abs(last["qd1"]), abs(last["qd2"])) < 1000.0   # the speed limit did not act
    assert (df[["tau1", "tau2"]].iloc[:-1].abs() <= 1e6).all().all()
