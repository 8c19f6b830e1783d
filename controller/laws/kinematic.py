"""Kinematic-only schemes for robots with a joint-velocity interface (paper Remark 3).

An industrial robot's own servo tracks a joint-velocity command; the law only designs that
command, u = qr_d, and adapts the kinematic estimates. The state theta is ahat_k alone.

    velocity_controller1:  qr_d from (6),  ahat_k' = Gamma_k Y_k^T(q, qr_d) [(beta/alpha) dx' + dx]  (13)
    velocity_controller2:  qr_d from (a8), ahat_k' = Gamma_k Y_k^T(q, qd) dx                       (a10)

s = qd - qr_d is the servo's velocity-tracking error; the theorems need it square-integrable
and bounded, which a fast servo gives.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller._jit import jit
from controller.laws import checks
from controller.laws.base import LawSpec, Projection, register_law
from controller.laws.common import (
    factor_jacobian, finite_status, kinematic_rate, measurement, reference,
    reference_velocity_inverse, reference_velocity_mixed, singular_step, write_diagnostics,
)
from controller.laws.projection import project_rate, restore


class VelocityController1(NamedTuple):
    """Parameters of the kinematic scheme (6) + (13)."""

    robot: tuple
    alpha: float
    beta: float
    Gamma_k: np.ndarray
    projection: Projection


class VelocityController2(NamedTuple):
    """Parameters of the kinematic scheme (a8) + (a10)."""

    robot: tuple
    alpha: float
    Gamma_k: np.ndarray
    projection: Projection


@jit
def kernel1(p, theta, y, r, h, u, theta_next, diag):
    """qr_d (6) as the joint-velocity command, ahat_k by (13)."""
    q, qd, x, xd = measurement(y)
    x_d, xd_d, xdd_d = reference(r)
    ahat_k, restored = restore(p.robot, p.projection, q, theta)
    dx, dx_dot = x - x_d, xd - xd_d
    J_hat, LU, piv, det, singular = factor_jacobian(p.robot, q, ahat_k)
    if singular:
        return singular_step(u, theta, theta_next, diag, dx, dx_dot, det)
    qr_d = reference_velocity_inverse(LU, piv, xd_d, dx, p.alpha)
    rate = kinematic_rate(p.robot, p.Gamma_k, q, qr_d, (p.beta / p.alpha) * dx_dot + dx)
    u[:] = qr_d
    theta_next[:], projected = project_rate(p.robot, p.projection, q, ahat_k, rate, h)
    write_diagnostics(diag, dx, dx_dot, qd - qr_d, det, restored | projected)
    return finite_status(u, theta_next)


@jit
def kernel2(p, theta, y, r, h, u, theta_next, diag):
    """qr_d (a8) as the joint-velocity command, ahat_k by (a10)."""
    q, qd, x, xd = measurement(y)
    x_d, xd_d, xdd_d = reference(r)
    ahat_k, restored = restore(p.robot, p.projection, q, theta)
    dx, dx_dot = x - x_d, xd - xd_d
    J_hat, LU, piv, det, singular = factor_jacobian(p.robot, q, ahat_k)
    if singular:
        return singular_step(u, theta, theta_next, diag, dx, dx_dot, det)
    qr_d = reference_velocity_mixed(LU, piv, J_hat, xd_d, dx, p.alpha)
    rate = kinematic_rate(p.robot, p.Gamma_k, q, qd, dx)
    u[:] = qr_d
    theta_next[:], projected = project_rate(p.robot, p.projection, q, ahat_k, rate, h)
    write_diagnostics(diag, dx, dx_dot, qd - qr_d, det, restored | projected)
    return finite_status(u, theta_next)


register_law(VelocityController1, kernel1)
register_law(VelocityController2, kernel2)


def make_params1(model, *, alpha, beta, Gamma_k, projection=None) -> VelocityController1:
    return VelocityController1(
        model.token,
        checks.positive("alpha", alpha),
        checks.unit_interval("beta", beta),
        checks.gain("Gamma_k", Gamma_k, model.n_ak, semi=True),
        checks.projection(model, projection),
    )


def make_params2(model, *, alpha, Gamma_k, projection=None) -> VelocityController2:
    return VelocityController2(
        model.token,
        checks.positive("alpha", alpha),
        checks.gain("Gamma_k", Gamma_k, model.n_ak, semi=True),
        checks.projection(model, projection),
    )


SPEC1 = LawSpec(
    name="velocity_controller1",
    title="Kinematic scheme (6) + (13) on a joint-velocity servo",
    equations="(6), (13); Remark 3",
    command="velocity",
    make_params=make_params1,
    gains=("alpha", "beta", "Gamma_k", "projection"),
    adapts_dynamics=False,
)

SPEC2 = LawSpec(
    name="velocity_controller2",
    title="Kinematic scheme (a8) + (a10) on a joint-velocity servo",
    equations="(a8), (a10); Remark 3",
    command="velocity",
    make_params=make_params2,
    gains=("alpha", "Gamma_k", "projection"),
    adapts_dynamics=False,
)
