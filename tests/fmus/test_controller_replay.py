"""The controller FMU's C laws against the numba laws of robocosim's master: the paper's runs
replayed step by step, and random states with Remark 4's projection acting."""

from __future__ import annotations

import numpy as np
import pytest

from controller import laws
from controller.robots import fkine
from cosim.api import PAPER_SCENARIOS
from tests.fmus.controller_harness import Controller
from tests.fmus.controller_replay import replay, run_scenario

TOLERANCE = 1e-12
PROJECTION = {"det_floor": 6.0, "lower": [1.0, 2.0, -0.5], "upper": [5.0, 6.0, 2.5]}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The master's run of each bundled scenario (with overrides), once per module."""
    cache, root = {}, tmp_path_factory.mktemp("runs")

    def get(built):
        key = (built.scenario.name, built.scenario.to_toml())
        if key not in cache:
            cache[key] = run_scenario(built.scenario, root / f"run{len(cache)}")
        return cache[key]
    return get


@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_replaying_a_paper_run_gives_the_masters_commands_and_estimates(
        name, controller_builds, runs):
    built = controller_builds.get(name, "2.0")
    df = runs(built)
    result = replay(built, df)
    assert result.rows == len(df)
    assert result.max_command_diff <= TOLERANCE
    assert result.max_estimate_diff <= TOLERANCE


def test_replay_through_fmi3_and_with_the_reference_as_inputs(controller_builds, runs):
    fmi3 = controller_builds.get("controller1", "3.0")
    df = runs(fmi3)
    external = controller_builds.get("controller1", "2.0", reference_inputs=True)
    for built, reference_inputs in ((fmi3, False), (external, True)):
        result = replay(built, df, reference_inputs=reference_inputs)
        assert result.rows == len(df)
        assert max(result.max_command_diff, result.max_estimate_diff) <= TOLERANCE


def test_replay_of_a_point_to_point_move_with_projection(controller_builds, runs):
    projection = {"det_floor": 14.0, "lower": [1.0, 2.0, -0.5], "upper": [3.8, 6.0, 2.5]}
    overrides = {"trajectory": {"kind": "point_to_point", "start": [2.0354, 3.9950],
                                "goal": [1.6, 3.6], "duration": 1.5, "t0": 0.5},
                 "duration": 3.0, "error_window": [2.0, 3.0], "law.projection": projection}
    built = controller_builds.get("controller1", "2.0", overrides)
    df = runs(built)
    result = replay(built, df)
    assert result.rows == len(df) == 601
    assert (df["projected"] & 1).any() and (df["projected"] & 2).any()  # both parts acted
    assert max(result.max_command_diff, result.max_estimate_diff) <= TOLERANCE


def random_case(rng, sc):
    """A state y, estimates theta and time t around the paper's arm, some near singular."""
    n, a_k = sc.model.n, np.array([2.0, 2.0 + 1.6 * np.cos(np.pi / 6), 1.6 * np.sin(np.pi / 6)])
    q = rng.uniform(-np.pi, np.pi, n)
    y = np.r_[q, rng.uniform(-2, 2, n), fkine(sc.model.token, q, a_k) + rng.normal(0, 0.2, n),
              rng.uniform(-1, 1, n)]
    ahat_k = a_k * rng.uniform(0.2, 2.0, 3) + rng.normal(0, 0.3, 3)
    theta = np.r_[rng.uniform(-5, 40, sc.model.n_ad), ahat_k] if sc.law.adapts_dynamics \
        else ahat_k
    return y, theta, float(rng.uniform(0, 10))


@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_random_states_with_projection_give_the_numba_step(name, controller_builds):
    built = controller_builds.get(name, "2.0", {"law.projection": PROJECTION})
    sc, rng = built.scenario, np.random.default_rng(7)
    initial = [v.name for v in built.description.modelVariables
               if v.name.startswith("initial.")]
    seen, worst = set(), 0.0
    for _ in range(150):
        y, theta, t = random_case(rng, sc)
        ctrl = Controller(built, reals=dict(zip(initial, theta)), start_time=t).initialize()
        ctrl.set_y(y)
        p_d = sc.model.n_ad if sc.law.adapts_dynamics else 0
        want = laws.step(sc.params, laws.Estimates(theta[:p_d], theta[p_d:]), y,
                         sc.trajectory.sample(t)[0], sc.step)
        got_u, got_diag, status = ctrl.command(), ctrl.diagnostics(), ctrl.status()
        assert status == want.status
        np.testing.assert_array_equal(np.isnan(got_u), np.isnan(want.command))
        d = want.diagnostics
        want_diag = np.r_[d.dx, d.dx_dot, d.s, d.det_J_hat, d.projected]
        worst = max(worst, float(np.nanmax(np.abs(got_u - want.command), initial=0.0)),
                    float(np.nanmax(np.abs(got_diag - want_diag))))
        if status == 0:
            ctrl.step(t, sc.step)
            worst = max(worst, float(np.max(np.abs(ctrl.estimates() - want.state.pack()))))
        seen.add(d.projected)
        ctrl.free()
    assert worst <= TOLERANCE
    assert {1, 2} <= {bit for p in seen for bit in (1, 2) if p & bit}  # both parts acted
