"""Pole placement of (alpha, lambda_c) and Controller I's constant-gain rate bound."""

from __future__ import annotations

import numpy as np
import pytest

from controller import continuous, design, laws, robots, trajectories

PLANAR = robots.get("planar2r")


def test_pole_placement_recovers_alpha_lambda_c_for_random_stable_designs():
    rng = np.random.default_rng(5)
    for _ in range(40):
        alpha, lambda_c = rng.uniform(0.2, 80.0, size=2)
        d = design.place_gains([-alpha, -lambda_c])
        assert d.alpha == pytest.approx(alpha, rel=1e-7)
        assert d.lambda_c == pytest.approx(lambda_c, rel=1e-7)
        plant = design.task_axis_plant()
        closed = plant.A - plant.B @ np.array([[d.k_p, d.k_v]])
        assert np.sort(np.linalg.eigvals(closed).real) == pytest.approx(
            np.sort([-alpha, -lambda_c]), rel=1e-7)


def test_pole_placement_handles_the_papers_repeated_pole():
    d = design.design_for_rate(10.0)
    assert (d.alpha, d.lambda_c, d.k_p, d.k_v) == pytest.approx((10.0, 10.0, 100.0, 20.0))


def test_design_for_rate_puts_the_inner_loop_faster_with_separation():
    d = design.design_for_rate(4.0, separation=2.5)
    assert (d.alpha, d.lambda_c) == pytest.approx((4.0, 10.0))


@pytest.mark.parametrize("poles, message", [
    ([-1.0 + 2.0j, -1.0 - 2.0j], "two real negative"),
    ([-1.0, 0.5], "two real negative"),
    ([-1.0, -2.0, -3.0], "expected 2"),
])
def test_place_gains_rejects_poles_the_law_cannot_realise(poles, message):
    with pytest.raises(ValueError, match=message):
        design.place_gains(poles)


def test_sampled_placement_puts_the_sampled_loop_poles_where_asked():
    h = 0.005
    wanted = np.exp(np.array([-10.0, -20.0]) * h)
    d = design.place_sampled_gains(wanted, h)
    Phi = np.array([[1.0, h], [0.0, 1.0]])
    Gamma = np.array([[h * h / 2.0], [h]])
    got = np.linalg.eigvals(Phi - Gamma @ np.array([[d.k_p, d.k_v]]))
    assert np.sort(got.real) == pytest.approx(np.sort(wanted), rel=1e-9)
    assert d.k_p == pytest.approx(d.alpha * d.lambda_c)


def test_sampled_placement_refuses_a_double_pole_the_law_cannot_reach():
    z = np.exp(-10.0 * 0.005)
    with pytest.raises(ValueError, match="complex poles"):
        design.place_sampled_gains([z, z], 0.005)


def test_constant_gain_for_rate_meets_the_bound_exactly():
    a_d, _ = PLANAR.true_parameters()
    Ms = design.workspace_inertias(PLANAR, a_d, points_per_joint=24)
    k = design.constant_gain_for_rate(3.0, Ms)
    assert design.constant_gain_rate_bound(k * np.eye(2), Ms) == pytest.approx(3.0)
    # the planar arm's inertia depends on q2 only: the grid maximum is lambda_max(M(q2 = 0))
    top = np.linalg.eigvalsh(robots.inertia(PLANAR.token, np.zeros(2), a_d))[-1]
    assert k == pytest.approx(3.0 * top, rel=1e-9)


def test_v1_of_controller1_decays_no_slower_than_the_constant_gain_bound():
    """Continuous closed loop, exact parameters, no adaptation: V1 = s^T M s / 2 obeys
    V1(t) <= V1(0) exp(-2 lambda_min(K) / max lambda_max(M) t)."""
    a_d, a_k = PLANAR.true_parameters()
    spec = laws.get("controller1")
    params = spec.make_params(PLANAR, K=30.0, alpha=10.0, beta=0.5, Gamma_d=0.0, Gamma_k=0.0)
    traj = trajectories.Circle((1.6754, 3.9950), 0.3, np.pi)
    t = np.linspace(0.0, 2.0, 201)
    run = continuous.simulate(PLANAR, spec, params, np.concatenate([a_d, a_k]),
                              [np.pi / 12, np.pi / 3], [0.0, 0.0], traj, 2.0, t_eval=t)
    V1 = np.array([0.5 * s @ robots.inertia(PLANAR.token, q, a_d) @ s
                   for s, q in zip(run.s, run.q)])
    bound = design.constant_gain_rate_bound(30.0 * np.eye(2),
                                            design.workspace_inertias(PLANAR, a_d))
    assert np.all(V1 <= V1[0] * np.exp(-2.0 * bound * t) * (1 + 1e-6) + 1e-15)
    # and the bound is not vacuous: V1 does fall by orders of magnitude
    assert V1[-1] < 0.05 * V1[0]
