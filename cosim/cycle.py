"""One communication step on the controller side, compiled: sample, law, record.

The master's loop is, per step k (DESIGN.md):

    plant.read()                                   y_k (FMU units)
    status = cycle(params, io, theta, ..., row)    law step on y_k, r_k; record row k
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

#: Record status codes: the law's (0 ok, 1 non-finite, 2 near-singular J_hat) and these.
EXPLODED, NONFINITE_OUTPUT = 3, 4
STATUS_NAMES = {0: "ok", 1: "non-finite command or estimate", 2: "near-singular J_hat",
                EXPLODED: "state beyond the divergence limits",
                NONFINITE_OUTPUT: "non-finite plant output"}


class Layout(NamedTuple):
    """Column offsets of a record row: [step, t, y, r, u, theta, diag, status]."""

    y: int
    r: int
    u: int
    theta: int
    diag: int
    status: int


def layout(n: int, n_theta: int) -> Layout:
    y = 2
    r = y + 4 * n
    u = r + 3 * n
    theta = u + n
    diag = theta + n_theta
    return Layout(y, r, u, theta, diag, diag + 3 * n + 2)


class CycleIO(NamedTuple):
    """Unit conversions, divergence limits and the record layout, fixed for a run."""

    y_scale: np.ndarray
    y_offset: np.ndarray
    u_scale: np.ndarray
    u_offset: np.ndarray
    max_task_error: float
    max_joint_speed: float
    cols: Layout


@jit
def cycle(params, io, theta, theta_next, y_raw, u_raw, rec, row, h):
    """Run the law on row ``row`` of ``rec`` (t and r already filled); return the status."""
    c = io.cols
    n = io.u_scale.shape[0]
    p = theta.shape[0]
    out = rec[row]
    y = out[c.y:c.r]
    for i in range(4 * n):
        y[i] = y_raw[i] * io.y_scale[i] + io.y_offset[i]
    out[c.theta:c.theta + p] = theta
    u = out[c.u:c.u + n]
    diag = out[c.diag:c.diag + 3 * n + 2]
    status = 0
    for i in range(4 * n):
        if not np.isfinite(y[i]):
            status = 4
    if status == 0:
        status = law_step(params, theta, y, out[c.r:c.u], h, u, theta_next, diag)
    else:
        u[:] = np.nan
        diag[:] = np.nan
    if status == 0:
        err = 0.0
        for i in range(n):
            err += diag[i] * diag[i]
            if abs(y[n + i]) > io.max_joint_speed:
                status = 3
        if np.sqrt(err) > io.max_task_error:
            status = 3
    out[c.status] = status
    if status == 0:
        for i in range(n):
            u_raw[i] = (u[i] - io.u_offset[i]) / io.u_scale[i]
        theta[:] = theta_next
    return status
