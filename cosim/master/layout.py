"""The record row and the per-run constants of one communication step (no compiled code).

A record row is [step, t, y (ny), r (nr), u (n), theta (p), diag (ndiag), status] with the
sizes of :class:`controller.laws.base.Sizes`: y = [q, qd, x, xd], r = [x_d, xd_d, xdd_d],
diag = [dx, dx', s, det J_hat, projected]. The status is the law's (0 ok, 1 non-finite,
2 near-singular J_hat) or one of the master's divergence limits below; a command that fails
any check is never sent to the plant.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller.laws.base import Sizes

TASK_ERROR_LIMIT, NONFINITE_OUTPUT, JOINT_SPEED_LIMIT, COMMAND_LIMIT = 3, 4, 5, 6
STATUS_NAMES = {0: "ok", 1: "non-finite command or estimate", 2: "near-singular J_hat",
                TASK_ERROR_LIMIT: "|x - x_d| beyond limits.max_task_error_m",
                NONFINITE_OUTPUT: "non-finite plant output",
                JOINT_SPEED_LIMIT: "a joint speed beyond limits.max_joint_speed_rad_s",
                COMMAND_LIMIT: "a command beyond limits.max_abs_command"}


class Layout(NamedTuple):
    """Column offsets of a record row, and the sizes they come from."""

    y: int
    r: int
    u: int
    theta: int
    diag: int
    status: int
    n: int
    m: int
    m_pos: int
    nx: int

    @property
    def x(self) -> int:
        """Offset of x within the row."""
        return self.y + 2 * self.n

    @property
    def width(self) -> int:
        return self.status + 1


def layout(sizes: Sizes, n_theta: int) -> Layout:
    """Offsets for the sizes of a robot and n_theta estimates."""
    y = 2
    r = y + sizes.ny
    u = r + sizes.nr
    theta = u + sizes.n
    diag = theta + n_theta
    return Layout(y, r, u, theta, diag, diag + sizes.ndiag, sizes.n, sizes.m, sizes.m_pos,
                  sizes.nx)


def conversions(y_scale, y_offset, u_scale, u_offset, max_task_error: float,
                max_joint_speed: float, max_command: float) -> np.ndarray:
    """The fixed per-run constants of a cycle in one array: [y_scale (ny), y_offset (ny),
    u_scale (n), u_offset (n), max |dx| over the position rows (m), max |qd_i| (rad/s or
    m/s), max |u_i| (N.m, N or rad/s)]."""
    return np.concatenate([y_scale, y_offset, u_scale, u_offset,
                           [max_task_error, max_joint_speed, max_command]]).astype(float)


QUATERNION = ("qw", "qx", "qy", "qz")
OMEGA = ("wx", "wy", "wz")


def task_names(sizes: Sizes) -> dict[str, list[str]]:
    """Column names of the task-space signals: x, xd (the sensor), x_d, xd_d, xdd_d (the
    reference), dx, dxd (the errors). Position rows are numbered (x1, x2, ...); an
    orientation adds the quaternion (qw, qx, qy, qz) to x and the angular velocity (wx, wy,
    wz) to xd, with _d for the reference."""
    pos = range(1, sizes.m_pos + 1)
    quat = list(QUATERNION) if sizes.orient else []
    omega = list(OMEGA) if sizes.orient else []
    return {
        "x": [f"x{i}" for i in pos] + quat,
        "xd": [f"xd{i}" for i in pos] + omega,
        "x_d": [f"x_d{i}" for i in pos] + [f"{c}_d" for c in quat],
        "xd_d": [f"xd_d{i}" for i in pos] + [f"{c}_d" for c in omega],
        "xdd_d": [f"xdd_d{i}" for i in pos] + [f"{c}dot_d" for c in omega],
        "dx": [f"dx{i}" for i in range(1, sizes.m + 1)],
        "dxd": [f"dxd{i}" for i in range(1, sizes.m + 1)],
    }


def task_units(sizes: Sizes) -> dict[str, list[str]]:
    """The units of :func:`task_names`, entry by entry."""
    o = sizes.orient
    return {
        "x": ["m"] * sizes.m_pos + ["1"] * (4 * o),
        "xd": ["m/s"] * sizes.m_pos + ["rad/s"] * (3 * o),
        "x_d": ["m"] * sizes.m_pos + ["1"] * (4 * o),
        "xd_d": ["m/s"] * sizes.m_pos + ["rad/s"] * (3 * o),
        "xdd_d": ["m/s2"] * sizes.m_pos + ["rad/s2"] * (3 * o),
        "dx": ["m"] * sizes.m_pos + ["rad"] * (3 * o),
        "dxd": ["m/s"] * sizes.m_pos + ["rad/s"] * (3 * o),
    }
