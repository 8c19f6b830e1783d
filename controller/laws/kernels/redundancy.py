"""The joint reference of a redundant arm (n joints > m task components).

The paper's J_hat^-1 becomes the damped right pseudo-inverse J^+ = J^T A^-1 with
A = J J^T + lambda^2 I, and a null-space term nu moves the self-motion
(:class:`~controller.laws.base.Redundancy`):

    qr_d = J^+ (xr_d - J nu) + nu + c                  (6), or (a8) with c = -alpha J^T dx

so that J qr_d = xr_d + J c wherever lambda = 0 (J J^+ = I): the task-space closed loop of
eq. (10) is the square case's, and nu only moves the joints in J's null space. Its
derivative, with A' = J' J^T + J J'^T (lambda^2 held: it moves only inside the damped band
near a singularity, where the scheme is approximate anyway):

    qr_dd = J'^T g + J^T A^-1 (xr_d' - J' nu - J nu' - A' g) + nu' + c',   g = A^-1 (xr_d - J nu)

The singularity verdict is the square case's, on the scale-free measure
r = sqrt(det(J J^T) / prod_i |J_i|^2): r <= 1e-12 is near-singular.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller._jit import jit
from controller.laws.base import NULL_POSTURE
from controller.laws.kernels.linalg import cholesky, cholesky_solve, matmul_t, matvec, rmatvec

SINGULAR_RATIO = 1e-12


class Factored(NamedTuple):
    """J and the Cholesky factor of A = J J^T + lambda^2 I; ``w`` = sqrt(det(J J^T))."""

    J: np.ndarray
    L: np.ndarray
    w: float
    singular: bool


@jit
def factor(J, red):
    """:class:`Factored` of J for the damping of ``red`` (module docstring)."""
    m = J.shape[0]
    A = matmul_t(J, J)
    L0, ok = cholesky(A)
    rows, det = 1.0, 1.0
    for i in range(m):
        rows *= A[i, i]
        det *= L0[i, i] * L0[i, i] if ok else 0.0
    ratio = np.sqrt(det / rows) if ok and rows > 0.0 else 0.0
    w = np.sqrt(det) if ok else 0.0
    if not ratio > SINGULAR_RATIO:
        return Factored(J, L0, w, True)
    if ratio >= red.floor:
        return Factored(J, L0, w, False)
    trace = 0.0
    for i in range(m):
        trace += A[i, i]
    scale = red.damping * (1.0 - ratio / red.floor)
    lam2 = scale * scale * trace / m
    for i in range(m):
        A[i, i] += lam2
    L, ok = cholesky(A)
    return Factored(J, L, w, not ok)


@jit
def null_motion(red, q, qd):
    """(nu, nu'): 0 for "damping", -k_null (q - q_posture) and -k_null qd for "posture"."""
    n = q.shape[0]
    nu, nu_dot = np.zeros(n), np.zeros(n)
    if red.posture == NULL_POSTURE:
        for i in range(n):
            nu[i] = -red.k_null * (q[i] - red.q_posture[i])
            nu_dot[i] = -red.k_null * qd[i]
    return nu, nu_dot


@jit
def velocity(F, xr_d, nu):
    """(J^+ (xr_d - J nu) + nu, g = A^-1 (xr_d - J nu))."""
    g = cholesky_solve(F.L, xr_d - matvec(F.J, nu))
    return rmatvec(F.J, g) + nu, g


@jit
def acceleration(F, J_dot, g, xr_d_dot, nu, nu_dot):
    """J'^T g + J^T A^-1 (xr_d' - J' nu - J nu' - A' g) + nu' (module docstring)."""
    Jt_g = matvec(F.J, rmatvec(J_dot, g))       # J J'^T g
    Jdt_g = matvec(J_dot, rmatvec(F.J, g))      # J' J^T g
    rhs = xr_d_dot - matvec(J_dot, nu) - matvec(F.J, nu_dot) - (Jdt_g + Jt_g)
    return rmatvec(J_dot, g) + rmatvec(F.J, cholesky_solve(F.L, rhs)) + nu_dot



@jit
def is_zero(A):
    """Whether every entry of A is 0."""
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            if A[i, j] != 0.0:
                return False
    return True


@jit
def null_damping(J, K_null, s):
    """D s with D = K_null - J^T (J K_null^-1 J^T)^-1 J = K_null N_K, N_K = I - K_null^-1
    J^T (J K_null^-1 J^T)^-1 J: K_null's damping on the null space of J in the metric of
    K_null^-1 (symmetric positive semidefinite, zero on range(K_null^-1 J^T)). With
    K_null = kappa M and a task gain kappa (J M^-1 J^T)^-1, J^T K J + D = kappa M. nan when
    K_null or J K_null^-1 J^T is not positive definite."""
    m, n = J.shape
    Lk, ok = cholesky(K_null)
    if not ok:
        return np.full(n, np.nan)
    X = np.empty((m, n))
    for i in range(m):
        X[i, :] = cholesky_solve(Lk, J[i, :])
    La, ok = cholesky(matmul_t(J, X))
    if not ok:
        return np.full(n, np.nan)
    g = cholesky_solve(La, matvec(J, s))
    return matvec(K_null, s) - rmatvec(J, g)
