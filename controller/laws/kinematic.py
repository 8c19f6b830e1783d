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
from controller.laws import gains
from controller.laws.base import register_law
from controller.laws.common import singular_step
from controller.laws.reference import inverse_reference, mixed_reference
from controller.laws.spec import LawSpec
from controller.laws.update import finish_kinematic

GAINS1 = gains.select("alpha", "beta", "Gamma_k", "projection")
GAINS2 = gains.select("alpha", "Gamma_k", "projection")
VelocityController1 = gains.parameters_type(
    "VelocityController1", GAINS1, __name__, "Parameters of the kinematic scheme (6) + (13).")
VelocityController2 = gains.parameters_type(
    "VelocityController2", GAINS2, __name__, "Parameters of the kinematic scheme (a8) + (a10).")


@jit
def kernel1(p, theta, y, r, h, u, theta_next, diag):
    """qr_d (6) as the joint-velocity command, ahat_k by (13)."""
    ref = inverse_reference(p.robot, p.projection, p.alpha, p.beta, p.Gamma_k, theta, y, r,
                            False, False)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    u[:] = ref.qr_d
    return finish_kinematic(p, ref, h, u, theta_next, diag)


@jit
def kernel2(p, theta, y, r, h, u, theta_next, diag):
    """qr_d (a8) as the joint-velocity command, ahat_k by (a10)."""
    ref = mixed_reference(p.robot, p.projection, p.alpha, p.Gamma_k, theta, y, r, False)
    if ref.singular:
        return singular_step(u, theta, theta_next, diag, ref)
    u[:] = ref.qr_d
    return finish_kinematic(p, ref, h, u, theta_next, diag)


register_law(VelocityController1, kernel1)
register_law(VelocityController2, kernel2)


SPEC1 = LawSpec(
    name="velocity_controller1",
    title="Kinematic scheme (6) + (13) on a joint-velocity servo",
    equations="(6), (13); Remark 3",
    command="velocity",
    params_type=VelocityController1,
    gains=GAINS1,
    adapts_dynamics=False,
)

SPEC2 = LawSpec(
    name="velocity_controller2",
    title="Kinematic scheme (a8) + (a10) on a joint-velocity servo",
    equations="(a8), (a10); Remark 3",
    command="velocity",
    params_type=VelocityController2,
    gains=GAINS2,
    adapts_dynamics=False,
)
