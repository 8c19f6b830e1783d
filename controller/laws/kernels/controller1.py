"""Adaptive Controller I (paper Sec. III-A): inverse-Jacobian feedback, eqs. (6)-(13).

    qr_d  = J_hat^-1 (xd_d - alpha dx)                               (6)
    qr_dd = J_hat^-1 (xdd_d - alpha dx' - J_hat' qr_d)                (7)
    s     = qd - qr_d                                                 (8)
    tau   = -K s + Y_d(q, qd, qr_d, qr_dd) ahat_d                     (11)
    ahat_d' = -Gamma_d Y_d^T(q, qd, qr_d, qr_dd) s                    (12)
    ahat_k' = Gamma_k Y_k^T(q, qr_d) [(beta/alpha) dx' + dx]          (13)

with dx = x - x_d and dx' = xd - xd_d from the task-space sensor, and the analytic
J_hat' = dJ/dt(q, qd, ahat_k) + J(q, ahat_k'). A redundant arm uses the damped
pseudo-inverse and its null-space term for J_hat^-1 (:mod:`.redundancy`).
"""

from __future__ import annotations

from controller._jit import jit
from controller.laws.kernels.common import singular_step
from controller.laws.kernels.linalg import matvec
from controller.laws.kernels.reference import inverse_reference
from controller.laws.kernels.update import finish_torque
from controller.robots.kernels import Y_d


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of Controller I; see the module docstring. Returns the status code."""
    p_d = p.Gamma_d.shape[0]
    ref = inverse_reference(p.robot, p.projection, p.null_space, p.alpha, p.beta, p.Gamma_k,
                            theta[p_d:], y, r, False, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd)
    u[:] = -matvec(p.K, ref.s) + matvec(Yd, ahat_d)                           # (11)
    return finish_torque(p, ref, ahat_d, Yd, h, u, theta_next, diag)           # (12), (13)
