"""The robot with known parameters: body parameters from the physical ones, inverse dynamics
(RNEA), M and the bias C qd + g, and what a task-space sensor sees. The plant FMU's C
(``controller/native/c/plant.c``) computes the same, in the same order.

A body's parameters about its frame's origin, in that frame, from its mass m, centre of
mass c (link frame) and inertia I_c about c given in the frame rotated by Rin:

    h = m c,    I_O = Rin I_c Rin^T + m (c.c 1 - c c^T)

stored as (m, hx, hy, hz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz).
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.robots.kernels.dynamics import accelerations
from controller.robots.kernels.kinematics import REVOLUTE, angular_velocities, poses, velocities
from controller.robots.kernels.vec import cross, dot, matmul, matvec

_PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


@jit
def body_parameters(d, physical):
    """(nb, 10): each body's (m, h, I_O) from the physical parameter values."""
    nb = d.body_frame.shape[0]
    out = np.zeros((nb, 10))
    for b in range(nb):
        m = physical[d.body_mass[b]]
        c = np.zeros(3)
        for k in range(3):
            if d.body_com[b, k] >= 0:
                c[k] = physical[d.body_com[b, k]]
        Ic = np.zeros((3, 3))
        for e in range(6):
            index = d.body_inertia[b, e]
            if index >= 0:
                r, s = _PAIRS[e]
                Ic[r, s] = physical[index]
                Ic[s, r] = physical[index]
        Rin = d.body_Rin[b]
        rotated = matmul(matmul(Rin, Ic), Rin.T.copy())
        cc = dot(c, c)
        out[b, 0] = m
        for k in range(3):
            out[b, 1 + k] = m * c[k]
        for e in range(6):
            r, s = _PAIRS[e]
            shift = m * ((cc if r == s else 0.0) - c[r] * c[s])
            out[b, 4 + e] = rotated[r, s] + shift
    return out


@jit
def mu_values(d, physical):
    """mu[0..L] (mu[0] = 1) from the physical parameter values."""
    mu = np.empty(d.L + 1)
    mu[0] = 1.0
    for j in range(d.L):
        mu[j + 1] = physical[d.length_index[j]]
    return mu


@jit
def _combine(X, f, mu):
    out = np.zeros(3)
    for j in range(mu.shape[0]):
        for c in range(3):
            out[c] += mu[j] * X[f, j, c]
    return out


@jit
def rnea(d, mu, body, q, v, qdd, gravity):
    """tau = M(q) qdd + C(q, v) v (+ g(q)) for the true parameters (mu, body)."""
    R, a, S, P = poses(d, q)
    W = angular_velocities(d, a, v)
    Wd, A = accelerations(d, q, v, v, qdd, a, S, W, W, gravity)
    nb = d.body_frame.shape[0]
    tau = np.zeros(d.n)
    for b in range(nb):
        f = d.body_frame[b]
        m = body[b, 0]
        h = matvec(R[f], body[b, 1:4].copy())
        I_local = np.empty((3, 3))
        for e in range(6):
            r, s = _PAIRS[e]
            I_local[r, s] = body[b, 4 + e]
            I_local[s, r] = body[b, 4 + e]
        Iw = matmul(matmul(R[f], I_local), R[f].T.copy())
        acc = _combine(A, f, mu)
        force = m * acc + cross(Wd[f], h) + cross(W[f], cross(W[f], h))
        moment = matvec(Iw, Wd[f]) + cross(W[f], matvec(Iw, W[f])) + cross(h, acc)
        pf = _combine(P, f, mu)
        for i in range(d.n):
            if d.path_joint[f, i] == 0:
                continue
            fi = d.joint_frame[i]
            if d.frame_kind[fi] == REVOLUTE:
                arm = pf - _combine(P, fi, mu)
                tau[i] += dot(a[fi], moment + cross(arm, force))
            else:
                slot = d.joint_slot[i]
                tau[i] += mu[d.slot_param[slot]] * dot(S[slot], force)
    return tau


@jit
def mass_matrix(d, mu, body, q):
    """M(q) (n x n), column by column from the RNEA."""
    n = d.n
    M = np.empty((n, n))
    zero = np.zeros(n)
    unit = np.zeros(n)
    for k in range(n):
        unit[:] = 0.0
        unit[k] = 1.0
        col = rnea(d, mu, body, q, zero, unit, False)
        for i in range(n):
            M[i, k] = col[i]
    for i in range(n):  # the lower triangle mirrored: exactly symmetric
        for k in range(i + 1, n):
            M[i, k] = M[k, i]
    return M


@jit
def bias(d, mu, body, q, qd):
    """C(q, qd) qd + g(q) (n,)."""
    return rnea(d, mu, body, q, qd, np.zeros(d.n), True)


@jit
def quaternion(R):
    """The unit quaternion (w, x, y, z), w >= 0, of the rotation matrix R (Shepperd)."""
    out = np.empty(4)
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0.0:
        s = 2.0 * np.sqrt(1.0 + tr)
        out[0] = 0.25 * s
        out[1] = (R[2, 1] - R[1, 2]) / s
        out[2] = (R[0, 2] - R[2, 0]) / s
        out[3] = (R[1, 0] - R[0, 1]) / s
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        out[0] = (R[2, 1] - R[1, 2]) / s
        out[1] = 0.25 * s
        out[2] = (R[0, 1] + R[1, 0]) / s
        out[3] = (R[0, 2] + R[2, 0]) / s
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        out[0] = (R[0, 2] - R[2, 0]) / s
        out[1] = (R[0, 1] + R[1, 0]) / s
        out[2] = 0.25 * s
        out[3] = (R[1, 2] + R[2, 1]) / s
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        out[0] = (R[1, 0] - R[0, 1]) / s
        out[1] = (R[0, 2] + R[2, 0]) / s
        out[2] = (R[1, 2] + R[2, 1]) / s
        out[3] = 0.25 * s
    if out[0] < 0.0:
        for k in range(4):
            out[k] = -out[k]
    return out


@jit
def sensor(d, mu, q, qd):
    """What the task-space sensor reads, (x, xd): x = the task's position components of the
    tip, then its orientation as a unit quaternion (w, x, y, z) if the task has one; xd =
    their rates, then the tip's angular velocity (base frame)."""
    R, a, S, P = poses(d, q)
    W = angular_velocities(d, a, qd)
    V = velocities(d, q, S, W, qd)
    p, v = _combine(P, d.tip, mu), _combine(V, d.tip, mu)
    x = np.empty(d.m_pos + 4 * d.orient)
    xd = np.empty(d.m_pos + 3 * d.orient)
    for r in range(d.m_pos):
        x[r] = p[d.task_rows[r]]
        xd[r] = v[d.task_rows[r]]
    if d.orient:
        quat = quaternion(R[d.tip])
        for k in range(4):
            x[d.m_pos + k] = quat[k]
        for c in range(3):
            xd[d.m_pos + c] = W[d.tip, c]
    return x, xd
