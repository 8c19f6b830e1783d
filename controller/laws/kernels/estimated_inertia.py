"""Controller I with estimated-inertia feedback (paper Sec. III-B, eqs. 21-22).

K s is replaced by lambda_c M_hat(q) s inside the regressor: tau = Y_d(q, qd, qr_d,
qr_dd - lambda_c s) ahat_d, adapted with that regressor (22). With exact parameters the
sliding vector obeys s' = -lambda_c s (Theorem 3).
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
    """One step of the estimated-inertia law; see the module docstring."""
    p_d = p.Gamma_d.shape[0]
    ref = inverse_reference(p.robot, p.projection, p.null_space, p.alpha, p.beta, p.Gamma_k,
                            theta[p_d:], y, r, False, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd_star = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd - p.lambda_c * ref.s)
    u[:] = matvec(Yd_star, ahat_d)                                  # (11) with K = (21)
    return finish_torque(p, ref, ahat_d, Yd_star, h, u, theta_next, diag)   # (22), (13)
