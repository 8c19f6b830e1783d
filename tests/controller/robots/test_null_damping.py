"""The transpose-Jacobian baseline's null-space damping on a redundant arm, -D s with
D = K_null - J_hat^T (J_hat K_null^-1 J_hat^T)^-1 J_hat
(controller/laws/kernels/transpose_jacobian.py).

At random states the term is D s computed here with numpy, D is positive semidefinite of
rank n - m and vanishes on K_null^-1 J_hat^T (what J_hat^T K J_hat damps), the term only
takes energy out of s, and with K_null = kappa M and K = kappa (J M^-1 J^T)^-1 the whole
feedback is kappa M at that configuration; with it, Theorem
1's V1 = 1/2 s^T M s + 1/2 Delta a_d^T Gamma_d^-1 Delta a_d never increases along a run and
the self-motion's part of s decays, which without it (the baseline as published) it does not.
A square task refuses a nonzero K_null.
"""

from __future__ import annotations

import numpy as np
import pytest

from controller import continuous, laws, linear, robots
from controller.native.laws import law_step
from controller.trajectories import Circle
from cosim.scenario.init import circle
from tests.controller.robots.arms import derived

LAW = laws.get("transpose_jacobian")
REDUNDANT = ("panda", "ur5_position")


def _params(model, K_null, **extra):
    n, m = model.n, model.m
    rng = np.random.default_rng(3)
    A = rng.standard_normal((m, m))
    return LAW.make_params(model, K=20.0 * (A @ A.T / m + np.eye(m)), alpha=4.0, beta=0.5,
                           Gamma_d=0.5, Gamma_k=0.1, K_null=K_null,
                           null_space={"kind": "damping"}, **extra) if n > m else None


def _step(model, params, theta, y, r):
    u, theta_next = np.zeros(model.n), np.zeros(theta.size)
    diag = np.zeros(2 * model.m + model.n + 2)
    assert law_step(params, theta, y, r, 0.005, u, theta_next, diag) == laws.OK
    return u, diag[2 * model.m:2 * model.m + model.n]


@pytest.mark.parametrize("name", REDUNDANT)
def test_the_term_is_minus_d_s(name):
    arm = derived(name)
    model, a_d, a_k = arm.model, arm.a_d, arm.a_k
    n, m = model.n, model.m
    rng = np.random.default_rng(11)
    B = rng.standard_normal((n, n))
    K_null = 3.0 * (B @ B.T / n + 0.2 * np.eye(n))
    with_term, without = _params(model, K_null), _params(model, 0.0)
    for _ in range(10):
        q, qd = rng.uniform(-2.0, 2.0, n), rng.standard_normal(n)
        ahat_k = a_k * (1.0 + 0.2 * rng.standard_normal(a_k.size))
        J = model.jacobian(q, ahat_k)
        x, xd = robots.fkine(model.token, q, a_k), model.jacobian(q, a_k) @ qd
        y = np.concatenate([q, qd, x, xd])
        r = np.concatenate([x + 0.05 * rng.standard_normal(m), rng.standard_normal(2 * m)])
        theta = np.concatenate([a_d * rng.uniform(0.5, 1.5, a_d.size), ahat_k])
        u1, s = _step(model, with_term, theta, y, r)
        u0, s0 = _step(model, without, theta, y, r)
        np.testing.assert_array_equal(s, s0)
        D = K_null - J.T @ np.linalg.inv(J @ np.linalg.inv(K_null) @ J.T) @ J
        scale = np.abs(K_null).max() * np.abs(s).max()
        np.testing.assert_allclose(u1 - u0, -D @ s, rtol=0, atol=1e-9 * scale)
        assert s @ (u1 - u0) < 0.0
        ev = np.linalg.eigvalsh(0.5 * (D + D.T))
        assert ev[:m].max() < 1e-9 * ev[-1] and ev[m] > 1e-6 * ev[-1]  # rank n - m, >= 0
        assert np.abs(D @ np.linalg.solve(K_null, J.T)).max() < 1e-9 * np.abs(K_null).max()


def test_with_kappa_m_the_whole_feedback_is_kappa_m():
    model, a_d, a_k = (lambda a: (a.model, a.a_d, a.a_k))(derived("panda"))
    q = np.random.default_rng(2).uniform(-1.5, 1.5, model.n)
    M, J, kappa = model.inertia(q, a_d), model.jacobian(q, a_k), 80.0
    K = kappa * np.linalg.inv(J @ np.linalg.solve(M, J.T))
    F = J.T @ K @ J + linear.null_damping_matrix(J, kappa * M)
    np.testing.assert_allclose(F, kappa * M, rtol=0, atol=1e-9 * kappa * np.abs(M).max())


def _v1_run(arm, K_null):
    model, a_d, a_k = arm.model, arm.a_d, arm.a_k
    q_c, center, radius, _, path = circle(model, a_k)
    M_c = robots.inertia(model.token, q_c, a_d)
    J_c = model.jacobian(q_c, a_k)
    task_mass = np.linalg.inv(J_c @ np.linalg.solve(M_c, J_c.T))
    params = LAW.make_params(model, K=20.0 * 0.5 * (task_mass + task_mass.T), alpha=5.0,
                             beta=0.5, Gamma_d=0.5, Gamma_k=0.2, K_null=K_null,
                             null_space={"kind": "damping"})
    theta0 = np.r_[np.zeros(model.n_ad), 1.1 * a_k]
    q0 = path[0] + 0.05
    out = continuous.simulate(model, LAW, params, theta0, q0, np.zeros(model.n),
                              Circle(tuple(center), radius, 1.0), 1.0,
                              t_eval=np.linspace(0.0, 1.0, 501))
    assert np.all(out.status == laws.OK)
    v1 = np.array([0.5 * s @ robots.inertia(model.token, q, a_d) @ s
                   + 0.5 / 0.5 * np.sum((th[:model.n_ad] - a_d) ** 2)
                   for q, s, th in zip(out.q, out.s, out.theta)])
    null_s = []
    for q, s, th in zip(out.q, out.s, out.theta):
        J = model.jacobian(q, th[model.n_ad:])
        null_s.append(np.linalg.norm(s - np.linalg.pinv(J) @ (J @ s)))  # s off J's row space
    return v1, np.array(null_s)


def test_v1_never_increases_and_the_self_motion_decays_with_the_term():
    arm = derived("panda")
    M_c = robots.inertia(arm.model.token, circle(arm.model, arm.a_k)[0], arm.a_d)
    v1, null_s = _v1_run(arm, 20.0 * M_c)
    assert np.diff(v1).max() <= 1e-8 * v1[0]
    assert v1[-1] < v1[0] - 1e-6 * v1[0]  # it does decrease: the check is not vacuous
    _, null_s_published = _v1_run(arm, 0.0)
    # the last tenth of the run: damped, the self-motion's s decays and is a fraction of the
    # published law's, which grows (the estimates' error drives it, nothing damps it)
    tail = slice(-50, None)
    assert null_s[-1] < null_s[-50]
    assert null_s_published[-1] > null_s_published[-50]
    assert null_s[tail].max() < 0.25 * null_s_published[tail].max()


def test_a_square_task_refuses_a_nonzero_k_null():
    model = derived("ur5_pose").model
    with pytest.raises(ValueError, match="K_null: a square task .* no null space"):
        LAW.make_params(model, K=10.0, alpha=4.0, beta=0.5, Gamma_d=0.5, Gamma_k=0.1,
                        K_null=1.0)
    params = LAW.make_params(model, K=10.0, alpha=4.0, beta=0.5, Gamma_d=0.5, Gamma_k=0.1)
    np.testing.assert_array_equal(params.K_null, np.zeros((model.n, model.n)))
