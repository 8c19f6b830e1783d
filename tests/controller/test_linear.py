"""The certainty-equivalence task-space models, their sampled loops and floors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from controller import laws, linear, robots, trajectories

PLANAR = robots.get("planar2r")
A_D, A_K = PLANAR.true_parameters()
Q0 = np.array([np.pi / 12, np.pi / 3])
CIRCLE = trajectories.Circle((1.6754, 3.9950), 0.3, np.pi)
H = 0.005


def _params(law, **gains):
    base = {"controller1": dict(K=30.0, alpha=10.0, beta=0.5, Gamma_d=0.0, Gamma_k=0.0),
            "controller2": dict(K=30.0, alpha=1.5, Gamma_d=0.0, Gamma_k=0.0),
            "transpose_jacobian": dict(K=30.0, alpha=10.0, beta=0.5, Gamma_d=0.0,
                                       Gamma_k=0.0),
            "estimated_inertia": dict(lambda_c=10.0, alpha=10.0, beta=0.5, Gamma_d=0.0,
                                      Gamma_k=0.0),
            "velocity_controller1": dict(alpha=10.0, beta=0.5, Gamma_k=0.0),
            "velocity_controller2": dict(alpha=1.5, Gamma_k=0.0)}[law]
    return laws.get(law).make_params(PLANAR, **{**base, **gains})


def _loop(law, servo=linear.Servo(200.0), **gains):
    return linear.frozen_loop(law, _params(law, **gains), PLANAR, A_D, A_K, Q0, servo)


def _same_set(a, b, tol):
    a, b = list(np.asarray(a, complex)), np.asarray(b, complex)
    for value in b:
        k = int(np.argmin([abs(value - x) for x in a]))
        assert abs(a.pop(k) - value) < tol, (value, a)


def test_estimated_inertia_model_has_poles_minus_alpha_and_minus_lambda_c_per_axis():
    loop = _loop("estimated_inertia", alpha=7.0, lambda_c=19.0)
    _same_set(loop.closed_loop().poles(), [-7.0, -7.0, -19.0, -19.0], 1e-9)


def test_controller1_model_has_the_inner_poles_of_m_inverse_k():
    loop = _loop("controller1")
    M = robots.inertia(PLANAR.token, Q0, A_D)
    inner = -np.linalg.eigvals(np.linalg.solve(M, 30.0 * np.eye(2)))
    _same_set(loop.closed_loop().poles(), [-10.0, -10.0, *inner], 1e-8)


def test_velocity_model_poles_solve_the_servo_characteristic_polynomial():
    loop = _loop("velocity_controller1", servo=linear.Servo(200.0))
    roots = np.roots([1.0, 200.0, 200.0 * 10.0])
    _same_set(loop.closed_loop().poles(), [*roots, *roots], 1e-8)


def test_ideal_velocity_source_gives_pole_minus_alpha():
    loop = _loop("velocity_controller1", servo=linear.Servo(None))
    _same_set(loop.closed_loop().poles(), [-10.0, -10.0], 1e-12)


def test_frozen_loop_refuses_a_velocity_law_without_servo_and_unknown_laws():
    with pytest.raises(ValueError, match="needs the plant's servo"):
        _loop("velocity_controller1", servo=None)
    with pytest.raises(ValueError, match="unknown law 'pid'"):
        linear.frozen_loop("pid", None, PLANAR, A_D, A_K, Q0)


@pytest.mark.parametrize("law", list(linear.TORQUE_LAWS + linear.VELOCITY_LAWS))
def test_discretised_closed_loop_poles_equal_exp_s_h(law):
    loop = _loop(law)
    s = loop.closed_loop().poles()
    _same_set(loop.discretised(H).poles(), np.exp(s * H), 1e-9)


def test_discrete_poles_equal_exp_s_h_for_random_stable_designs():
    rng = np.random.default_rng(11)
    for _ in range(20):
        alpha, lambda_c, h = rng.uniform(0.5, 60.0), rng.uniform(0.5, 60.0), rng.uniform(1e-4, 0.02)
        loop = linear.torque_loop(alpha * np.eye(2), lambda_c * np.eye(2))
        _same_set(loop.discretised(h).poles(), np.exp(np.array([-alpha, -alpha, -lambda_c,
                                                                -lambda_c]) * h), 1e-7)


def test_sampled_loop_poles_are_the_roots_of_the_zoh_characteristic_polynomial():
    """Phi - Gamma F for the double integrator: z^2 - (2 - k_v h - k_p h^2/2) z
    + (1 - k_v h + k_p h^2/2), derived by hand; not exp(s h) for the double pole."""
    k_p, k_v = 100.0, 20.0
    roots = np.roots([1.0, -(2 - k_v * H - k_p * H**2 / 2), 1 - k_v * H + k_p * H**2 / 2])
    sampled = _loop("estimated_inertia").sampled(H).poles()
    _same_set(sampled, [*roots, *roots], 1e-10)
    assert np.min(np.abs(roots - np.exp(-10.0 * H))) > 5e-3


def test_sampled_loop_reproduces_a_zoh_simulation_with_the_masters_exchange_order():
    """Per axis: sample (x_k, v_k), command a_k at once, hold it over [t_k, t_k + h]."""
    loop = _loop("estimated_inertia", lambda_c=14.0)
    t = np.arange(400) * H
    r = CIRCLE.sample(t)
    x, v = r[0, :2] + [0.05, -0.02], r[0, 2:4] + [0.1, 0.0]
    expected = []
    for k in range(len(t)):
        dx, dv = x - r[k, :2], v - r[k, 2:4]
        expected.append(dx)
        a = r[k, 4:] - 24.0 * dv - 140.0 * dx
        x, v = x + v * H + 0.5 * a * H**2, v + a * H
    got = linear.tracking_error(loop.sampled(H), r, loop.state(r[0, :2] + [0.05, -0.02],
                                                                 r[0, 2:4] + [0.1, 0.0]))
    assert got == pytest.approx(np.array(expected), abs=1e-12)


@pytest.mark.parametrize("law", ["estimated_inertia", "controller1", "velocity_controller2"])
def test_circle_floor_equals_the_simulated_steady_error(law):
    loop = _loop(law)
    sampled = loop.sampled(H)
    t = np.arange(int(40.0 / H) + 1) * H
    r = CIRCLE.sample(t)
    err = linear.tracking_error(sampled, r, loop.state(r[0, :2], r[0, 2:4]))
    late = (t >= 36.0) & (t < 40.0 - H / 2)   # two whole periods, long after the transient
    rms = np.sqrt(np.mean(np.sum(err[late] ** 2, axis=1)))
    assert linear.circle_floor(sampled, np.pi, 0.3) == pytest.approx(rms, rel=1e-6)


def test_torque_laws_have_no_continuous_floor_and_a_sampled_one():
    loop = _loop("estimated_inertia")
    assert linear.circle_floor(loop.closed_loop(), np.pi, 0.3) < 1e-12
    assert linear.circle_floor(loop.sampled(H), np.pi, 0.3) > 1e-5


def test_held_torque_jerk_matches_an_integration_of_the_plant():
    q, qd, tau = Q0, np.array([0.4, -0.7]), np.array([12.0, -3.0])
    tok = PLANAR.token

    def rhs(_, z):
        M = robots.inertia(tok, z[:2], A_D)
        return np.concatenate([z[2:], np.linalg.solve(M, tau - robots.coriolis(
            tok, z[:2], z[2:], A_D) @ z[2:])])

    def xdd(z):
        qdd = rhs(0, z)[2:]
        return (robots.jacobian(tok, z[:2], A_K) @ qdd
                + robots.jacobian_dot(tok, z[:2], z[2:], A_K) @ z[2:])

    d = 1e-3
    z0 = np.concatenate([q, qd])
    back = solve_ivp(rhs, (0, -d), z0, rtol=1e-12, atol=1e-13, method="DOP853").y[:, -1]
    fwd = solve_ivp(rhs, (0, d), z0, rtol=1e-12, atol=1e-13, method="DOP853").y[:, -1]
    expected = (xdd(fwd) - xdd(back)) / (2 * d)
    got = linear.held_torque_jerk(PLANAR, A_D, A_K, q, qd, tau)
    assert np.linalg.norm(got) > 1.0
    assert got == pytest.approx(expected, rel=1e-4, abs=1e-6)


def test_the_sampled_loop_is_c2d_of_the_plant_closed_with_its_feedback_every_time():
    """TaskLoop.sampled reuses the plant's ZOH discretisation: the same matrices, to the
    bit, as python-control's c2d of the loop's own plant, and two laws' loops of one size
    share nothing that one of them could change."""
    import control

    a = linear.torque_loop(np.diag([3.0, 5.0]), np.diag([40.0, 60.0]))
    b = linear.torque_loop(np.diag([1.0, 2.0]), np.diag([10.0, 70.0]))
    for loop in (a, b, a):
        Pd = control.c2d(loop.plant, 0.005, method="zoh")
        want = Pd.A - Pd.B @ loop.F
        assert np.array_equal(loop.sampled(0.005).A, want)
        assert np.array_equal(loop.sampled_matrix(0.005), want)
        assert np.array_equal(loop.sampled(0.005).B, Pd.B @ loop.G)
    with pytest.raises(ValueError):
        a.sampled_matrix(-1.0)
    with pytest.raises(ValueError):
        a.sampled_matrix(0.005)[0, 0] = 1.0          # a new array: writable ...
        linear._zoh(a.plant, 0.005)[0][0, 0] = 1.0   # ... the shared one is not
