"""One communication step on the controller side, compiled: sample, law, record.

The master's loop is, per step k (docs/step-contract.md):

    plant.read()                                   y_k (FMU units)
    status = cycle(params, conv, theta, ..., row)  law step on y_k, r_k; record row k
    plant.write(); plant.step(t_k, h)              u_k held over [t_k, t_k + h]

:func:`cycle` converts y_k to SI with the port map's scale and offset, runs the law,
checks for divergence, writes the whole record row (the state theta_k *before* the
update, as recorded), converts u_k to FMU units, and advances theta in place.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from controller._jit import jit
from controller.laws import law_step

#: Record status codes: the law's (0 ok, 1 non-finite, 2 near-singular J_hat) and these,
#: one per divergence limit of the scenario's [limits]. A command that fails any check is
#: never sent to the plant.
TASK_ERROR_LIMIT, NONFINITE_OUTPUT, JOINT_SPEED_LIMIT, COMMAND_LIMIT = 3, 4, 5, 6
STATUS_NAMES = {0: "ok", 1: "non-finite command or estimate", 2: "near-singular J_hat",
                TASK_ERROR_LIMIT: "|x - x_d| beyond limits.max_task_error_m",
                NONFINITE_OUTPUT: "non-finite plant output",
                JOINT_SPEED_LIMIT: "a joint speed beyond limits.max_joint_speed_rad_s",
                COMMAND_LIMIT: "a command beyond limits.max_abs_command"}


class Layout(NamedTuple):
    """Column offsets of a record row: [step, t, y, r, u, theta, diag, status]."""

    y: int
    r: int
    u: int
    theta: int
    diag: int
    status: int


@jit
def layout(n: int, n_theta: int) -> Layout:
    """Offsets for an n-joint robot and n_theta estimates (also callable from Python)."""
    y = 2
    r = y + 4 * n
    u = r + 3 * n
    theta = u + n
    diag = theta + n_theta
    return Layout(y, r, u, theta, diag, diag + 3 * n + 2)


def conversions(y_scale, y_offset, u_scale, u_offset, max_task_error: float,
                max_joint_speed: float, max_command: float) -> np.ndarray:
    """The fixed per-run constants of :func:`cycle` in one array (one argument to unbox):
    [y_scale (4n), y_offset (4n), u_scale (n), u_offset (n), max |dx| (m), max |qd_i|
    (rad/s), max |u_i| (N.m or rad/s)]."""
    return np.concatenate([y_scale, y_offset, u_scale, u_offset,
                           [max_task_error, max_joint_speed, max_command]]).astype(float)


@jit
def cycle(params, conv, theta, theta_next, y_raw, u_raw, rec, row, h):
    """Run the law on row ``row`` of ``rec`` (t and r already filled); return the status.

    ``conv`` comes from :func:`conversions`; ``y_raw``/``u_raw`` are the plant's buffers in
    FMU units; ``theta`` holds theta_k on entry and theta_{k+1} on a successful return.
    """
    n = u_raw.shape[0]
    p = theta.shape[0]
    c = layout(n, p)
    y_scale, y_offset = conv[:4 * n], conv[4 * n:8 * n]
    u_scale, u_offset = conv[8 * n:9 * n], conv[9 * n:10 * n]
    max_err, max_speed, max_u = conv[10 * n], conv[10 * n + 1], conv[10 * n + 2]
    out = rec[row]
    y = out[c.y:c.r]
    status = 0
    for i in range(4 * n):
        y[i] = y_raw[i] * y_scale[i] + y_offset[i]
        if not np.isfinite(y[i]):
            status = NONFINITE_OUTPUT
    out[c.theta:c.theta + p] = theta
    u = out[c.u:c.u + n]
    diag = out[c.diag:c.diag + 3 * n + 2]
    if status == 0:
        status = law_step(params, theta, y, out[c.r:c.u], h, u, theta_next, diag)
    else:
        u[:] = np.nan
        diag[:] = np.nan
        diag[3 * n + 1] = 0.0  # "projected" is an integer column
    if status == 0:
        err = 0.0
        for i in range(n):
            err += diag[i] * diag[i]
            if abs(y[n + i]) > max_speed:
                status = JOINT_SPEED_LIMIT
            elif abs(u[i]) > max_u and status == 0:
                status = COMMAND_LIMIT
        if np.sqrt(err) > max_err:
            status = TASK_ERROR_LIMIT
    out[c.status] = status
    if status == 0:
        for i in range(n):
            u_raw[i] = (u[i] - u_offset[i]) / u_scale[i]
        theta[:] = theta_next
    return status
