"""Kinematics of a derived robot from its :class:`~controller.robots.data.RobotData`.

Along the frames (base first), with p the parent of f and S_s = R_p dir_s the world
direction of slot s (times q_i for a prismatic travel):

    R_f = R_p Rfix_f Rot(axis_f, q_i)            a_f = R_p Rfix_f axis_f (world joint axis)
    P_f[j] = P_p[j] + sum over f's slots s with mu index j of S_s (q_i)

so that the origin of frame f is sum_j mu_j P_f[j]: linear in the kinematic parameters, with
every P_f[j] a function of q alone. The tip's position x = f(q) = Y_x(q) mu, and its base
set: x = sum_b a_k[b] P_tip[ak_param[b]]. With joint velocities v,

    omega_f = omega_p + a_f v_i (revolute)
    V_f[j]  = V_p[j] + sum_s omega_p x S_s (q_i) [+ S_s v_i for a travel]   = d P_f[j] / dt

J's position rows are dx/dq (a_i x (p_tip - p_f) for a revolute joint, S_s sum a_k for a
prismatic one, p = sum_b a_k[b] P[ak_param[b]]); its orientation rows, a_i, are the tip's
angular velocity (Jacobian rows that hold no length, so no a_k enters them); Y_k(q, xi) has
the columns V_tip[ak_param[b]] for v = xi in its position rows, zeros in the orientation
rows, so that J(q, a_k) xi = Y_k(q, xi) a_k (Property 1).
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.robots.kernels.vec import axis_rotation, cross, matmul, matvec

FIXED, REVOLUTE, PRISMATIC = 0, 1, 2


@jit
def poses(d, q):
    """(R (nf, 3, 3), a (nf, 3), S (ns, 3), P (nf, L + 1, 3)) at q: world rotations, world
    joint axes, world slot directions (without the q factor of a travel) and the position
    coefficients of each frame's origin."""
    nf = d.frame_parent.shape[0]
    R = np.empty((nf, 3, 3))
    a = np.zeros((nf, 3))
    S = np.zeros((d.slot_param.shape[0], 3))
    P = np.zeros((nf, d.L + 1, 3))
    R[0] = np.eye(3)
    for f in range(1, nf):
        p = d.frame_parent[f]
        Rpf = matmul(R[p], d.frame_R[f])
        P[f] = P[p]
        for s in range(d.frame_slots[f], d.frame_slots[f + 1]):
            S[s] = matvec(R[p], d.slot_dir[s])
            travel = d.slot_travel[s]
            scale = q[travel] if travel >= 0 else 1.0
            j = d.slot_param[s]
            for c in range(3):
                P[f, j, c] += S[s, c] * scale
        kind = d.frame_kind[f]
        if kind == REVOLUTE:
            i = d.frame_joint[f]
            a[f] = matvec(Rpf, d.frame_axis[f])
            R[f] = matmul(Rpf, axis_rotation(d.frame_axis[f], np.cos(q[i]), np.sin(q[i])))
        else:
            if kind == PRISMATIC:
                a[f] = S[d.joint_slot[d.frame_joint[f]]]
            R[f] = Rpf
    return R, a, S, P


@jit
def angular_velocities(d, a, v):
    """omega_f (nf, 3) for joint velocities v."""
    nf = d.frame_parent.shape[0]
    W = np.zeros((nf, 3))
    for f in range(1, nf):
        p = d.frame_parent[f]
        W[f] = W[p]
        if d.frame_kind[f] == REVOLUTE:
            vi = v[d.frame_joint[f]]
            for c in range(3):
                W[f, c] += a[f, c] * vi
    return W


@jit
def velocities(d, q, S, W, v):
    """V (nf, L + 1, 3): the rates of P along v, with W the angular velocities for v."""
    nf = d.frame_parent.shape[0]
    V = np.zeros((nf, d.L + 1, 3))
    for f in range(1, nf):
        p = d.frame_parent[f]
        V[f] = V[p]
        for s in range(d.frame_slots[f], d.frame_slots[f + 1]):
            travel = d.slot_travel[s]
            scale = q[travel] if travel >= 0 else 1.0
            rate = v[travel] if travel >= 0 else 0.0
            w = cross(W[p], S[s])
            j = d.slot_param[s]
            for c in range(3):
                V[f, j, c] += w[c] * scale + S[s, c] * rate
    return V


@jit
def base_k(d, a_k):
    """The estimates in the derived basis: T^-1 a_k for a named basis, else a_k."""
    if d.named_k == 0:
        return a_k
    pk = a_k.shape[0]
    out = np.empty(pk)
    for b in range(pk):
        acc = 0.0
        for c in range(pk):
            acc += d.Tk_inv[b, c] * a_k[c]
        out[b] = acc
    return out


@jit
def point(d, P, f, a):
    """sum_b a[b] P[f, ak_param[b]]: frame f's origin for kinematic estimates a (derived
    basis)."""
    out = np.zeros(3)
    for b in range(a.shape[0]):
        j = d.ak_param[b]
        for c in range(3):
            out[c] += a[b] * P[f, j, c]
    return out


@jit
def fkine(d, q, a_k):
    """x = f(q) (m): the task's position components of the tip for a_k."""
    R, a, S, P = poses(d, q)
    p = point(d, P, d.tip, base_k(d, a_k))
    x = np.empty(d.m_pos)
    for r in range(d.m_pos):
        x[r] = p[d.task_rows[r]]
    return x


@jit
def orientation(d, q):
    """The tip's rotation matrix in the base frame (structure only: no parameter enters)."""
    R, a, S, P = poses(d, q)
    return R[d.tip].copy()


@jit
def _travel_sum(d, a, i):
    """sum of a[b] over the base columns of prismatic joint i's scale."""
    sigma = d.slot_param[d.joint_slot[i]]
    acc = 0.0
    for b in range(a.shape[0]):
        if d.ak_param[b] == sigma:
            acc += a[b]
    return acc


@jit
def jacobian(d, q, a_k):
    """J(q, a_k) (m x n): position rows dx/dq (m/rad or 1), orientation rows the tip's
    angular velocity per joint rate (eq. 2)."""
    R, a, S, P = poses(d, q)
    ab = base_k(d, a_k)
    pt = point(d, P, d.tip, ab)
    J = np.zeros((d.m_pos + 3 * d.orient, d.n))
    for i in range(d.n):
        if d.path_joint[d.tip, i] == 0:
            continue
        f = d.joint_frame[i]
        if d.frame_kind[f] == REVOLUTE:
            pf = point(d, P, f, ab)
            col = cross(a[f], pt - pf)
            for c in range(3 * d.orient):
                J[d.m_pos + c, i] = a[f, c]
        else:
            col = S[d.joint_slot[i]] * _travel_sum(d, ab, i)
        for r in range(d.m_pos):
            J[r, i] = col[d.task_rows[r]]
    return J


@jit
def jacobian_dot(d, q, qd, a_k):
    """dJ/dt along qd at fixed a_k (m x n)."""
    R, a, S, P = poses(d, q)
    W = angular_velocities(d, a, qd)
    V = velocities(d, q, S, W, qd)
    ab = base_k(d, a_k)
    pt, vt = point(d, P, d.tip, ab), point(d, V, d.tip, ab)
    Jd = np.zeros((d.m_pos + 3 * d.orient, d.n))
    for i in range(d.n):
        if d.path_joint[d.tip, i] == 0:
            continue
        f = d.joint_frame[i]
        p = d.frame_parent[f]
        if d.frame_kind[f] == REVOLUTE:
            ad = cross(W[p], a[f])
            col = cross(ad, pt - point(d, P, f, ab)) + cross(a[f], vt - point(d, V, f, ab))
            for c in range(3 * d.orient):
                Jd[d.m_pos + c, i] = ad[c]
        else:
            col = cross(W[p], S[d.joint_slot[i]]) * _travel_sum(d, ab, i)
        for r in range(d.m_pos):
            Jd[r, i] = col[d.task_rows[r]]
    return Jd


@jit
def Y_k(d, q, xi):
    """The kinematic regressor (m x p_k): J(q, a_k) xi = Y_k(q, xi) a_k (Property 1,
    eq. 3); its orientation rows are zero."""
    R, a, S, P = poses(d, q)
    W = angular_velocities(d, a, xi)
    V = velocities(d, q, S, W, xi)
    pk = d.ak_param.shape[0]
    Y = np.zeros((d.m_pos + 3 * d.orient, pk))
    for b in range(pk):
        for r in range(d.m_pos):
            Y[r, b] = V[d.tip, d.ak_param[b], d.task_rows[r]]
    if d.named_k == 0:
        return Y
    out = np.zeros_like(Y)
    for r in range(d.m_pos):
        for c in range(pk):
            acc = 0.0
            for b in range(pk):
                acc += Y[r, b] * d.Tk_inv[b, c]
            out[r, c] = acc
    return out
