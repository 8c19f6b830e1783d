"""Pieces every law of the paper is built from, each citing its equation.

All are compiled kernels over a robot's data (:class:`~controller.robots.data.RobotData`);
vectors are in SI units, with the layouts of :mod:`controller.laws.base`.
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.laws.base import NONFINITE, OK, SINGULAR
from controller.laws.kernels.linalg import (
    is_near_singular, lu_factor, lu_solve, matvec, rmatvec,
)
from controller.robots.kernels import Y_k, jacobian, jacobian_dot


@jit
def measurement(robot, y):
    """Split y = [q, qd, x, xd] (n, n, nx, m)."""
    n, nx = robot.n, robot.m_pos + 4 * robot.orient
    return y[:n], y[n:2 * n], y[2 * n:2 * n + nx], y[2 * n + nx:]


@jit
def reference(robot, r):
    """Split r = [x_d, xd_d, xdd_d] (nx, m, m)."""
    nx, m = robot.m_pos + 4 * robot.orient, robot.m_pos + 3 * robot.orient
    return r[:nx], r[nx:nx + m], r[nx + m:nx + 2 * m]


@jit
def rotation_error(qa, qb):
    """The rotation vector of R(qa) R(qb)^T (base frame) from unit quaternions (w, x, y, z):
    2 atan2(|v|, w) v / |v| of qe = qa qb^-1, taken with w >= 0 (the shorter way)."""
    w = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]
    v = np.empty(3)
    v[0] = -qa[0] * qb[1] + qa[1] * qb[0] - qa[2] * qb[3] + qa[3] * qb[2]
    v[1] = -qa[0] * qb[2] + qa[1] * qb[3] + qa[2] * qb[0] - qa[3] * qb[1]
    v[2] = -qa[0] * qb[3] - qa[1] * qb[2] + qa[2] * qb[1] + qa[3] * qb[0]
    if w < 0.0:
        w = -w
        for c in range(3):
            v[c] = -v[c]
    norm = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    factor = 2.0 * np.arctan2(norm, w) / norm if norm > 0.0 else 2.0 / w
    out = np.empty(3)
    for c in range(3):
        out[c] = factor * v[c]
    return out


@jit
def task_error(robot, x, xd, x_d, xd_d):
    """(dx, dx') (m each): x - x_d and xd - xd_d for the positions; the rotation vector of
    R R_d^T and omega - omega_d for the orientation."""
    mp, m = robot.m_pos, robot.m_pos + 3 * robot.orient
    dx = np.empty(m)
    for i in range(mp):
        dx[i] = x[i] - x_d[i]
    if robot.orient:
        e = rotation_error(x[mp:mp + 4], x_d[mp:mp + 4])
        for c in range(3):
            dx[mp + c] = e[c]
    return dx, xd - xd_d


@jit
def factor_jacobian(robot, q, ahat_k):
    """J_hat(q) = J(q, ahat_k), its LU factors and determinant, and a singularity verdict
    (a square task)."""
    J_hat = jacobian(robot, q, ahat_k)
    LU, piv, det = lu_factor(J_hat)
    return J_hat, LU, piv, det, is_near_singular(J_hat, det)


@jit
def reference_velocity_inverse(LU, piv, xd_d, dx, alpha):
    """qr_d = J_hat^-1 xr_d with xr_d = xd_d - alpha dx (eq. 6)."""
    return lu_solve(LU, piv, xd_d - alpha * dx)


@jit
def reference_velocity_mixed(LU, piv, J_hat, xd_d, dx, alpha):
    """qr_d = J_hat^-1 xd_d - alpha J_hat^T dx (eq. a8, Controller II)."""
    return lu_solve(LU, piv, xd_d) - alpha * rmatvec(J_hat, dx)


@jit
def kinematic_rate(robot, Gamma_k, q, v, e):
    """ahat_k' = Gamma_k Y_k(q, v)^T e: eq. (13) with v = qr_d and e = (beta/alpha) dx' + dx;
    eq. (a10) with v = qd and e = dx; the transpose-Jacobian baseline with v = qd. The
    orientation rows of Y_k are zero: orientation errors do not drive the estimates."""
    return matvec(Gamma_k, rmatvec(Y_k(robot, q, v), e))


@jit
def jacobian_hat_dot(robot, q, qd, ahat_k, ahat_k_dot):
    """d/dt J(q, ahat_k) = dJ/dt at fixed ahat_k + dJ/da ahat_k', analytic.

    J is linear in a_k in its position rows (J(q, ahat_k') there) and independent of it in
    its orientation rows. The second term is the estimates' own motion; without it
    Controller I diverges.
    """
    Jd = jacobian_dot(robot, q, qd, ahat_k)
    Ja = jacobian(robot, q, ahat_k_dot)
    for r in range(robot.m_pos):
        for j in range(robot.n):
            Jd[r, j] += Ja[r, j]
    return Jd


@jit
def reference_acceleration_inverse(LU, piv, xr_dd, J_hat_dot, qr_d):
    """qr_dd = J_hat^-1 (xr_dd - J_hat' qr_d) (eq. 7), xr_dd = xdd_d - alpha dx'."""
    return lu_solve(LU, piv, xr_dd - matvec(J_hat_dot, qr_d))


@jit
def reference_acceleration_mixed(LU, piv, J_hat, J_hat_dot, xd_d, xdd_d, dx, dx_dot, alpha):
    """Time derivative of (a8): J_hat^-1 (xdd_d - J_hat' J_hat^-1 xd_d)
    - alpha (J_hat'^T dx + J_hat^T dx')."""
    inv_xd = lu_solve(LU, piv, xd_d)
    return (lu_solve(LU, piv, xdd_d - matvec(J_hat_dot, inv_xd))
            - alpha * (rmatvec(J_hat_dot, dx) + rmatvec(J_hat, dx_dot)))


@jit
def dynamic_update(ahat_d, Gamma_d, Yd, s, h):
    """Forward-Euler step of ahat_d' = -Gamma_d Y_d^T s (eqs. 12 and 22)."""
    return ahat_d - h * matvec(Gamma_d, rmatvec(Yd, s))


@jit
def write_diagnostics(diag, dx, dx_dot, s, det, projected):
    m, n = dx.shape[0], s.shape[0]
    diag[:m] = dx
    diag[m:2 * m] = dx_dot
    diag[2 * m:2 * m + n] = s
    diag[2 * m + n] = det
    diag[2 * m + n + 1] = projected


@jit
def singular_step(u, theta, theta_next, diag, ref):
    """Outputs of a step refused because J_hat is near-singular: u = nan, estimates kept."""
    u[:] = np.nan
    theta_next[:] = theta
    write_diagnostics(diag, ref.dx, ref.dx_dot, ref.s, ref.det_J_hat, ref.restored)
    return SINGULAR


@jit
def finite_status(u, theta_next):
    """OK if the command and the next estimates are finite, NONFINITE otherwise."""
    for v in u:
        if not np.isfinite(v):
            return NONFINITE
    for v in theta_next:
        if not np.isfinite(v):
            return NONFINITE
    return OK
