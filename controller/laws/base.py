"""What every control law shares: its step contract, its sizes and the types it works on.

A law is a pure step. Its *parameters* are a frozen NamedTuple (the robot's data and the
gains); its *state* is the parameter estimates theta = [ahat_d, ahat_k]; one step maps

    (params, theta_k, y_k, r_k, h) -> (u_k, theta_{k+1}, diag_k, status)

with, for n joints and a task of m components (m_pos positions, then 3 orientation rows)::

    y = [q (n), qd (n), x (nx), xd (m)]        joint encoders and the task-space sensor
    r = [x_d (nx), xd_d (m), xdd_d (m)]        the desired trajectory and its derivatives
    diag = [dx (m), dx' (m), s (n), det J_hat, projected]

where x holds the tip's position components, then its orientation as a unit quaternion
(w, x, y, z) when the task has one (nx = m_pos + 4), and xd their rates, then the tip's
angular velocity in the base frame. dx is x - x_d for the positions and, for the
orientation, the rotation vector of R(x) R(x_d)^T (base frame); dx' is xd - xd_d. h is the
sampling period (s). The adaptation laws are integrated by forward Euler over h, as a
digital controller would. ``u`` is a joint torque (N.m) or, for the kinematic-only schemes,
a joint-velocity command (rad/s). det J_hat is det J(q, ahat_k) for a square task, and
sqrt(det(J J^T)) for a redundant arm (m < n).

Nothing here compiles: the kernels are in :mod:`controller.laws.kernels` (numba, the
reference) and ``controller/native`` (C, what robocosim runs).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Step status codes returned by every kernel.
OK, NONFINITE, SINGULAR = 0, 1, 2
STATUS_NAMES = {OK: "ok", NONFINITE: "non-finite value", SINGULAR: "near-singular J_hat"}

#: Bits of the ``projected`` diagnostic: which part of the projection acted this step.
PROJECTED_BOX, PROJECTED_DET = 1, 2


class Sizes(NamedTuple):
    """n joints, m task components (m_pos positions + 3 if orientation), nx entries of x."""

    n: int
    m: int
    m_pos: int
    orient: int

    @property
    def nx(self) -> int:
        return self.m_pos + 4 * self.orient

    @property
    def ny(self) -> int:
        return 2 * self.n + self.nx + self.m

    @property
    def nr(self) -> int:
        return self.nx + 2 * self.m

    @property
    def ndiag(self) -> int:
        return 2 * self.m + self.n + 2


def sizes_of(robot) -> Sizes:
    """The sizes of a robot's data (:class:`~controller.robots.data.RobotData`) or model."""
    data = getattr(robot, "data", robot)
    return Sizes(int(data.n), int(data.m_pos + 3 * data.orient), int(data.m_pos),
                 int(data.orient))


def diag_fields(n: int, m: int | None = None) -> list[str]:
    """Names of the diagnostic vector's entries for n joints and m task components."""
    m = n if m is None else m
    return ([f"dx{i}" for i in range(1, m + 1)] + [f"dxd{i}" for i in range(1, m + 1)]
            + [f"s{i}" for i in range(1, n + 1)] + ["det_J_hat", "projected"])


class Projection(NamedTuple):
    """Optional parameter projection of Remark 4 on the kinematic estimates.

    Attributes
    ----------
    enabled : bool
        Off in the paper's scenarios.
    lower, upper : (p_k,) ndarray
        Box for ahat_k (use -inf/inf for an unbounded side).
    det_floor : float
        Smallest |det J_hat(q, ahat_k)| (sqrt(det(J J^T)) for a redundant arm) the
        adaptation may reach (units of det J).
    """

    enabled: bool
    lower: np.ndarray
    upper: np.ndarray
    det_floor: float


def no_projection(n_ak: int) -> Projection:
    return Projection(False, np.full(n_ak, -np.inf), np.full(n_ak, np.inf), 0.0)


#: Kinds of null-space term of a redundant arm.
NULL_DAMPING, NULL_POSTURE = 0, 1


class Redundancy(NamedTuple):
    """How a law uses a redundant arm's extra joints (n > m).

    qr_d = J^+ (xr_d - J nu) + nu, J^+ = J^T (J J^T + lambda^2 I)^-1 the damped right
    pseudo-inverse, with nu = 0 (``posture`` 0, "damping": qr_d has no self-motion, so the
    self-motion in qd is s's, which -K s damps) or nu = -k_null (q - q_posture) (``posture``
    1). lambda^2 = 0 while the scale-free measure r = sqrt(det(J J^T) / prod_i |J_i|^2) is at
    least ``floor``; below it lambda^2 = (damping (1 - r / floor))^2 trace(J J^T) / m.
    ``enabled`` is 0 for a square task (then J^+ = J^-1 and nothing here is used).
    """

    enabled: int
    posture: int
    k_null: float
    q_posture: np.ndarray
    floor: float
    damping: float


def no_redundancy(n: int) -> Redundancy:
    return Redundancy(0, NULL_DAMPING, 0.0, np.zeros(n), 0.01, 0.05)


class Estimates(NamedTuple):
    """Parameter estimates: ahat_d (p_d,) and ahat_k (p_k,)."""

    ahat_d: np.ndarray
    ahat_k: np.ndarray

    def pack(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.ahat_d, float), np.asarray(self.ahat_k, float)])


class Diagnostics(NamedTuple):
    dx: np.ndarray
    dx_dot: np.ndarray
    s: np.ndarray
    det_J_hat: float
    projected: int


class StepResult(NamedTuple):
    """One law step: the command, the next estimates, what happened, and the status."""

    command: np.ndarray
    state: Estimates
    diagnostics: Diagnostics
    status: int
