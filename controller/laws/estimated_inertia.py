"""Controller I with estimated-inertia feedback (paper Sec. IV): eqs. (21), (22).

    K = lambda_c M_hat(q),  M_hat = M(q, ahat_d)                       (21)
    qr_dd* = qr_dd - lambda_c s
    tau = -lambda_c M_hat s + Y_d(q, qd, qr_d, qr_dd) ahat_d
        = Y_d(q, qd, qr_d, qr_dd*) ahat_d                              (Y_d is linear in zd)
    ahat_d' = -Gamma_d Y_d^T(q, qd, qr_d, qr_dd*) s                    (22)

with qr_d, qr_dd, s and ahat_k' as in Controller I (6), (7), (8), (13). Then
V1' = -lambda_c s^T M s, and with known parameters dx decays at min(lambda_c, alpha)
(Theorem 3).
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
from controller.laws.linalg import matvec
from controller.laws.projection import project_rate, restore
from controller.robots.base import Y_d


class EstimatedInertia(NamedTuple):
    """Parameters of the estimated-inertia variant (lambda_c in 1/s replaces K)."""

    robot: tuple
    lambda_c: float
    alpha: float
    beta: float
    Gamma_d: np.ndarray
    Gamma_k: np.ndarray
    projection: Projection


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of the estimated-inertia law; see the module docstring."""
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
    ahat_k_dot = kinematic_rate(p.robot, p.Gamma_k, q, qr_d, (p.beta / p.alpha) * dx_dot + dx)
    J_hat_dot = jacobian_hat_dot(p.robot, q, qd, ahat_k, ahat_k_dot)
    qr_dd = reference_acceleration_inverse(LU, piv, xdd_d - p.alpha * dx_dot, J_hat_dot, qr_d)
    s = qd - qr_d
    Yd_star = Y_d(p.robot, q, qd, qr_d, qr_dd - p.lambda_c * s)
    u[:] = matvec(Yd_star, ahat_d)
    theta_next[:p_d] = dynamic_update(ahat_d, p.Gamma_d, Yd_star, s, h)
    ahat_k_next, projected = project_rate(p.robot, p.projection, q, ahat_k, ahat_k_dot, h)
    theta_next[p_d:] = ahat_k_next
    write_diagnostics(diag, dx, dx_dot, s, det, restored | projected)
    return finite_status(u, theta_next)


register_law(EstimatedInertia, kernel)


def make_params(model, *, lambda_c, alpha, beta, Gamma_d, Gamma_k,
                projection=None) -> EstimatedInertia:
    """The estimated-inertia law's parameters for ``model``."""
    return EstimatedInertia(
        model.token,
        checks.positive("lambda_c", lambda_c),
        checks.positive("alpha", alpha),
        checks.unit_interval("beta", beta),
        checks.gain("Gamma_d", Gamma_d, model.n_ad, semi=True),
        checks.gain("Gamma_k", Gamma_k, model.n_ak, semi=True),
        checks.projection(model, projection),
    )


SPEC = LawSpec(
    name="estimated_inertia",
    title="Controller I with estimated-inertia feedback",
    equations="(6), (7), (8), (13), (21), (22)",
    command="torque",
    make_params=make_params,
    gains=("lambda_c", "alpha", "beta", "Gamma_d", "Gamma_k", "projection"),
)
