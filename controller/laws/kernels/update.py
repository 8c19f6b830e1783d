"""The end of every step: the Euler updates of the estimates, projection, diagnostics.

The dynamic estimates follow ahat_d' = -Gamma_d Y_d^T s (eqs. 12 and 22, with the law's own
regressor); the kinematic ones the rate the :class:`~controller.laws.reference.Reference`
carries, (13) or (a10), through the optional projection of Remark 4.
"""

from __future__ import annotations

from controller._jit import jit
from controller.laws.kernels.common import dynamic_update, finite_status, write_diagnostics
from controller.laws.kernels.projection import project_rate


@jit
def finish_torque(p, ref, ahat_d, Yd, h, u, theta_next, diag):
    """theta_{k+1} = [ahat_d - h Gamma_d Y_d^T s, projected ahat_k + h ahat_k']; the status."""
    p_d = ahat_d.shape[0]
    theta_next[:p_d] = dynamic_update(ahat_d, p.Gamma_d, Yd, ref.s, h)
    ahat_k_next, projected = project_rate(p.robot, p.projection, ref.q, ref.ahat_k,
                                          ref.ahat_k_dot, h)
    theta_next[p_d:] = ahat_k_next
    write_diagnostics(diag, ref.dx, ref.dx_dot, ref.s, ref.det_J_hat, ref.restored | projected)
    return finite_status(u, theta_next)


@jit
def finish_kinematic(p, ref, h, u, theta_next, diag):
    """theta_{k+1} = projected ahat_k + h ahat_k' (the kinematic schemes); the status."""
    ahat_k_next, projected = project_rate(p.robot, p.projection, ref.q, ref.ahat_k,
                                          ref.ahat_k_dot, h)
    theta_next[:] = ahat_k_next
    write_diagnostics(diag, ref.dx, ref.dx_dot, ref.s, ref.det_J_hat, ref.restored | projected)
    return finite_status(u, theta_next)
