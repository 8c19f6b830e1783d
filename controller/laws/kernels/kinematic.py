"""Kinematic-only schemes for robots with a joint-velocity interface (paper Remark 3).

An industrial robot's own servo tracks a joint-velocity command; the law only designs that
command, u = qr_d, and adapts the kinematic estimates. The state theta is ahat_k alone.

    velocity_controller1:  qr_d from (6),  ahat_k' = Gamma_k Y_k^T(q, qr_d) [(beta/alpha) dx' + dx]  (13)
    velocity_controller2:  qr_d from (a8), ahat_k' = Gamma_k Y_k^T(q, qd) dx                       (a10)

s = qd - qr_d is the servo's velocity-tracking error; the theorems need it square-integrable
and bounded, which a fast servo gives.
"""

from __future__ import annotations

from controller._jit import jit
from controller.laws.kernels.common import singular_step
from controller.laws.kernels.reference import inverse_reference, mixed_reference
from controller.laws.kernels.update import finish_kinematic


@jit
def kernel1(p, theta, y, r, h, u, theta_next, diag):
    """qr_d (6) as the joint-velocity command, ahat_k by (13)."""
    ref = inverse_reference(p.robot, p.projection, p.null_space, p.alpha, p.beta, p.Gamma_k,
                            theta, y, r, False, False)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    u[:] = ref.qr_d
    return finish_kinematic(p, ref, h, u, theta_next, diag)


@jit
def kernel2(p, theta, y, r, h, u, theta_next, diag):
    """qr_d (a8) as the joint-velocity command, ahat_k by (a10)."""
    ref = mixed_reference(p.robot, p.projection, p.null_space, p.alpha, p.Gamma_k, theta, y,
                          r, False)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    u[:] = ref.qr_d
    return finish_kinematic(p, ref, h, u, theta_next, diag)
