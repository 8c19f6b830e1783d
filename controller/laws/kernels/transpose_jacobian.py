"""The adaptive transpose-Jacobian baseline (Cheah et al. 2006), as the paper compares it.

tau = -J_hat^T K J_hat s + Y_d(q, qd, qr_d, qr_dd) ahat_d with the reference of Controller I
and the kinematic adaptation driven by qd: ahat_k' = Gamma_k Y_k^T(q, qd) [(beta/alpha) dx'
+ dx]. K is a task-space gain (m x m).

On a redundant arm (n > m) J_hat^T K J_hat has rank m: s in J_hat's null space is undamped,
and the self-motion drifts. There the law adds -D s, D = K_null - J_hat^T (J_hat K_null^-1
J_hat^T)^-1 J_hat (:func:`.redundancy.null_damping`): symmetric positive semidefinite, so it
adds -s^T D s <= 0 to the baseline's Lyapunov rate, and it damps exactly the directions
J_hat^T K J_hat leaves alone in K_null's metric (with K_null = kappa M and
K = kappa (J M^-1 J^T)^-1 the whole feedback is kappa M, Controller I's). K_null = 0 is the
published law; a square task has no such term.
"""

from __future__ import annotations

from controller._jit import jit
from controller.laws.kernels import redundancy
from controller.laws.kernels.common import singular_step
from controller.laws.kernels.linalg import matvec, rmatvec
from controller.laws.kernels.reference import square_task, inverse_reference
from controller.laws.kernels.update import finish_torque
from controller.robots.kernels import Y_d


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of the transpose-Jacobian baseline; see the module docstring."""
    p_d = p.Gamma_d.shape[0]
    ref = inverse_reference(p.robot, p.projection, p.null_space, p.alpha, p.beta, p.Gamma_k,
                            theta[p_d:], y, r, True, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd)
    task = rmatvec(ref.J_hat, matvec(p.K, matvec(ref.J_hat, ref.s)))
    if square_task(p.robot) or redundancy.is_zero(p.K_null):
        u[:] = -task + matvec(Yd, ahat_d)
    else:
        u[:] = -task - redundancy.null_damping(ref.J_hat, p.K_null, ref.s) + matvec(Yd, ahat_d)
    return finish_torque(p, ref, ahat_d, Yd, h, u, theta_next, diag)
