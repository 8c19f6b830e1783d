"""The default task-error limit is relative to the task: 5 times the larger of the initial
error |x(t0) - x_d(t0)| and the trajectory's extent (0.1 m at least), so that a run whose
error grows to metres ends as diverged instead of ok."""

from __future__ import annotations

import math

import pytest

from cosim import api

PAPER = ("controller1", "controller2", "transpose_jacobian", "estimated_inertia",
         "velocity_controller1", "velocity_controller2")


def test_a_servo_slower_than_the_task_diverges_instead_of_ending_ok_metres_away(tmp_path):
    # servo_kv = 200/60: a bandwidth of 200 per minute given as per second (3.33 1/s)
    sc = api.load_scenario("velocity_controller1", {"plant.parameters.servo_kv": 200 / 60})
    m = api.run(sc, tmp_path / "run", report=False).metrics
    assert m["status"] == "diverged"
    assert m["message"] == ("|x - x_d| beyond limits.max_task_error_m = 3 m (5 x the "
                            "trajectory's extent, 0.6 m)")
    assert m["max_task_error_m"] == pytest.approx(3.0)
    assert 0.0 < m["stopped_at_s"] < 10.0


def test_an_explicit_limit_is_kept(tmp_path):
    sc = api.load_scenario("velocity_controller1", {"plant.parameters.servo_kv": 200 / 60,
                                                    "limits.max_task_error_m": 10.0})
    result = api.run(sc, tmp_path / "run", report=False)
    m, df = result.metrics, result.timeseries()
    assert m["status"] == "ok" and m["max_task_error_m"] == 10.0
    assert max(map(math.hypot, df["x1"] - df["x_d1"], df["x2"] - df["x_d2"])) > 3.0


def test_the_initial_error_sets_the_limit_when_it_is_the_larger(tmp_path):
    # a point-to-point move of 2 cm, started about 20 cm off: 5 x the initial error
    sc = api.load_scenario("controller1", {
        "duration": 0.05, "error_window": [0.0, 0.05],
        "trajectory": {"kind": "point_to_point", "start": [1.8354, 3.9950],
                       "goal": [1.8554, 3.9950], "duration": 1.0}})
    result = api.run(sc, tmp_path / "run", report=False)
    first = result.timeseries().iloc[0]
    e0 = math.hypot(first["x1"] - first["x_d1"], first["x2"] - first["x_d2"])
    assert 0.19 < e0 < 0.21
    assert result.metrics["max_task_error_m"] == pytest.approx(5 * e0, rel=1e-12)


@pytest.mark.parametrize("name", PAPER)
def test_the_paper_scenarios_get_3_m(name, tmp_path):
    sc = api.load_scenario(name, {"duration": 0.05, "error_window": [0.0, 0.05]})
    m = api.run(sc, tmp_path / "run", report=False).metrics
    assert m["max_task_error_m"] == pytest.approx(3.0)
