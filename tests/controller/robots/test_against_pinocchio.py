"""Derived models against Pinocchio, at random states, on the test arms (five of
tests/.../urdfs; the UR5 with a pose and a position task and the 7-joint Panda, as
example-robot-data ships them): f, J (every row), the tip's rotation, M, C qd + g, g and RNEA
to 1e-9; Y_k a_k = J xi and Y_d(q, qd, qd, qdd) a_d = RNEA; Mdot - 2C skew-symmetric
(Mdot = C_pin + C_pin^T, exact, not a finite difference)."""

from __future__ import annotations

import numpy as np

from controller import robots

TOL = 1e-9
SAMPLES = 25


def states(arm, seed=0):
    rng = np.random.default_rng(seed)
    n = arm.model.n
    for _ in range(SAMPLES):
        yield (rng.uniform(-np.pi, np.pi, n), rng.normal(0, 2, n), rng.normal(0, 2, n),
               rng.normal(0, 5, n))


def assert_close(a, b, what):
    a, b = np.asarray(a), np.asarray(b)
    scale = max(1.0, np.abs(b).max())
    assert a.shape == b.shape, f"{what}: shape {a.shape}, expected {b.shape}"
    assert np.abs(a - b).max() <= TOL * scale, f"{what}: max |diff| {np.abs(a - b).max():.3g}"


def test_forward_kinematics_and_jacobian_match_pinocchio(arm):
    tok = arm.model.token
    for q, *_ in states(arm):
        assert_close(robots.fkine(tok, q, arm.a_k), arm.oracle.fkine(q), "f")
        assert_close(robots.jacobian(tok, q, arm.a_k), arm.oracle.jacobian(q), "J")


def test_jacobian_dot_is_the_time_derivative_of_pinocchios_jacobian(arm):
    tok, eps = arm.model.token, 1e-6
    for q, qd, *_ in states(arm, 1):
        fd = (arm.oracle.jacobian(q + eps * qd) - arm.oracle.jacobian(q - eps * qd)) / (2 * eps)
        Jd = robots.jacobian_dot(tok, q, qd, arm.a_k)
        assert np.abs(Jd - fd).max() < 1e-6 * max(1.0, np.abs(fd).max())


def test_inertia_bias_and_gravity_match_pinocchio(arm):
    tok = arm.model.token
    for q, qd, *_ in states(arm, 2):
        M = robots.inertia(tok, q, arm.a_d)
        assert_close(M, arm.oracle.inertia(q), "M")
        bias = robots.coriolis(tok, q, qd, arm.a_d) @ qd + robots.gravity(tok, q, arm.a_d)
        assert_close(bias, arm.oracle.bias(q, qd), "C qd + g")
        assert_close(robots.gravity(tok, q, arm.a_d), arm.oracle.gravity(q), "g")


def test_inverse_dynamics_and_dynamic_regressor_match_rnea(arm):
    tok = arm.model.token
    for q, qd, _, qdd in states(arm, 3):
        rnea = arm.oracle.rnea(q, qd, qdd)
        ours = (robots.inertia(tok, q, arm.a_d) @ qdd
                + robots.coriolis(tok, q, qd, arm.a_d) @ qd + robots.gravity(tok, q, arm.a_d))
        assert_close(ours, rnea, "M qdd + C qd + g")
        assert_close(robots.Y_d(tok, q, qd, qd, qdd) @ arm.a_d, rnea, "Y_d a_d")


def test_kinematic_regressor_times_a_k_is_pinocchios_jacobian_times_xi(arm):
    """In the position rows (Property 1); the orientation rows of Y_k are zero: no length
    enters them."""
    tok, mp = arm.model.token, arm.model.m_pos
    for q, _, xi, _ in states(arm, 4):
        Yk = robots.Y_k(tok, q, xi)
        assert_close(Yk[:mp] @ arm.a_k, (arm.oracle.jacobian(q) @ xi)[:mp], "Y_k a_k")
        assert np.all(Yk[mp:] == 0.0)


def test_the_tips_rotation_is_pinocchios(arm):
    tok = arm.model.token
    for q, *_ in states(arm, 8):
        assert_close(robots.orientation(tok, q), arm.oracle.rotation(q), "R")


def test_mdot_minus_two_c_is_skew_symmetric(arm):
    tok = arm.model.token
    for q, qd, *_ in states(arm, 5):
        N = arm.oracle.inertia_dot(q, qd) - 2.0 * robots.coriolis(tok, q, qd, arm.a_d)
        assert np.abs(N + N.T).max() <= TOL * max(1.0, np.abs(N).max())


def test_dynamic_regressor_columns_are_independent_over_the_state_space(arm):
    """a_d is minimal: Y_d stacked over random states has full column rank."""
    tok = arm.model.token
    rows = [robots.Y_d(tok, q, qd, z, zd) for q, qd, z, zd in states(arm, 6)]
    Y = np.vstack(rows)
    Y = Y / np.linalg.norm(Y, axis=0)   # columns of every scale count alike
    s = np.linalg.svd(Y, compute_uv=False)
    assert s[-1] > 1e-8 * s[0], f"{arm.name}: singular values {s}"


def test_kinematic_columns_are_independent_over_the_joint_space(arm):
    """a_k is minimal: the columns f(q, e_b) of x = f(q) stacked over random q have full
    column rank."""
    tok, p = arm.model.token, arm.model.n_ak
    X = np.vstack([np.column_stack([robots.fkine(tok, q, e) for e in np.eye(p)])
                   for q, *_ in states(arm, 7)])
    s = np.linalg.svd(X, compute_uv=False)
    assert s[-1] > 1e-8 * s[0], f"{arm.name}: singular values {s}"
