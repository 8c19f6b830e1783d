"""Adaptive transpose-Jacobian baseline (Cheah et al. 2006, as the paper's Sec. V runs it).

    qr_d, qr_dd, s as in Controller I (6), (7), (8)
    tau = -J_hat^T K J_hat s + Y_d(q, qd, qr_d, qr_dd) ahat_d
    ahat_d' = -Gamma_d Y_d^T(q, qd, qr_d, qr_dd) s                    (12)
    ahat_k' = Gamma_k Y_k^T(q, qd) [(beta/alpha) dx' + dx]

K is a task-space gain (N.s/m); the feedback is "approximate transpose-Jacobian" because
J_hat^T K J_hat s = J_hat^T K (J_hat qd - J_hat qr_d), a task-space PD seen through J_hat.
"""

from __future__ import annotations

from controller._jit import jit
from controller.laws import gains
from controller.laws.base import register_law
from controller.laws.common import singular_step
from controller.laws.linalg import matvec, rmatvec
from controller.laws.reference import inverse_reference
from controller.laws.spec import LawSpec
from controller.laws.update import finish_torque
from controller.robots.base import Y_d

GAINS = (gains.restate(gains.GAINS["K"], unit="N.s/m", meaning="task-space feedback gain of "
                       "tau = -J_hat^T K J_hat s"),
         *gains.select("alpha", "beta", "Gamma_d"),
         gains.restate(gains.GAINS["Gamma_k"], meaning="kinematic adaptation gain of "
                       "ahat_k' = Gamma_k Y_k^T(q, qd) [(beta/alpha) dx' + dx]"),
         gains.GAINS["projection"])
TransposeJacobian = gains.parameters_type("TransposeJacobian", GAINS, __name__,
                                          "Parameters of the transpose-Jacobian baseline.")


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


SPEC = LawSpec(
    name="transpose_jacobian",
    title="Adaptive transpose-Jacobian baseline (Cheah et al. 2006)",
    equations="(6), (7), (8), (12); tau = -J_hat^T K J_hat s + Y_d ahat_d",
    command="torque",
    params_type=TransposeJacobian,
    gains=GAINS,
)
