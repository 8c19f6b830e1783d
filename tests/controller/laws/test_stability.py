"""The paper's Lyapunov arguments, checked along continuous-time closed-loop solutions.

Each run integrates the plant (true parameters) and the law's adaptation together with
scipy's DOP853 at rtol 1e-10 (controller.continuous); tolerances on "never increases" are
a few times the integrator's error on the quantity, far below the decrease being checked.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from controller import continuous, laws, robots
from controller.trajectories import Circle

PLANAR = robots.get("planar2r")
A_D, A_K = PLANAR.true_parameters()
CIRCLE = Circle((1.6754, 3.9950), 0.3, math.pi)
Q0, QD0 = [math.pi / 12, math.pi / 3], [0.0, 0.0]
THETA0 = np.r_[np.zeros(4), 4.0, 5.0, 2.0]
PAPER = {
    "controller1": dict(K=30, alpha=10, beta=0.5, Gamma_d=200, Gamma_k=300),
    "estimated_inertia": dict(lambda_c=10, alpha=10, beta=0.5, Gamma_d=200, Gamma_k=300),
    "transpose_jacobian": dict(K=30, alpha=10, beta=0.5, Gamma_d=200, Gamma_k=300),
}
T_END = 2.0
T_EVAL = np.linspace(0.0, T_END, 4001)


def run(name, gains, model=PLANAR, theta0=THETA0, q0=Q0, qd0=QD0, traj=CIRCLE, t_end=T_END,
        t_eval=T_EVAL):
    spec = laws.get(name)
    params = spec.make_params(model, **gains)
    out = continuous.simulate(model, spec, params, theta0, q0, qd0, traj, t_end, t_eval=t_eval)
    assert np.all(out.status == laws.OK)
    return out


def lyapunov_v1(model, out, Gamma_d):
    """V1 = 1/2 s^T M s + 1/2 Delta a_d^T Gamma_d^-1 Delta a_d along the samples."""
    a_d, _ = model.true_parameters()
    p_d = model.n_ad
    G_inv = np.linalg.inv(Gamma_d * np.eye(p_d) if np.ndim(Gamma_d) == 0 else Gamma_d)
    v = []
    for q, s, theta in zip(out.q, out.s, out.theta):
        M = robots.inertia(model.token, q, a_d)
        e = theta[:p_d] - a_d
        v.append(0.5 * s @ M @ s + 0.5 * e @ G_inv @ e)
    return np.array(v)


def assert_never_increases(v, tol):
    rises = np.diff(v)
    assert rises.max() <= tol, f"V rose by {rises.max():.3g} at sample {rises.argmax()}"


@pytest.mark.parametrize("name", sorted(PAPER))
def test_v1_never_increases(name):
    out = run(name, PAPER[name])
    v1 = lyapunov_v1(PLANAR, out, PAPER[name]["Gamma_d"])
    assert_never_increases(v1, tol=1e-8 * v1[0])
    assert v1[-1] < 0.8 * v1[0]  # and it does decrease: the check is not vacuous


def test_v1_decreases_by_the_integral_of_s_k_s_for_controller1():
    """V1(t) - V1(0) = -int_0^t s^T K s (proof of Theorem 1), to quadrature accuracy."""
    out = run("controller1", PAPER["controller1"])
    v1 = lyapunov_v1(PLANAR, out, 200.0)
    dissipation = 30.0 * np.sum(out.s**2, axis=1)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (dissipation[1:] + dissipation[:-1])
                                                * np.diff(out.t))])
    np.testing.assert_allclose(v1 - v1[0], -integral, atol=2e-4 * v1[0])


def test_v2_of_eq_17_never_increases_for_controller1():
    g = PAPER["controller1"]
    alpha, beta, Gamma_k = g["alpha"], g["beta"], g["Gamma_k"]
    t_eval = np.linspace(0.0, T_END, 20001)
    out = run("controller1", g, t_eval=t_eval)
    Js2 = np.array([np.sum((robots.jacobian(PLANAR.token, q, A_K) @ s) ** 2)
                    for q, s in zip(out.q, out.s)])
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (Js2[1:] + Js2[:-1]) * np.diff(out.t))])
    dak = out.theta[:, 4:] - A_K
    v2 = (0.5 * (1 - beta) * np.sum(out.dx**2, axis=1) - integral / (2 * alpha)
          + 0.5 * np.sum(dak**2, axis=1) / Gamma_k)
    # trapezoid error on the integral term over one 0.1 ms interval is ~1e-12 here
    assert_never_increases(v2, tol=1e-9 * abs(v2[0]))
    assert v2[-1] < v2[0] - 1e-3


def test_v2_derivative_bound_a6_holds_pointwise():
    """V2' <= -alpha (1 - beta)/2 |dx|^2 - beta/(2 alpha) |dx' + alpha dx|^2 (eq. a6)."""
    g = PAPER["controller1"]
    alpha, beta, Gamma_k = g["alpha"], g["beta"], g["Gamma_k"]
    out = run("controller1", g)
    params = laws.get("controller1").make_params(PLANAR, **g)
    for q, qd, theta, dx, dxd, s, t in zip(out.q, out.qd, out.theta, out.dx, out.dx_dot, out.s,
                                           out.t):
        x, xd = out_x(q, qd)
        res = laws.step(params, laws.Estimates(theta[:4], theta[4:]), np.r_[q, qd, x, xd],
                        CIRCLE.sample(t)[0], 1.0)
        akd = res.state.ahat_k - theta[4:]
        Js = robots.jacobian(PLANAR.token, q, A_K) @ s
        v2dot = ((1 - beta) * dx @ dxd - Js @ Js / (2 * alpha)
                 + (theta[4:] - A_K) @ akd / Gamma_k)
        bound = -alpha * (1 - beta) / 2 * dx @ dx - beta / (2 * alpha) * np.sum((dxd + alpha * dx) ** 2)
        assert v2dot <= bound + 1e-9 * (1 + abs(bound))


def out_x(q, qd):
    return (robots.fkine(PLANAR.token, q, A_K), robots.jacobian(PLANAR.token, q, A_K) @ qd)


def test_estimated_inertia_with_exact_parameters_decays_at_min_alpha_lambda():
    """Theorem 3 with known parameters and adaptation off: |s|_M decays at exactly lambda_c
    (V1' = -2 lambda_c V1) and dx at min(alpha, lambda_c)."""
    alpha, lam = 4.0, 10.0
    gains = dict(lambda_c=lam, alpha=alpha, beta=0.5, Gamma_d=0.0, Gamma_k=0.0)
    t_eval = np.linspace(0.0, 3.0, 601)
    out = run("estimated_inertia", gains, theta0=np.r_[A_D, A_K], t_end=3.0, t_eval=t_eval)
    s_m = np.array([math.sqrt(s @ robots.inertia(PLANAR.token, q, A_D) @ s)
                    for q, s in zip(out.q, out.s)])
    early = out.t <= 1.5
    np.testing.assert_allclose(s_m[early], s_m[0] * np.exp(-lam * out.t[early]), rtol=1e-5)
    window = (out.t >= 1.0) & (out.t <= 3.0)
    rate = -np.polyfit(out.t[window], np.log(np.linalg.norm(out.dx[window], axis=1)), 1)[0]
    assert rate == pytest.approx(min(alpha, lam), rel=0.10)


def test_one_law_drives_a_second_robot_model_through_the_same_code():
    """Controller I on the spatial 3-DOF elbow arm (n = 3, gravity, other parameter counts)."""
    model = robots.get("elbow3r")
    a_d, a_k = model.true_parameters()
    q0 = np.array([0.2, 0.4, -1.0])
    x0 = robots.fkine(model.token, q0, a_k)
    traj = Circle((x0[0] - 0.1, x0[1], x0[2]), 0.1, 2.0)  # starts at x0, 3-D, circle in x-y
    theta0 = np.r_[np.zeros(model.n_ad), 1.2 * a_k]
    gains = dict(K=20, alpha=5, beta=0.5, Gamma_d=20, Gamma_k=5)
    out = run("controller1", gains, model=model, theta0=theta0, q0=q0, qd0=np.zeros(3),
              traj=traj, t_end=4.0, t_eval=np.linspace(0, 4.0, 2001))
    assert out.dx.shape[1] == 3 and out.theta.shape[1] == model.n_ad + model.n_ak
    v1 = lyapunov_v1(model, out, 20.0)
    assert_never_increases(v1, tol=1e-8 * v1[0])
    err = np.linalg.norm(out.dx, axis=1)
    assert err[out.t >= 3.0].max() < 0.2 * err[out.t <= 1.0].max()
