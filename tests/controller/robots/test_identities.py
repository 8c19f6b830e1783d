"""The paper's identities on every bundled robot model (derived from its description):
Properties 1-4 at random states, and the paper plant's printed parameters."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from controller import robots

MODELS = [robots.get(name) for name in robots.bundled_names()]
PLANAR = robots.get("planar2r")
finite = st.floats(-3.0, 3.0, allow_nan=False, width=64)


def vec(n):
    return arrays(np.float64, n, elements=finite)


def scaled_parameters(model, scale):
    """True parameters of ``model`` with every physical parameter scaled (all stay valid)."""
    physical = {k: v * s for (k, v), s in zip(model.physical_defaults.items(), scale)}
    return model.true_parameters(physical)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_kinematic_regressor_reproduces_jacobian_times_vector(model, data):
    n = model.n
    q, xi = data.draw(vec(n)), data.draw(vec(n))
    a_k = data.draw(vec(model.n_ak))
    J = robots.jacobian(model.token, q, a_k)
    Yk = robots.Y_k(model.token, q, xi)
    assert Yk.shape == (n, model.n_ak)
    np.testing.assert_allclose(Yk @ a_k, J @ xi, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_dynamic_regressor_reproduces_inverse_dynamics(model, data):
    n = model.n
    q, qd, z, zd = (data.draw(vec(n)) for _ in range(4))
    a_d = data.draw(vec(model.n_ad))
    lhs = robots.Y_d(model.token, q, qd, z, zd) @ a_d
    rhs = (robots.inertia(model.token, q, a_d) @ zd
           + robots.coriolis(model.token, q, qd, a_d) @ z
           + robots.gravity(model.token, q, a_d))
    np.testing.assert_allclose(lhs, rhs, rtol=1e-12, atol=1e-11)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_mdot_minus_two_c_is_skew_symmetric(model, data):
    n = model.n
    q, qd = data.draw(vec(n)), data.draw(vec(n))
    scale = data.draw(arrays(np.float64, len(model.physical_defaults),
                             elements=st.floats(0.5, 2.0)))
    a_d, _ = scaled_parameters(model, scale)
    eps = 1e-6
    Mdot = (robots.inertia(model.token, q + eps * qd, a_d)
            - robots.inertia(model.token, q - eps * qd, a_d)) / (2 * eps)
    N = Mdot - 2.0 * robots.coriolis(model.token, q, qd, a_d)
    scale_N = 1.0 + np.abs(Mdot).max()
    np.testing.assert_allclose(N + N.T, 0.0, atol=1e-7 * scale_N)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_inertia_is_symmetric_positive_definite(model, data):
    q = data.draw(vec(model.n))
    scale = data.draw(arrays(np.float64, len(model.physical_defaults),
                             elements=st.floats(0.5, 2.0)))
    a_d, _ = scaled_parameters(model, scale)
    M = robots.inertia(model.token, q, a_d)
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0.0


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_jacobian_is_derivative_of_forward_kinematics(model, data):
    q = data.draw(vec(model.n))
    a_k = data.draw(vec(model.n_ak))
    eps = 1e-6
    J_fd = np.column_stack([
        (robots.fkine(model.token, q + eps * e, a_k) - robots.fkine(model.token, q - eps * e, a_k))
        / (2 * eps)
        for e in np.eye(model.n)
    ])
    np.testing.assert_allclose(robots.jacobian(model.token, q, a_k), J_fd, atol=1e-7)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_jacobian_dot_is_time_derivative_along_qd(model, data):
    q, qd = data.draw(vec(model.n)), data.draw(vec(model.n))
    a_k = data.draw(vec(model.n_ak))
    eps = 1e-6
    Jd_fd = (robots.jacobian(model.token, q + eps * qd, a_k)
             - robots.jacobian(model.token, q - eps * qd, a_k)) / (2 * eps)
    np.testing.assert_allclose(robots.jacobian_dot(model.token, q, qd, a_k), Jd_fd, atol=1e-6)


def test_true_parameters_match_the_papers_printed_vectors():
    a_d, a_k = PLANAR.true_parameters()
    np.testing.assert_allclose(a_k, [2.0000, 3.3856, 0.8000], atol=0.5e-4)
    # A3, A4, A2 round to the printed digits
    np.testing.assert_allclose(a_d[[0, 1, 3]], [7.9628, -0.9600, 10.1495], atol=0.5e-4)
    # The paper prints A1 = 19.2828, the sum of rounded terms; the exact value is 19.28287,
    # so A1 agrees to the printed precision only within the rounding of its four terms.
    assert abs(a_d[2] - 19.2828) < 4 * 0.5e-4
    assert a_d[2] == pytest.approx(19.28287, abs=1e-5)


def test_smallest_inertia_eigenvalue_of_the_paper_plant_is_about_0_633():
    a_d, _ = PLANAR.true_parameters()
    lam = [np.linalg.eigvalsh(robots.inertia(PLANAR.token, np.array([0.0, q2]), a_d)).min()
           for q2 in np.linspace(-math.pi, math.pi, 721)]
    assert min(lam) == pytest.approx(0.633, abs=2e-3)


def test_initial_pose_is_offset_from_the_circle_start_by_6_cm():
    _, a_k = PLANAR.true_parameters()
    x0 = robots.fkine(PLANAR.token, np.array([math.pi / 12, math.pi / 3]), a_k)
    np.testing.assert_allclose(x0 - [1.6754 + 0.3, 3.9950], [0.06, 0.0], atol=1e-4)


def test_unknown_physical_parameter_is_rejected_by_name():
    with pytest.raises(KeyError, match="tool_weight"):
        PLANAR.true_parameters({"tool_weight": 1.0})


def test_a_kernel_of_something_that_is_not_a_robot_says_what_it_expected():
    from typing import NamedTuple

    class Unknown(NamedTuple):
        n: int = 2

    with pytest.raises(TypeError, match="expected a robot model or its RobotData, got Unknown"):
        robots.jacobian(Unknown(), np.zeros(2), np.zeros(3))


def test_inconsistent_robot_data_is_refused_before_any_kernel_runs():
    from controller.robots.data import check

    bad = PLANAR.data._replace(frame_parent=PLANAR.data.frame_parent[::-1].copy())
    with pytest.raises(ValueError, match="frame_parent"):
        check(bad)
