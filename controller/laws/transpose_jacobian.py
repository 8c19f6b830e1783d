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
from controller.laws.common import singular_step
from controller.laws.linalg import matvec, rmatvec
from controller.laws.reference import inverse_reference
from controller.laws.update import finish_torque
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
    p_d = p.Gamma_d.shape[0]
    ref = inverse_reference(p.robot, p.projection, p.alpha, p.beta, p.Gamma_k, theta[p_d:], y,
                            r, True, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd)
    u[:] = -rmatvec(ref.J_hat, matvec(p.K, matvec(ref.J_hat, ref.s))) + matvec(Yd, ahat_d)
    return finish_torque(p, ref, ahat_d, Yd, h, u, theta_next, diag)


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
