"""Adaptive transpose-Jacobian baseline (Cheah et al. 2006, as the paper's Sec. V runs it).

    qr_d, qr_dd, s as in Controller I (6), (7), (8)
    tau = -J_hat^T K J_hat s + Y_d(q, qd, qr_d, qr_dd) ahat_d
    ahat_d' = -Gamma_d Y_d^T(q, qd, qr_d, qr_dd) s                    (12)
    ahat_k' = Gamma_k Y_k^T(q, qd) [(beta/alpha) dx' + dx]

K is a task-space gain (N.s/m); the feedback is "approximate transpose-Jacobian" because
J_hat^T K J_hat s = J_hat^T K (J_hat qd - J_hat qr_d), a task-space PD seen through J_hat.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller._jit import jit
from controller.laws import checks
from controller.laws.base import LawSpec, Projection, register_law
from controller.laws.common import (
    dynamic_update, factor_jacobian, finite_status, jacobian_hat_dot, kinematic_rate,
    measurement, reference, reference_acceleration_inverse, reference_velocity_inverse,
    singular_step, write_diagnostics,
)
from controller.laws.linalg import matvec, rmatvec
from controller.laws.projection import project_rate, restore
from controller.robots.base import Y_d


class TransposeJacobian(NamedTuple):
    """Parameters of the baseline (as :class:`Controller1`; K acts in task space)."""

    robot: tuple
    K: np.ndarray
    alpha: float
    beta: float
    Gamma_d: np.ndarray
    Gamma_k: np.ndarray
    projection: Projection


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of the transpose-Jacobian baseline; see the module docstring."""
    q, qd, x, xd = measurement(y)
    x_d, xd_d, xdd_d = reference(r)
    p_d = p.Gamma_d.shape[0]
    ahat_d = theta[:p_d]
    ahat_k, restored = restore(p.robot, p.projection, q, theta[p_d:])
    dx, dx_dot = x - x_d, xd - xd_d
    J_hat, LU, piv, det, singular = factor_jacobian(p.robot, q, ahat_k)
    if singular:
        return singular_step(u, theta, theta_next, diag, dx, dx_dot, det)
    qr_d = reference_velocity_inverse(LU, piv, xd_d, dx, p.alpha)
    ahat_k_dot = kinematic_rate(p.robot, p.Gamma_k, q, qd, (p.beta / p.alpha) * dx_dot + dx)
    J_hat_dot = jacobian_hat_dot(p.robot, q, qd, ahat_k, ahat_k_dot)
    qr_dd = reference_acceleration_inverse(LU, piv, xdd_d - p.alpha * dx_dot, J_hat_dot, qr_d)
    s = qd - qr_d
    Yd = Y_d(p.robot, q, qd, qr_d, qr_dd)
    u[:] = -rmatvec(J_hat, matvec(p.K, matvec(J_hat, s))) + matvec(Yd, ahat_d)
    theta_next[:p_d] = dynamic_update(ahat_d, p.Gamma_d, Yd, s, h)
    ahat_k_next, projected = project_rate(p.robot, p.projection, q, ahat_k, ahat_k_dot, h)
    theta_next[p_d:] = ahat_k_next
    write_diagnostics(diag, dx, dx_dot, s, det, restored | projected)
    return finite_status(u, theta_next)


register_law(TransposeJacobian, kernel)


def make_params(model, *, K, alpha, beta, Gamma_d, Gamma_k,
                projection=None) -> TransposeJacobian:
    """The baseline's parameters for ``model``; scalar gains mean multiples of I."""
    return TransposeJacobian(
        model.token,
        checks.gain("K", K, model.n),
        checks.positive("alpha", alpha),
        checks.unit_interval("beta", beta),
        checks.gain("Gamma_d", Gamma_d, model.n_ad, semi=True),
        checks.gain("Gamma_k", Gamma_k, model.n_ak, semi=True),
        checks.projection(model, projection),
    )


SPEC = LawSpec(
    name="transpose_jacobian",
    title="Adaptive transpose-Jacobian baseline (Cheah et al. 2006)",
    equations="(6), (7), (8), (12); tau = -J_hat^T K J_hat s + Y_d ahat_d",
    command="torque",
    make_params=make_params,
    gains=("K", "alpha", "beta", "Gamma_d", "Gamma_k", "projection"),
)
