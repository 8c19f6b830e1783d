"""The joint reference every law of the paper builds before it acts, in two families.

:func:`inverse_reference` (Controller I, the estimated-inertia variant, the transpose-Jacobian
baseline, the first kinematic scheme) and :func:`mixed_reference` (Controller II, the second
kinematic scheme) return a :class:`Reference`: the task-space errors, the kinematic estimate
and its adaptation rate, J_hat's determinant, qr_d, qr_dd and the sliding vector s. A square
task uses J_hat^-1 (LU); a redundant arm the damped right pseudo-inverse and its null-space
term (:mod:`.redundancy`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller._jit import jit
from controller.laws.kernels import redundancy
from controller.laws.kernels.common import (
    factor_jacobian,
    jacobian_hat_dot,
    kinematic_rate,
    measurement,
    reference,
    reference_acceleration_inverse,
    reference_acceleration_mixed,
    reference_velocity_inverse,
    reference_velocity_mixed,
    task_error,
)
from controller.laws.kernels.linalg import rmatvec
from controller.laws.kernels.projection import restore
from controller.robots.kernels import jacobian


class Reference(NamedTuple):
    """One step's joint reference (SI; dx, dx_dot (m,); q, qd, qr_d, qr_dd, s (n,); ahat_k,
    ahat_k_dot (p_k,); J_hat (m, n)).

    ``singular`` is True when J_hat is near-singular: then only q, qd, dx, dx_dot, ahat_k,
    J_hat and det_J_hat hold values, the rest is nan. ``restored`` has the projection bits of
    the estimate's restoration (:func:`~.projection.restore`).
    """

    q: np.ndarray
    qd: np.ndarray
    dx: np.ndarray
    dx_dot: np.ndarray
    ahat_k: np.ndarray
    ahat_k_dot: np.ndarray
    J_hat: np.ndarray
    det_J_hat: float
    qr_d: np.ndarray
    qr_dd: np.ndarray
    s: np.ndarray
    restored: int
    singular: bool


@jit
def _singular(q, qd, dx, dx_dot, ahat_k, J_hat, det, restored):
    nan_n = np.full(q.shape[0], np.nan)
    return Reference(q, qd, dx, dx_dot, ahat_k, np.full(ahat_k.shape[0], np.nan), J_hat, det,
                     nan_n, nan_n, nan_n, restored, True)


@jit
def square_task(robot):
    return robot.m_pos + 3 * robot.orient == robot.n


@jit(inline="always")
def inverse_reference(robot, proj, red, alpha, beta, Gamma_k, ahat_k_in, y, r, rate_on_qd,
                      acceleration):
    """qr_d (6), qr_dd (7), s (8) and ahat_k' = Gamma_k Y_k^T(q, v) [(beta/alpha) dx' + dx]
    with v = qr_d (13) or, for the transpose-Jacobian baseline, v = qd (``rate_on_qd``).
    ``acceleration`` False skips qr_dd (nan): the kinematic schemes command qr_d only."""
    q, qd, x, xd = measurement(robot, y)
    x_d, xd_d, xdd_d = reference(robot, r)
    ahat_k, restored = restore(robot, proj, q, ahat_k_in)
    dx, dx_dot = task_error(robot, x, xd, x_d, xd_d)
    if square_task(robot):
        J_hat, LU, piv, det, singular = factor_jacobian(robot, q, ahat_k)
        if singular:
            return _singular(q, qd, dx, dx_dot, ahat_k, J_hat, det, restored)
        qr_d = reference_velocity_inverse(LU, piv, xd_d, dx, alpha)
        v = qd if rate_on_qd else qr_d
        ahat_k_dot = kinematic_rate(robot, Gamma_k, q, v, (beta / alpha) * dx_dot + dx)
        if acceleration:
            J_hat_dot = jacobian_hat_dot(robot, q, qd, ahat_k, ahat_k_dot)
            qr_dd = reference_acceleration_inverse(LU, piv, xdd_d - alpha * dx_dot, J_hat_dot,
                                                   qr_d)
        else:
            qr_dd = np.full(q.shape[0], np.nan)
        return Reference(q, qd, dx, dx_dot, ahat_k, ahat_k_dot, J_hat, det, qr_d, qr_dd,
                         qd - qr_d, restored, False)
    F = redundancy.factor(jacobian(robot, q, ahat_k), red)
    if F.singular:
        return _singular(q, qd, dx, dx_dot, ahat_k, F.J, F.w, restored)
    nu, nu_dot = redundancy.null_motion(red, q, qd)
    qr_d, g = redundancy.velocity(F, xd_d - alpha * dx, nu)
    v = qd if rate_on_qd else qr_d
    ahat_k_dot = kinematic_rate(robot, Gamma_k, q, v, (beta / alpha) * dx_dot + dx)
    if acceleration:
        J_hat_dot = jacobian_hat_dot(robot, q, qd, ahat_k, ahat_k_dot)
        qr_dd = redundancy.acceleration(F, J_hat_dot, g, xdd_d - alpha * dx_dot, nu, nu_dot)
    else:
        qr_dd = np.full(q.shape[0], np.nan)
    return Reference(q, qd, dx, dx_dot, ahat_k, ahat_k_dot, F.J, F.w, qr_d, qr_dd, qd - qr_d,
                     restored, False)


@jit(inline="always")
def mixed_reference(robot, proj, red, alpha, Gamma_k, ahat_k_in, y, r, acceleration):
    """qr_d (a8), its time derivative, s (8) and ahat_k' = Gamma_k Y_k^T(q, qd) dx (a10)."""
    q, qd, x, xd = measurement(robot, y)
    x_d, xd_d, xdd_d = reference(robot, r)
    ahat_k, restored = restore(robot, proj, q, ahat_k_in)
    dx, dx_dot = task_error(robot, x, xd, x_d, xd_d)
    if square_task(robot):
        J_hat, LU, piv, det, singular = factor_jacobian(robot, q, ahat_k)
        if singular:
            return _singular(q, qd, dx, dx_dot, ahat_k, J_hat, det, restored)
        qr_d = reference_velocity_mixed(LU, piv, J_hat, xd_d, dx, alpha)
        ahat_k_dot = kinematic_rate(robot, Gamma_k, q, qd, dx)
        if acceleration:
            J_hat_dot = jacobian_hat_dot(robot, q, qd, ahat_k, ahat_k_dot)
            qr_dd = reference_acceleration_mixed(LU, piv, J_hat, J_hat_dot, xd_d, xdd_d, dx,
                                                 dx_dot, alpha)
        else:
            qr_dd = np.full(q.shape[0], np.nan)
        return Reference(q, qd, dx, dx_dot, ahat_k, ahat_k_dot, J_hat, det, qr_d, qr_dd,
                         qd - qr_d, restored, False)
    F = redundancy.factor(jacobian(robot, q, ahat_k), red)
    if F.singular:
        return _singular(q, qd, dx, dx_dot, ahat_k, F.J, F.w, restored)
    nu, nu_dot = redundancy.null_motion(red, q, qd)
    base, g = redundancy.velocity(F, xd_d, nu)
    qr_d = base - alpha * rmatvec(F.J, dx)
    ahat_k_dot = kinematic_rate(robot, Gamma_k, q, qd, dx)
    if acceleration:
        J_hat_dot = jacobian_hat_dot(robot, q, qd, ahat_k, ahat_k_dot)
        qr_dd = (redundancy.acceleration(F, J_hat_dot, g, xdd_d, nu, nu_dot)
                 - alpha * (rmatvec(J_hat_dot, dx) + rmatvec(F.J, dx_dot)))
    else:
        qr_dd = np.full(q.shape[0], np.nan)
    return Reference(q, qd, dx, dx_dot, ahat_k, ahat_k_dot, F.J, F.w, qr_d, qr_dd, qd - qr_d,
                     restored, False)
