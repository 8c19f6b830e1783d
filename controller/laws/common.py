"""Pieces every law of the paper is built from, each citing its equation.

All are compiled kernels over a robot token (see :mod:`controller.robots.base`); vectors are
(n,) arrays in SI units.
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.laws.base import NONFINITE, OK, SINGULAR
from controller.laws.linalg import is_near_singular, lu_factor, lu_solve, matvec, rmatvec
from controller.robots.base import Y_k, jacobian, jacobian_dot


@jit
def measurement(y):
    """Split y = [q, qd, x, xd] into its four (n,) parts."""
    n = y.shape[0] // 4
    return y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n:]


@jit
def reference(r):
    """Split r = [x_d, xd_d, xdd_d] into its three (n,) parts."""
    n = r.shape[0] // 3
    return r[:n], r[n:2 * n], r[2 * n:]


@jit
def factor_jacobian(robot, q, ahat_k):
    """J_hat(q) = J(q, ahat_k), its LU factors and determinant, and a singularity verdict."""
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
    eq. (a10) with v = qd and e = dx; the transpose-Jacobian baseline with v = qd."""
    return matvec(Gamma_k, rmatvec(Y_k(robot, q, v), e))


@jit
def jacobian_hat_dot(robot, q, qd, ahat_k, ahat_k_dot):
    """d/dt J(q, ahat_k) = dJ/dt at fixed ahat_k + J(q, ahat_k'), analytic.

    The second term is the estimates' own motion; without it Controller I diverges.
    """
    return jacobian_dot(robot, q, qd, ahat_k) + jacobian(robot, q, ahat_k_dot)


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
    n = dx.shape[0]
    diag[:n] = dx
    diag[n:2 * n] = dx_dot
    diag[2 * n:3 * n] = s
    diag[3 * n] = det
    diag[3 * n + 1] = projected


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
