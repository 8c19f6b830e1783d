"""Adaptive Controller II (paper appendix): the mixed reference (a8) and the adaptation (a10).

    qr_d = J_hat^-1 xd_d - alpha J_hat^T dx                           (a8)
    s = qd - qr_d,  tau = -K s + Y_d(q, qd, qr_d, qr_dd) ahat_d       (8), (11)
    ahat_d' = -Gamma_d Y_d^T s,  ahat_k' = Gamma_k Y_k^T(q, qd) dx    (12), (a10)
"""

from __future__ import annotations

from controller._jit import jit
from controller.laws.kernels.common import singular_step
from controller.laws.kernels.linalg import matvec
from controller.laws.kernels.reference import mixed_reference
from controller.laws.kernels.update import finish_torque
from controller.robots.kernels import Y_d


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of Controller II; see the module docstring. Returns the status code."""
    p_d = p.Gamma_d.shape[0]
    ref = mixed_reference(p.robot, p.projection, p.null_space, p.alpha, p.Gamma_k,
                          theta[p_d:], y, r, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd)
    u[:] = -matvec(p.K, ref.s) + matvec(Yd, ahat_d)                           # (11)
    return finish_torque(p, ref, ahat_d, Yd, h, u, theta_next, diag)           # (12), (a10)
