"""One communication step on the controller side, compiled with numba: the reference.

The master's loop is, per step k (docs/step-contract.md):

    plant.read()                                   y_k (FMU units)
    status = cycle(params, conv, theta, ..., row)  law step on y_k, r_k; record row k
    plant.write(); plant.step(t_k, h)              u_k held over [t_k, t_k + h]

:func:`cycle` converts y_k to SI with the port map's scale and offset, runs the law,
checks for divergence, writes the whole record row (the state theta_k *before* the
update, as recorded), converts u_k to FMU units, and advances theta in place. Its C twin
(``controller/native/c/cycle.c``) is what robocosim runs; this one runs a user's own numba
law, and the tests hold the two equal to the bit.
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.laws.kernels import law_step
from cosim.master.layout import COMMAND_LIMIT, JOINT_SPEED_LIMIT, NONFINITE_OUTPUT, \
    TASK_ERROR_LIMIT


@jit
def cycle(params, conv, theta, theta_next, y_raw, u_raw, rec, row, h):
    """Run the law on row ``row`` of ``rec`` (t and r already filled); return the status.

    ``conv`` comes from :func:`cosim.master.layout.conversions`; ``y_raw``/``u_raw`` are the
    plant's buffers in FMU units; ``theta`` holds theta_k on entry and theta_{k+1} on a
    successful return.
    """
    robot = params.robot
    n, mp = robot.n, robot.m_pos
    m, nx = mp + 3 * robot.orient, mp + 4 * robot.orient
    ny, nr, nd = y_raw.shape[0], nx + 2 * m, 2 * m + n + 2
    p = theta.shape[0]
    cy = 2
    cr = cy + ny
    cu = cr + nr
    ct = cu + n
    cd = ct + p
    cs = cd + nd
    y_scale, y_offset = conv[:ny], conv[ny:2 * ny]
    u_scale, u_offset = conv[2 * ny:2 * ny + n], conv[2 * ny + n:2 * ny + 2 * n]
    k = 2 * ny + 2 * n
    max_err, max_speed, max_u = conv[k], conv[k + 1], conv[k + 2]
    out = rec[row]
    y = out[cy:cr]
    status = 0
    for i in range(ny):
        y[i] = y_raw[i] * y_scale[i] + y_offset[i]
        if not np.isfinite(y[i]):
            status = NONFINITE_OUTPUT
    out[ct:ct + p] = theta
    u = out[cu:cu + n]
    diag = out[cd:cd + nd]
    if status == 0:
        status = law_step(params, theta, y, out[cr:cu], h, u, theta_next, diag)
    else:
        u[:] = np.nan
        diag[:] = np.nan
        diag[nd - 1] = 0.0  # "projected" is an integer column
    if status == 0:
        err = 0.0
        for i in range(mp):
            err += diag[i] * diag[i]
        for i in range(n):
            if abs(y[n + i]) > max_speed:
                status = JOINT_SPEED_LIMIT
            elif abs(u[i]) > max_u and status == 0:
                status = COMMAND_LIMIT
        if np.sqrt(err) > max_err:
            status = TASK_ERROR_LIMIT
    out[cs] = status
    if status == 0:
        for i in range(n):
            u_raw[i] = (u[i] - u_offset[i]) / u_scale[i]
        theta[:] = theta_next
    return status
