"""An independent reference of Controller I and the transpose-Jacobian baseline.

Written from the paper's equations (6)-(13) and the plant of docs/plant.md in plain numpy,
sharing nothing with ``controller/``: its own J, dJ/dt, Y_k and Y_d, its own reference
velocity and acceleration, its own update. It drives the plant's Python twin
(``fmus.twin.Planar2RTwin``) the way docs/step-contract.md says: y_k sampled at t_k, the law
on (y_k, r_k), u_k held over the step, the estimates advanced by forward Euler over h.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fmus.twin import Planar2RTwin


def jacobian(q, a_k):
    """J(q) of docs/plant.md for kinematic parameters a_k = [l1, l2 + lt cos q0, lt sin q0]."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    col2 = np.array([-a_k[1] * s12 - a_k[2] * c12, a_k[1] * c12 - a_k[2] * s12])
    return np.column_stack([np.array([-a_k[0] * s1, a_k[0] * c1]) + col2, col2])


def jacobian_dot(q, qd, a_k):
    """d/dt J(q(t)) at fixed a_k."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    w12 = qd[0] + qd[1]
    col2 = w12 * np.array([-a_k[1] * c12 + a_k[2] * s12, -a_k[1] * s12 - a_k[2] * c12])
    return np.column_stack([qd[0] * np.array([-a_k[0] * c1, -a_k[0] * s1]) + col2, col2])


def Y_k(q, xi):
    """J(q) xi = Y_k(q, xi) a_k (Property 1)."""
    c1, s1 = math.cos(q[0]), math.sin(q[0])
    c12, s12 = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    xi12 = xi[0] + xi[1]
    return np.array([[-s1 * xi[0], -s12 * xi12, -c12 * xi12],
                     [c1 * xi[0], c12 * xi12, -s12 * xi12]])


def Y_d(q, qd, z, zd):
    """M zd + C(q, qd) z = Y_d(q, qd, z, zd) a_d, a_d = [A3, A4, A1, A2] (Property 4)."""
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    w12 = qd[0] + qd[1]
    return np.array([
        [2 * c2 * zd[0] + c2 * zd[1] - s2 * qd[1] * z[0] - s2 * w12 * z[1],
         2 * s2 * zd[0] + s2 * zd[1] + c2 * qd[1] * z[0] + c2 * w12 * z[1], zd[0], zd[1]],
        [c2 * zd[0] + s2 * qd[0] * z[0], s2 * zd[0] - c2 * qd[0] * z[0], 0.0, zd[0] + zd[1]],
    ])


@dataclass(frozen=True)
class Gains:
    K: float
    alpha: float
    beta: float
    Gamma_d: float
    Gamma_k: float


def law_step(gains: Gains, a_d, a_k, y, r, h, transpose: bool):
    """One step: the torque u_k and the next estimates (a_d, a_k).

    Controller I (transpose=False): eqs. (6), (7), (8), (11), (12), (13). The baseline
    (transpose=True): the same reference, tau = -J_hat^T K J_hat s + Y_d a_d, and the
    kinematic rate with Y_k(q, qd) in place of Y_k(q, qr_d).
    """
    q, qd, x, xd = y[0:2], y[2:4], y[4:6], y[6:8]
    x_d, xd_d, xdd_d = r[0:2], r[2:4], r[4:6]
    g = gains
    dx, dxd = x - x_d, xd - xd_d
    J_hat = jacobian(q, a_k)
    qr_d = np.linalg.solve(J_hat, xd_d - g.alpha * dx)                        # (6)
    a_k_dot = g.Gamma_k * Y_k(q, qd if transpose else qr_d).T @ (
        (g.beta / g.alpha) * dxd + dx)                                        # (13)
    J_hat_dot = jacobian_dot(q, qd, a_k) + jacobian(q, a_k_dot)
    qr_dd = np.linalg.solve(J_hat, xdd_d - g.alpha * dxd - J_hat_dot @ qr_d)  # (7)
    s = qd - qr_d                                                             # (8)
    Yd = Y_d(q, qd, qr_d, qr_dd)
    feedback = J_hat.T @ (g.K * (J_hat @ s)) if transpose else g.K * s
    tau = -feedback + Yd @ a_d                                                # (11)
    a_d_next = a_d - h * g.Gamma_d * (Yd.T @ s)                               # (12)
    return tau, a_d_next, a_k + h * a_k_dot


def circle(t):
    """The paper's x_d(t) = [1.6754 + 0.3 cos(pi t), 3.9950 + 0.3 sin(pi t)] and derivatives."""
    w, rho = math.pi, 0.3
    c, s = math.cos(w * t), math.sin(w * t)
    return np.array([1.6754 + rho * c, 3.9950 + rho * s, -rho * w * s, rho * w * c,
                     -rho * w * w * c, -rho * w * w * s])


def run(gains: Gains, transpose: bool, duration: float, h: float = 0.005):
    """The paper's Sec. V run: times (N+1,), task positions (N+1, 2), errors (N+1,)."""
    plant = Planar2RTwin()
    a_d, a_k = np.zeros(4), np.array([4.0, 5.0, 2.0])
    steps = int(round(duration / h))
    t = np.arange(steps + 1) * h
    x, err = np.empty((steps + 1, 2)), np.empty(steps + 1)
    for k in range(steps + 1):
        y, r = plant.outputs(), circle(t[k])
        x[k], err[k] = y[4:6], np.hypot(*(y[4:6] - r[0:2]))
        if k == steps:
            break
        tau, a_d, a_k = law_step(gains, a_d, a_k, y, r, h, transpose)
        plant.set_inputs(tau=tau)
        plant.do_step(t[k], h)
    return t, x, err


PAPER_GAINS = Gains(K=30.0, alpha=10.0, beta=0.5, Gamma_d=200.0, Gamma_k=300.0)
