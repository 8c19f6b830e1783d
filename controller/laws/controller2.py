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

from controller._jit import jit
from controller.laws import gains
from controller.laws.base import register_law
from controller.laws.common import singular_step
from controller.laws.linalg import matvec
from controller.laws.reference import mixed_reference
from controller.laws.spec import LawSpec
from controller.laws.update import finish_torque
from controller.robots.base import Y_d

GAINS = gains.select("K", "alpha", "Gamma_d", "Gamma_k", "projection")
Controller2 = gains.parameters_type("Controller2", GAINS, __name__,
                                    "Parameters of Adaptive Controller II.")


@jit
def kernel(p, theta, y, r, h, u, theta_next, diag):
    """One step of Controller II; see the module docstring. Returns the status code."""
    p_d = p.Gamma_d.shape[0]
    ref = mixed_reference(p.robot, p.projection, p.alpha, p.Gamma_k, theta[p_d:], y, r, True)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    ahat_d = theta[:p_d]
    Yd = Y_d(p.robot, ref.q, ref.qd, ref.qr_d, ref.qr_dd)
    u[:] = -matvec(p.K, ref.s) + matvec(Yd, ahat_d)                           # (11)
    return finish_torque(p, ref, ahat_d, Yd, h, u, theta_next, diag)           # (12), (a10)


register_law(Controller2, kernel)


SPEC = LawSpec(
    name="controller2",
    title="Adaptive Controller II",
    equations="(a8), (8), (11), (12), (a10)",
    command="torque",
    params_type=Controller2,
    gains=GAINS,
)
