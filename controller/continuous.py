"""The continuous-time closed loop: a law and a robot model inside one ODE.

The paper's theorems are statements about continuous time. This module integrates

    M(q) qdd + C(q, qd) qd + g(q) = u(t)          (true parameters)
    theta' = rate of the law's adaptation          (the same kernel the master uses)

with scipy's ``solve_ivp`` at tight tolerances, the law evaluated at every right-hand-side
call (no sampling, no hold). The adaptation rate is read from the kernel with h = 1:
theta_next - theta = h * theta' exactly in exact arithmetic. Joint-velocity laws
(``command == "velocity"``) drive an ideal velocity source, qd = u.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
from scipy.integrate import solve_ivp

from controller.laws.base import sizes_of
from controller.laws.kernels import law_step
from controller.robots import kernels
from controller.robots.physical import mu


@dataclass(frozen=True)
class ContinuousRun:
    """Samples of a continuous-time run (rows are times).

    t (N,); q, qd, s, u (N, n); x (N, nx); dx, dx_dot (N, m); theta (N, p); det_J_hat
    (N,); status (N,).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    theta: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    dx_dot: np.ndarray
    s: np.ndarray
    u: np.ndarray
    det_J_hat: np.ndarray
    status: np.ndarray


class _Loop:
    """Right-hand side of the closed loop; also evaluates the law's outputs at a state."""

    def __init__(self, model, params, trajectory, physical, velocity_mode, n_theta):
        self.model, self.params, self.trajectory = model, params, trajectory
        self.a_d, self.a_k = model.true_parameters(physical)
        values = model.physical_vector(physical)
        self.mu = mu(model.data, values)
        self.velocity_mode = velocity_mode
        self.sizes = sizes_of(model)
        self.u, self.theta_next = np.empty(model.n), np.empty(n_theta)
        self.diag = np.empty(self.sizes.ndiag)

    def split(self, z):
        n = self.model.n
        if self.velocity_mode:
            return z[:n], None, z[n:]
        return z[:n], z[n:2 * n], z[2 * n:]

    def law(self, t, q, qd, theta):
        q, qd = np.ascontiguousarray(q, float), np.ascontiguousarray(qd, float)
        x, xd = kernels.sensor(self.model.data, self.mu, q, qd)
        y = np.concatenate([q, qd, x, xd])
        r = self.trajectory.sample(t)[0]
        status = law_step(self.params, theta, y, r, 1.0, self.u, self.theta_next, self.diag)
        return status, x

    def velocity_fixed_point(self, t, q, theta):
        """qd = u(q, qd, ...) for a velocity source: iterate, the law depends on qd only
        through dx' and the regressors, and converges in a few passes for small gains."""
        qd = np.zeros(self.model.n)
        for _ in range(50):
            self.law(t, q, qd, theta)
            if np.allclose(self.u, qd, rtol=1e-13, atol=1e-13):
                break
            qd = self.u.copy()
        return self.u.copy()

    def __call__(self, t, z):
        q, qd, theta = self.split(z)
        if self.velocity_mode:
            qd = self.velocity_fixed_point(t, q, theta)
            return np.concatenate([qd, self.theta_next - theta])
        self.law(t, q, qd, theta)
        model = self.model
        M = model.inertia(q, self.a_d)
        rhs = self.u - model.coriolis(q, qd, self.a_d) @ qd - model.gravity(q, self.a_d)
        return np.concatenate([qd, np.linalg.solve(M, rhs), self.theta_next - theta])


def simulate(model, spec, params, theta0, q0, qd0, trajectory, t_end, *,
             physical: Mapping[str, float] | None = None, t_eval=None,
             rtol: float = 1e-10, atol: float = 1e-12, method: str = "DOP853") -> ContinuousRun:
    """Integrate the continuous-time closed loop of ``spec``'s law on ``model``.

    Parameters
    ----------
    model : RobotModel
    spec : LawSpec
        Gives the command kind (torque or velocity).
    params : NamedTuple
        The law's parameters (``spec.make_params(model, ...)``).
    theta0 : (p,) array_like
        Initial estimates [ahat_d, ahat_k] (ahat_k alone for velocity laws).
    q0, qd0 : (n,) array_like
        Initial joint state (rad, rad/s); ``qd0`` is ignored for velocity laws.
    trajectory : object with ``sample(t) -> (N, nx + 2m)``
    t_end : float
        Final time (s).
    physical : mapping, optional
        The plant's physical parameters (defaults of ``model`` otherwise).
    """
    velocity_mode = spec.command == "velocity"
    theta0 = np.asarray(theta0, dtype=float)
    loop = _Loop(model, params, trajectory, physical, velocity_mode, theta0.size)
    parts = [np.asarray(q0, float)] + ([] if velocity_mode else [np.asarray(qd0, float)])
    z0 = np.concatenate(parts + [theta0])
    sol = solve_ivp(loop, (0.0, t_end), z0, method=method, rtol=rtol, atol=atol,
                    t_eval=t_eval, dense_output=False)
    if not sol.success:
        raise RuntimeError(f"continuous closed loop: solve_ivp failed at t={sol.t[-1]:.4g} s: "
                           f"{sol.message}")
    return _samples(loop, sol.t, sol.y.T)


def _samples(loop, t, Z) -> ContinuousRun:
    n, m = loop.model.n, loop.sizes.m
    rows = {k: [] for k in ("q", "qd", "theta", "x", "dx", "dx_dot", "s", "u", "det", "st")}
    for ti, z in zip(t, Z):
        q, qd, theta = loop.split(z)
        if loop.velocity_mode:
            qd = loop.velocity_fixed_point(ti, q, theta)
        status, x = loop.law(ti, q, qd, theta)
        for key, val in (("q", q), ("qd", qd), ("theta", theta), ("x", x),
                         ("dx", loop.diag[:m]), ("dx_dot", loop.diag[m:2 * m]),
                         ("s", loop.diag[2 * m:2 * m + n]), ("u", loop.u),
                         ("det", loop.diag[2 * m + n]), ("st", status)):
            rows[key].append(np.copy(val))
    a = {k: np.array(v) for k, v in rows.items()}
    return ContinuousRun(t, a["q"], a["qd"], a["theta"], a["x"], a["dx"], a["dx_dot"], a["s"],
                         a["u"], a["det"], a["st"])
