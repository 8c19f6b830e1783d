"""Algebraic identities of the laws at random states: eqs. (6)-(10), (a8), (a9), Jhat_dot."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from controller import laws, robots
from controller.laws.kernels import common
from controller.laws.kernels.linalg import lu_factor, lu_solve

PLANAR = robots.get("planar2r")
A_D, A_K = PLANAR.true_parameters()
GAINS = {
    "controller1": dict(K=30, alpha=10, beta=0.5, Gamma_d=200, Gamma_k=300),
    "controller2": dict(K=30, alpha=1.5, Gamma_d=200, Gamma_k=300),
    "estimated_inertia": dict(lambda_c=10, alpha=10, beta=0.5, Gamma_d=200, Gamma_k=300),
    "transpose_jacobian": dict(K=30, alpha=10, beta=0.5, Gamma_d=200, Gamma_k=300),
    "velocity_controller1": dict(alpha=10, beta=0.5, Gamma_k=300),
    "velocity_controller2": dict(alpha=1.5, Gamma_k=300),
}


def small(n, lo=-1.0, hi=1.0):
    return arrays(np.float64, n, elements=st.floats(lo, hi, allow_nan=False))


def sensor(q, qd, a_k=A_K):
    tok = PLANAR.token
    return robots.fkine(tok, q, a_k), robots.jacobian(tok, q, a_k) @ qd


@settings(max_examples=50, deadline=None)
@given(q=small(2, -3, 3), qd=small(2), ak=small(3, 1, 4), akd=small(3))
def test_jacobian_hat_dot_matches_central_difference_with_estimates_moving(q, qd, ak, akd):
    tok, eps = PLANAR.token, 1e-6
    fd = (robots.jacobian(tok, q + eps * qd, ak + eps * akd)
          - robots.jacobian(tok, q - eps * qd, ak - eps * akd)) / (2 * eps)
    analytic = common.jacobian_hat_dot(tok, q, qd, ak, akd)
    np.testing.assert_allclose(analytic, fd, atol=1e-7)
    # the estimates' own motion matters: dJ/dt at fixed ahat_k alone misses it
    if np.abs(robots.jacobian(tok, q, akd)).max() > 1e-3:
        assert np.abs(robots.jacobian_dot(tok, q, qd, ak) - fd).max() > 1e-4


def _reference_path(t, q0, v, acc, ak0, akd, circle_t0=0.3):
    """A smooth artificial path: joints at constant acceleration, estimates at constant
    rate, the paper's circle as x_d; returns the quantities eqs. (6), (a8) take."""
    q = q0 + v * t + 0.5 * acc * t * t
    qd = v + acc * t
    x, xd = sensor(q, qd)
    tt = circle_t0 + t
    w = math.pi
    x_d = np.array([1.6754 + 0.3 * math.cos(w * tt), 3.9950 + 0.3 * math.sin(w * tt)])
    xd_d = 0.3 * w * np.array([-math.sin(w * tt), math.cos(w * tt)])
    xdd_d = -0.3 * w * w * np.array([math.cos(w * tt), math.sin(w * tt)])
    return q, qd, x - x_d, xd - xd_d, xd_d, xdd_d, ak0 + akd * t


@pytest.mark.parametrize("form", ["inverse (6)-(7)", "mixed (a8)"])
@settings(max_examples=30, deadline=None)
@given(q0=small(2, 0.2, 1.2), v=small(2), acc=small(2), akd=small(3))
def test_reference_acceleration_is_the_time_derivative_of_reference_velocity(form, q0, v,
                                                                             acc, akd):
    tok, alpha, eps = PLANAR.token, 3.0, 1e-6
    ak0 = np.array([4.0, 5.0, 2.0])

    def qr_d(t):
        q, qd, dx, dxd, xd_d, xdd_d, ak = _reference_path(t, q0, v, acc, ak0, akd)
        J_hat, LU, piv, det, _ = common.factor_jacobian(tok, q, ak)
        if form.startswith("inverse"):
            return common.reference_velocity_inverse(LU, piv, xd_d, dx, alpha)
        return common.reference_velocity_mixed(LU, piv, J_hat, xd_d, dx, alpha)

    q, qd, dx, dxd, xd_d, xdd_d, ak = _reference_path(0.0, q0, v, acc, ak0, akd)
    J_hat, LU, piv, det, _ = common.factor_jacobian(tok, q, ak)
    J_hat_dot = common.jacobian_hat_dot(tok, q, qd, ak, akd)
    if form.startswith("inverse"):
        qr = common.reference_velocity_inverse(LU, piv, xd_d, dx, alpha)
        qr_dd = common.reference_acceleration_inverse(LU, piv, xdd_d - alpha * dxd, J_hat_dot, qr)
    else:
        qr_dd = common.reference_acceleration_mixed(LU, piv, J_hat, J_hat_dot, xd_d, xdd_d, dx,
                                                    dxd, alpha)
    fd = (qr_d(eps) - qr_d(-eps)) / (2 * eps)
    np.testing.assert_allclose(qr_dd, fd, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("name", ["controller1", "estimated_inertia", "transpose_jacobian",
                                  "velocity_controller1"])
@settings(max_examples=50, deadline=None)
@given(q=small(2, 0.2, 1.3), qd=small(2), ak=small(3, 1.5, 4.5), ad=small(4, -5, 20),
       phase=st.floats(0, 2 * math.pi))
def test_closed_loop_error_equation_10_holds_for_any_estimate(name, q, qd, ak, ad, phase):
    """dx' = -alpha dx - Y_k(q, qr_d) Delta a_k + J(q) s, with qr_d = qd - s (eq. 10)."""
    spec = laws.get(name)
    params = spec.make_params(PLANAR, **GAINS[name])
    x, xd = sensor(q, qd)
    r = _circle(phase)
    theta = np.concatenate([ad, ak]) if spec.adapts_dynamics else ak
    res = laws.step(params, laws.Estimates(theta[:-3], theta[-3:]), np.r_[q, qd, x, xd], r, 0.005)
    assert res.status == laws.OK
    s = res.diagnostics.s
    qr_d = qd - s
    tok, alpha = PLANAR.token, GAINS[name]["alpha"]
    rhs = (-alpha * res.diagnostics.dx - robots.Y_k(tok, q, qr_d) @ (ak - A_K)
           + robots.jacobian(tok, q, A_K) @ s)
    np.testing.assert_allclose(res.diagnostics.dx_dot, rhs, atol=1e-9)


@settings(max_examples=50, deadline=None)
@given(q=small(2, 0.2, 1.3), qd=small(2), ak=small(3, 1.5, 4.5), phase=st.floats(0, 6.28))
def test_controller2_error_equation_a9_holds(q, qd, ak, phase):
    """dx' = -alpha J_hat J_hat^T dx - Y_k(q, qd) Delta a_k + J_hat s (eq. a9)."""
    params = laws.get("controller2").make_params(PLANAR, **GAINS["controller2"])
    x, xd = sensor(q, qd)
    res = laws.step(params, laws.Estimates(np.zeros(4), ak), np.r_[q, qd, x, xd],
                    _circle(phase), 0.005)
    tok, alpha = PLANAR.token, GAINS["controller2"]["alpha"]
    J_hat = robots.jacobian(tok, q, ak)
    rhs = (-alpha * J_hat @ J_hat.T @ res.diagnostics.dx - robots.Y_k(tok, q, qd) @ (ak - A_K)
           + J_hat @ res.diagnostics.s)
    np.testing.assert_allclose(res.diagnostics.dx_dot, rhs, atol=1e-9)


def _circle(phase):
    w = math.pi
    c, s = math.cos(phase), math.sin(phase)
    return np.array([1.6754 + 0.3 * c, 3.9950 + 0.3 * s, -0.3 * w * s, 0.3 * w * c,
                     -0.3 * w * w * c, -0.3 * w * w * s])


def test_step_is_pure_and_matches_hand_computed_first_step():
    """The paper's Controller I at t = 0, worked through by hand from eqs. (6)-(13)."""
    params = laws.get("controller1").make_params(PLANAR, **GAINS["controller1"])
    q, qd = np.array([math.pi / 12, math.pi / 3]), np.zeros(2)
    x, xd = sensor(q, qd)
    r = _circle(0.0)
    state = laws.Estimates(np.zeros(4), np.array([4.0, 5.0, 2.0]))
    before = state.pack().copy()
    res = laws.step(params, state, np.r_[q, qd, x, xd], r, 0.005)
    np.testing.assert_array_equal(state.pack(), before)
    tok = PLANAR.token
    J_hat = robots.jacobian(tok, q, state.ahat_k)
    dx = x - r[:2]
    qr_d = np.linalg.solve(J_hat, r[2:4] - 10 * dx)
    akd = 300 * robots.Y_k(tok, q, qr_d).T @ (0.05 * (xd - r[2:4]) + dx)
    J_hat_dot = robots.jacobian_dot(tok, q, qd, state.ahat_k) + robots.jacobian(tok, q, akd)
    qr_dd = np.linalg.solve(J_hat, r[4:] - 10 * (xd - r[2:4]) - J_hat_dot @ qr_d)
    s = qd - qr_d
    Yd = robots.Y_d(tok, q, qd, qr_d, qr_dd)
    np.testing.assert_allclose(res.command, -30 * s + Yd @ state.ahat_d, rtol=1e-12)
    np.testing.assert_allclose(res.state.ahat_d, -0.005 * 200 * Yd.T @ s, rtol=1e-12)
    np.testing.assert_allclose(res.state.ahat_k, state.ahat_k + 0.005 * akd, rtol=1e-12)
    assert res.diagnostics.det_J_hat == pytest.approx(np.linalg.det(J_hat), rel=1e-12)


def test_singular_estimate_is_reported_not_propagated():
    params = laws.get("controller1").make_params(PLANAR, **GAINS["controller1"])
    q = np.array([0.3, 0.0])
    ak = np.array([2.0, 0.0, 0.0])  # det J_hat = a1 (a2 s2 + a3 c2) = 0
    x, xd = sensor(q, np.zeros(2))
    res = laws.step(params, laws.Estimates(np.zeros(4), ak), np.r_[q, 0, 0, x, xd],
                    _circle(0.0), 0.005)
    assert res.status == laws.SINGULAR
    assert np.all(np.isnan(res.command))
    np.testing.assert_array_equal(res.state.ahat_k, ak)


def test_non_finite_measurement_gives_non_finite_status():
    params = laws.get("controller1").make_params(PLANAR, **GAINS["controller1"])
    y = np.array([0.3, 1.0, np.inf, 0.0, 2.0, 4.0, 0.0, 0.0])
    res = laws.step(params, laws.Estimates(np.zeros(4), np.array([4.0, 5.0, 2.0])), y,
                    _circle(0.0), 0.005)
    assert res.status == laws.NONFINITE


@pytest.mark.parametrize("gain, value, match", [
    ("K", [[30, 1], [0, 30]], "symmetric"),
    ("K", -1.0, "positive definite"),
    ("K", [1, 2, 3], "expected 2 diagonal entries, got 3"),
    ("alpha", 0.0, "expected a number > 0"),
    ("beta", 1.5, r"\[0, 1\]"),
    ("Gamma_d", np.ones((3, 3)), "4x4"),
    ("Gamma_k", "fast", "expected a number"),
])
def test_bad_gain_is_rejected_with_what_was_expected(gain, value, match):
    gains = dict(GAINS["controller1"], **{gain: value})
    with pytest.raises(ValueError, match=match):
        laws.get("controller1").make_params(PLANAR, **gains)


def test_projection_spec_is_checked():
    spec = laws.get("controller1")
    with pytest.raises(ValueError, match="expected 3 entries"):
        spec.make_params(PLANAR, **GAINS["controller1"], projection={"lower": [0, 0]})
    with pytest.raises(ValueError, match="unknown key"):
        spec.make_params(PLANAR, **GAINS["controller1"], projection={"floor": 1})


def test_lu_solve_agrees_with_numpy_on_random_systems():
    rng = np.random.default_rng(1)
    for n in (1, 2, 3, 5):
        A, b = rng.normal(size=(n, n)), rng.normal(size=n)
        LU, piv, det = lu_factor(A)
        np.testing.assert_allclose(lu_solve(LU, piv, b), np.linalg.solve(A, b), rtol=1e-10)
        assert det == pytest.approx(np.linalg.det(A), rel=1e-10)
