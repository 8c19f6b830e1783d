"""The controller as a step function: ``u = ctrl.step(t, y)`` gives robocosim run's commands
to the bit for the same y, holds the law's state, resets, stops where the run diverges, and
refuses a bad argument with a clear error."""

from __future__ import annotations

import numpy as np
import pytest

from cosim import api
from cosim.service.controller import Controller, sizes
from robocosim.errors import ControllerError, ControllerStopped
from tests.cosim.service.conftest import Y


def replay(ctrl, df):
    """The commands and record rows of ``ctrl`` stepped through the run's t and y."""
    commands, rows = [], []
    for t, y in zip(df["t"].to_numpy(), df[Y].to_numpy()):
        commands.append(ctrl.step(t, y))
        rows.append(ctrl.record.copy())
    return np.array(commands), np.array(rows)


@pytest.mark.parametrize("name, command", [("controller1", ["tau1", "tau2"]),
                                           ("velocity_controller1", ["qd_cmd1", "qd_cmd2"])])
def test_the_step_function_gives_the_runs_commands_and_rows_to_the_bit(name, command,
                                                                       reference_runs):
    df = reference_runs(name).timeseries()
    ctrl = api.controller(api.load_scenario(name))
    commands, rows = replay(ctrl, df)
    np.testing.assert_array_equal(commands, df[command].to_numpy())
    np.testing.assert_array_equal(rows, df.to_numpy())
    assert ctrl.steps == len(df)
    assert ctrl.task_limit[0] == reference_runs(name).metrics["max_task_error_m"]


def test_the_task_error_limit_is_taken_from_the_x_of_the_first_y(reference_runs):
    df = reference_runs("controller1").timeseries()
    ctrl = Controller(api.load_scenario("controller1"))
    y = df[Y].to_numpy()[0].copy()
    y[4:6] += (2.0, 0.0)                  # 2 m off: the default limit is 5 x that error
    ctrl.step(0.0, y)
    error = np.linalg.norm(y[4:6] - ctrl.reference(0.0)[:2])
    assert error > 1.9
    assert ctrl.task_limit == (5 * error, f"5 x the initial error, {error:.3g} m")


def test_reset_starts_the_same_sequence_again(reference_runs):
    df = reference_runs("controller1").timeseries().iloc[:300]
    ctrl = Controller(api.load_scenario("controller1"))
    first, _ = replay(ctrl, df)
    theta = ctrl.theta.copy()
    ctrl.reset()
    np.testing.assert_array_equal(ctrl.theta, api.load_scenario("controller1").theta0)
    again, _ = replay(ctrl, df)
    np.testing.assert_array_equal(first, again)
    np.testing.assert_array_equal(ctrl.theta, theta)


def test_the_law_state_advances_with_each_step(reference_runs):
    df = reference_runs("controller1").timeseries()
    ctrl = Controller(api.load_scenario("controller1"))
    replay(ctrl, df.iloc[:2])
    np.testing.assert_array_equal(ctrl.theta, df[[c for c in df.columns if c.startswith(
        "ahat_")]].to_numpy()[2])


def test_the_step_where_the_run_diverges_stops_the_controller(reference_runs):
    run = reference_runs("controller2")
    df = run.timeseries()
    assert run.status == "diverged"
    ctrl = Controller(api.load_scenario("controller2"))
    replay(ctrl, df.iloc[:-1])
    t, y = df["t"].iloc[-1], df[Y].to_numpy()[-1]
    with pytest.raises(ControllerStopped, match=r"refused the step at t = 0\.085 s") as err:
        ctrl.step(t, y)
    assert err.value.status == df["status"].iloc[-1] != 0 and err.value.time == t
    np.testing.assert_array_equal(ctrl.record, df.to_numpy()[-1])
    with pytest.raises(ControllerStopped):
        ctrl.step(t + 0.005, y)
    ctrl.reset()
    ctrl.step(df["t"].iloc[0], df[Y].to_numpy()[0])
    assert ctrl.steps == 1


@pytest.mark.parametrize("t, y, message", [
    (0.0, [0.0] * 7, r"y: expected 8 numbers \(\[q, qd, x, xd\] of planar2r\), got shape \(7,\)"),
    (0.0, [[0.0] * 8], r"got shape \(1, 8\)"),
    (0.0, [0.0] * 7 + [float("nan")], "expected a finite t and y"),
    (float("inf"), [0.0] * 8, "expected a finite t and y, got t = inf"),
    (0.0, ["a"] * 8, "expected a time t and 8 numbers y, got float and list"),
    ("now", [0.0] * 8, "expected a time t and 8 numbers y, got str and list"),
    (0.0, None, r"y: expected 8 numbers .*got shape \(\)"),
])
def test_a_bad_argument_is_a_clear_error_and_leaves_the_state(t, y, message):
    ctrl = Controller(api.load_scenario("controller1"))
    with pytest.raises(ControllerError, match=message):
        ctrl.step(t, y)
    assert ctrl.steps == 0
    np.testing.assert_array_equal(ctrl.theta, api.load_scenario("controller1").theta0)


def test_sizes_come_from_the_record_layout_of_the_model():
    sc = api.load_scenario("controller1")
    n_y, n_u, width = sizes(sc)
    assert (n_y, n_u) == (2 * sc.model.n + 2 * len(sc.model.task_names), sc.model.n)
    from cosim.master import columns
    assert width == len(columns(sc))


@pytest.mark.parametrize("t", [0.0, 0.005 * 511, 0.005 * 512, 0.005 * 70001, 0.0012345, -0.3,
                               -0.0, 1e300, 1.7e308, -1.7e308, 2.0**60 * 0.005])
def test_the_reference_is_the_trajectory_sampled_at_t_on_and_off_the_grid(t):
    sc = api.load_scenario("controller1")
    ctrl = Controller(sc)
    with np.errstate(all="ignore"):                # 1.7e308: nan, as in the trajectory
        want = sc.trajectory.sample(np.array([t]))[0]
    np.testing.assert_array_equal(ctrl.reference(t), want)
