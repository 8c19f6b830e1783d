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

from controller._jit import jit
from controller.laws import gains
from controller.laws.base import register_law
from controller.laws.common import singular_step
from controller.laws.linalg import matvec
from controller.laws.reference import inverse_reference
from controller.laws.spec import LawSpec
from controller.laws.update import finish_torque
from controller.robots.base import Y_d

GAINS = gains.select("lambda_c", "alpha", "beta", "Gamma_d", "Gamma_k", "projection")
EstimatedInertia = gains.parameters_type(
    "EstimatedInertia", GAINS, __name__,
    "Parameters of the estimated-inertia variant (lambda_c in 1/s replaces K).")


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of the estimated-inertia law; see the module docstring."""
    p_d = p.Gamma_d.shape[0]
    ref = inverse_reference(p.robot, p.projection, p.alpha, p.beta, p.Gamma_k, theta[p_d:], y,
                            r, False, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd_star = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd - p.lambda_c * ref.s)
    u[:] = matvec(Yd_star, ahat_d)                                  # (11) with K = (21)
    return finish_torque(p, ref, ahat_d, Yd_star, h, u, theta_next, diag)   # (22), (13)


register_law(EstimatedInertia, kernel)


SPEC = LawSpec(
    name="estimated_inertia",
    title="Controller I with estimated-inertia feedback",
    equations="(6), (7), (8), (13), (21), (22)",
    command="torque",
    params_type=EstimatedInertia,
    gains=GAINS,
)
