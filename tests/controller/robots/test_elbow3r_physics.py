"""The derived elbow arm (controller/robots/descriptions/elbow3r.toml) against its physical
description, written here independently.

The identities of test_robots.py (Properties 1-4) hold for any self-consistent set of
formulas, even a wrongly derived one. These tests rebuild the arm from rotation matrices,
link lengths, masses and inertia tensors, and compare: the tip position, M(q) from the kinetic
energy of the links, g(q) from the potential energy, the Coriolis vector from the
Euler-Lagrange equations, and the conservation of energy along a free motion.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from controller import robots

MODEL = robots.get("elbow3r")
TOKEN = MODEL.token
G0 = 9.81
E_Y = np.array([0.0, 1.0, 0.0])
E_Z = np.array([0.0, 0.0, 1.0])


def physical(seed):
    """The default arm (seed None) or one with every parameter scaled by U(0.5, 2)."""
    p = dict(MODEL.physical_defaults)
    if seed is not None:
        rng = np.random.default_rng(seed)
        p = {k: v * rng.uniform(0.5, 2.0) for k, v in p.items()}
    return p


SEEDS = [None, 1, 2]


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def chain(q, p):
    """Links 1-3 from the physical description: per link its rotation (columns: link axis,
    joint axis, third axis), centre of mass, mass, central body-frame inertia, and the joint
    axes and origins that move it; plus the tip. Joint 2 and 3 pitch by -q about the local y
    axis, so that a positive angle raises the link."""
    R1 = rot_z(q[0])
    R2 = R1 @ rot_y(-q[1])
    R3 = R2 @ rot_y(-q[2])
    shoulder = np.array([0.0, 0.0, p["d1"]])
    elbow = shoulder + R2[:, 0] * p["l2"]
    tip = elbow + R3[:, 0] * p["l3"]
    axes = [E_Z, -R1 @ E_Y, -R2 @ E_Y]
    origins = [np.zeros(3), shoulder, elbow]
    links = [
        (R1, np.zeros(3), 0.0, np.diag([0.0, 0.0, p["I1"]])),
        (R2, shoulder + R2[:, 0] * p["lc2"], p["m2"], np.diag([p["I2x"], p["I2y"], p["I2z"]])),
        (R3, elbow + R3[:, 0] * p["lc3"], p["m3"], np.diag([p["I3x"], p["I3y"], p["I3z"]])),
    ]
    return links, axes, origins, tip


def potential_energy(q, p):
    """P = g0 sum m_k z_k (J), the height of each centre of mass above the base."""
    links, _, _, _ = chain(q, p)
    return G0 * sum(m * com[2] for _, com, m, _ in links)


def kinetic_energy_numerical(q, qd, p, eps=1e-5):
    """T(q, qd) (J) from centre-of-mass velocities and angular velocities obtained by central
    differences of the link poses along q(t) = q + t qd (no joint axes, no model formula)."""
    plus, _, _, _ = chain(q + eps * qd, p)
    minus, _, _, _ = chain(q - eps * qd, p)
    now, _, _, _ = chain(q, p)
    T = 0.0
    for (Rp, cp, m, I), (Rm, cm, _, _), (R, _, _, _) in zip(plus, minus, now):
        v = (cp - cm) / (2 * eps)
        W = (Rp - Rm) / (2 * eps) @ R.T  # skew matrix of the angular velocity
        w = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
        T += 0.5 * m * v @ v + 0.5 * w @ (R @ I @ R.T) @ w
    return T


def inertia_numerical(q, p):
    """M(q) by polarisation of the numerical kinetic energy: T(qd) = qd^T M qd / 2."""
    E = np.eye(3)
    T = [kinetic_energy_numerical(q, E[i], p) for i in range(3)]
    M = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            M[i, j] = (2 * T[i] if i == j
                       else kinetic_energy_numerical(q, E[i] + E[j], p) - T[i] - T[j])
    return M


def inertia_geometric(q, p):
    """M(q) = sum_k m_k Jv_k^T Jv_k + Jw_k^T R_k I_k R_k^T Jw_k with the geometric Jacobians
    (columns a_j x (c_k - o_j) and a_j for the joints j that move link k)."""
    links, axes, origins, _ = chain(q, p)
    M = np.zeros((3, 3))
    for k, (R, com, m, I) in enumerate(links):
        Jv, Jw = np.zeros((3, 3)), np.zeros((3, 3))
        for j in range(k + 1):
            Jv[:, j] = np.cross(axes[j], com - origins[j])
            Jw[:, j] = axes[j]
        M += m * Jv.T @ Jv + Jw.T @ (R @ I @ R.T) @ Jw
    return M


def model_parameters(p):
    return MODEL.true_parameters(p)


QS = [np.array(v) for v in ([0.0, 0.0, 0.0], [0.3, 0.7, -1.1], [-2.0, 1.9, 2.5],
                            [1.2, -0.4, 0.9], [2.9, -2.6, -0.2])]


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("q", QS, ids=lambda q: str(q.tolist()))
def test_tip_is_the_end_of_link_3(q, seed):
    p = physical(seed)
    _, a_k = model_parameters(p)
    _, _, _, tip = chain(q, p)
    np.testing.assert_allclose(robots.fkine(TOKEN, q, a_k), tip, rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("q", QS, ids=lambda q: str(q.tolist()))
def test_inertia_matches_kinetic_energy_of_the_links(q, seed):
    p = physical(seed)
    a_d, _ = model_parameters(p)
    M_num = inertia_numerical(q, p)
    np.testing.assert_allclose(robots.inertia(TOKEN, q, a_d), M_num, rtol=0, atol=1e-7)
    np.testing.assert_allclose(inertia_geometric(q, p), M_num, rtol=0, atol=1e-7)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("q", QS, ids=lambda q: str(q.tolist()))
def test_gravity_is_gradient_of_potential_energy(q, seed):
    p = physical(seed)
    a_d, _ = model_parameters(p)
    eps = 1e-6
    g_fd = np.array([(potential_energy(q + eps * e, p) - potential_energy(q - eps * e, p))
                     / (2 * eps) for e in np.eye(3)])
    np.testing.assert_allclose(robots.gravity(TOKEN, q, a_d), g_fd, rtol=0, atol=1e-6)


def test_holding_torques_of_the_outstretched_arm_are_weight_times_lever_arm():
    p = physical(None)
    a_d, _ = model_parameters(p)
    g = robots.gravity(TOKEN, np.array([0.7, 0.0, 0.0]), a_d)
    shoulder = 9.81 * (4.0 * 0.5 + 2.5 * (1.0 + 0.4))
    np.testing.assert_allclose(g, [0.0, shoulder, 9.81 * 2.5 * 0.4], rtol=1e-14)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("q", QS[1:], ids=lambda q: str(q.tolist()))
def test_coriolis_vector_satisfies_euler_lagrange(q, seed):
    """C(q, qd) qd = Mdot qd - dT/dq, with T = qd^T M qd / 2 and M from the physics.

    Skew-symmetry of Mdot - 2C and energy conservation only test qd^T C qd; this tests the
    whole vector C qd.
    """
    p = physical(seed)
    a_d, _ = model_parameters(p)
    qd = np.array([0.8, -1.3, 1.7])
    eps = 1e-5
    Mdot = (inertia_geometric(q + eps * qd, p) - inertia_geometric(q - eps * qd, p)) / (2 * eps)
    dT_dq = np.array([qd @ (inertia_geometric(q + eps * e, p)
                            - inertia_geometric(q - eps * e, p)) @ qd / (4 * eps)
                      for e in np.eye(3)])
    expected = Mdot @ qd - dT_dq
    np.testing.assert_allclose(robots.coriolis(TOKEN, q, qd, a_d) @ qd, expected,
                               rtol=0, atol=1e-7)


@pytest.mark.parametrize("seed", SEEDS)
def test_free_motion_conserves_energy(seed):
    """M qdd + C qd + g = 0 integrated with the model; E = T + P computed from the physics."""
    p = physical(seed)
    a_d, _ = model_parameters(p)

    def rhs(t, y):
        q, qd = y[:3], y[3:]
        rhs_q = -robots.coriolis(TOKEN, q, qd, a_d) @ qd - robots.gravity(TOKEN, q, a_d)
        return np.concatenate([qd, np.linalg.solve(robots.inertia(TOKEN, q, a_d), rhs_q)])

    y0 = np.array([0.2, 0.4, -0.9, 1.5, -0.5, 1.0])
    sol = solve_ivp(rhs, (0.0, 3.0), y0, method="DOP853", rtol=1e-10, atol=1e-12,
                    t_eval=np.linspace(0.0, 3.0, 61))
    assert sol.success
    T = np.array([0.5 * y[3:] @ inertia_geometric(y[:3], p) @ y[3:] for y in sol.y.T])
    P = np.array([potential_energy(y[:3], p) for y in sol.y.T])
    E = T + P
    # the motion must exchange energy between T and P, else the check is vacuous
    assert P.max() - P.min() > 0.5 * T.max()
    assert np.abs(E - E[0]).max() <= 1e-7 * T.max()


def test_dynamic_parameters_are_identifiable_from_the_regressor():
    """The eight columns of Y_d are independent functions: a_d is a minimal set."""
    rng = np.random.default_rng(0)
    rows = [robots.Y_d(TOKEN, *rng.uniform(-3, 3, (4, 3))) for _ in range(10)]
    assert np.linalg.matrix_rank(np.vstack(rows)) == MODEL.n_ad


def test_shoulder_height_moves_the_tip_but_not_the_jacobian():
    q = np.array([0.4, -0.3, 1.2])
    a_k = np.array([1.0, 0.8, 0.5])
    lifted = a_k + [0.0, 0.0, 0.25]
    np.testing.assert_allclose(robots.fkine(TOKEN, q, lifted) - robots.fkine(TOKEN, q, a_k),
                               [0.0, 0.0, 0.25], atol=1e-15)
    np.testing.assert_array_equal(robots.jacobian(TOKEN, q, lifted),
                                  robots.jacobian(TOKEN, q, a_k))
    np.testing.assert_array_equal(robots.Y_k(TOKEN, q, np.array([0.3, -1.0, 2.0]))[:, 2], 0.0)


def test_jacobian_determinant_is_minus_l2_l3_sin_q3_times_reach():
    _, a_k = model_parameters(physical(None))
    l2, l3 = a_k[0], a_k[1]
    for q in QS[1:]:
        R = l2 * np.cos(q[1]) + l3 * np.cos(q[1] + q[2])
        expected = -l2 * l3 * np.sin(q[2]) * R
        assert np.linalg.det(robots.jacobian(TOKEN, q, a_k)) == pytest.approx(expected, rel=1e-10)
