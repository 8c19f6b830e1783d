"""Adaptive Controller II (paper Sec. III-B): eqs. (a8), (11), (12), (a10).

    qr_d  = J_hat^-1 xd_d - alpha J_hat^T dx                          (a8)
    qr_dd = d/dt of (a8) = J_hat^-1 (xdd_d - J_hat' J_hat^-1 xd_d)
            - alpha (J_hat'^T dx + J_hat^T dx')
    s     = qd - qr_d                                                 (8)
    tau   = -K s + Y_d(q, qd, qr_d, qr_dd) ahat_d                     (11)
    ahat_d' = -Gamma_d Y_d^T(q, qd, qr_d, qr_dd) s                    (12)
    ahat_k' = Gamma_k Y_k^T(q, qd) dx                                 (a10)

The closed loop is dx' = -alpha J_hat J_hat^T dx - Y_k(q, qd) Delta a_k + J_hat s (a9):
the task-space gain is alpha J_hat J_hat^T, which is why the paper lowers alpha to 1.5.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller._jit import jit
from controller.laws import checks
from controller.laws.base import LawSpec, Projection, register_law
from controller.laws.common import (
    dynamic_update, factor_jacobian, finite_status, jacobian_hat_dot, kinematic_rate,
    measurement, reference, reference_acceleration_mixed, reference_velocity_mixed,
    singular_step, write_diagnostics,
)
from controller.laws.linalg import matvec
from controller.laws.projection import project_rate, restore
from controller.robots.base import Y_d


class Controller2(NamedTuple):
    """Parameters of Adaptive Controller II (as :class:`Controller1` without beta)."""

    robot: tuple
    K: np.ndarray
    alpha: float
    Gamma_d: np.ndarray
    Gamma_k: np.ndarray
    projection: Projection


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of Controller II; see the module docstring. Returns the status code."""
    q, qd, x, xd = measurement(y)
    x_d, xd_d, xdd_d = reference(r)
    p_d = p.Gamma_d.shape[0]
    ahat_d = theta[:p_d]
    ahat_k, restored = restore(p.robot, p.projection, q, theta[p_d:])
    dx, dx_dot = x - x_d, xd - xd_d
    J_hat, LU, piv, det, singular = factor_jacobian(p.robot, q, ahat_k)
    if singular:
        return singular_step(u, theta, theta_next, diag, dx, dx_dot, det)
    qr_d = reference_velocity_mixed(LU, piv, J_hat, xd_d, dx, p.alpha)
    ahat_k_dot = kinematic_rate(p.robot, p.Gamma_k, q, qd, dx)
    J_hat_dot = jacobian_hat_dot(p.robot, q, qd, ahat_k, ahat_k_dot)
    qr_dd = reference_acceleration_mixed(LU, piv, J_hat, J_hat_dot, xd_d, xdd_d, dx, dx_dot,
                                         p.alpha)
    s = qd - qr_d
    Yd = Y_d(p.robot, q, qd, qr_d, qr_dd)
    u[:] = -matvec(p.K, s) + matvec(Yd, ahat_d)
    theta_next[:p_d] = dynamic_update(ahat_d, p.Gamma_d, Yd, s, h)
    ahat_k_next, projected = project_rate(p.robot, p.projection, q, ahat_k, ahat_k_dot, h)
    theta_next[p_d:] = ahat_k_next
    write_diagnostics(diag, dx, dx_dot, s, det, restored | projected)
    return finite_status(u, theta_next)


register_law(Controller2, kernel)


def make_params(model, *, K, alpha, Gamma_d, Gamma_k, projection=None) -> Controller2:
    """Controller II's parameters for ``model``; scalar gains mean multiples of I."""
    return Controller2(
        model.token,
        checks.gain("K", K, model.n),
        checks.positive("alpha", alpha),
        checks.gain("Gamma_d", Gamma_d, model.n_ad, semi=True),
        checks.gain("Gamma_k", Gamma_k, model.n_ak, semi=True),
        checks.projection(model, projection),
    )


SPEC = LawSpec(
    name="controller2",
    title="Adaptive Controller II",
    equations="(a8), (8), (11), (12), (a10)",
    command="torque",
    make_params=make_params,
    gains=("K", "alpha", "Gamma_d", "Gamma_k", "projection"),
)
