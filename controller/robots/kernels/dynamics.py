"""The Slotine-Li dynamic regressor of a derived robot, and M, C, g from it.

Y_d(q, qd, z, zd) a_d = M(q) zd + C(q, qd) z + g(q) (Property 4) with C the Christoffel
matrix, computed by a Newton-Euler recursion along the frames that is *bilinear* in the two
velocities: every product of two velocities in the recursion for M qdd + C(q, v) v (one
velocity v, acceleration qdd) is replaced by its symmetric part in (qd, z), e.g.
omega x (omega x u) by (omega1 x (omega2 x u) + omega2 x (omega1 x u)) / 2, with omega1 from
qd and omega2 from z. The symmetric bilinear form whose diagonal is C(q, v) v is unique,
and the Christoffel C(q, qd) z is one, so this is it; Mdot - 2C is skew-symmetric
(Property 3). Gravity enters as an acceleration -g of the base.

Accelerations, per frame f with parent p (omegad the angular, A_f[j] the coefficients of
the origin's linear acceleration, A_f[0] = -g the part that holds no length):

    omegad_f = omegad_p + a_f zd_i + (omega1_p x a_f z_i + omega2_p x a_f qd_i) / 2
    A_f[j]   = A_p[j] + sum_s [omegad_p x S_s q + sym(omega1_p, omega2_p) S_s q
                               (+ omega1_p x S_s z_i + omega2_p x S_s qd_i + S_s zd_i)]

A body at frame f with mass m, first moment h and inertia I_O about its origin (in f's
frame; world h_w = R h, I_w = R I_O R^T) feels the force and moment (about its origin)

    F = m A + omegad x h_w + sym(omega1, omega2) h_w
    N = I_w omegad + (omega1 x I_w omega2 + omega2 x I_w omega1) / 2 + h_w x A

and joint i gets a_i . (N + (p_f - p_i) x F) (revolute) or sigma_i S_i . F (prismatic).
Each of these is a sum of monomials of the body's parameters and mu: a base column of
:class:`~controller.robots.data.RobotData` is one monomial, and its entry in row i is

    inertia entry e:       a_i . R (E_e omegad' + (omega1' x E_e omega2' + ...) / 2)
    h_e mu_j:              a_i . (u_e x A[j] + D[j] x F_e),  u_e = R e_e,
                           F_e = omegad x u_e + sym(omega1, omega2) u_e
    m mu_j mu_l:           a_i . (D[j] x A[l] + D[l] x A[j])   (once if j = l)

with D[j] = P_f[j] - P_i[j] (D[0] = 0) and ' the body frame; for a prismatic joint i of
scale sigma, S_i . F_e for h_e sigma and S_i . A[l] for m sigma mu_l.
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.robots.data import FIRST_MOMENT, INERTIA
from controller.robots.kernels.kinematics import REVOLUTE, angular_velocities, poses
from controller.robots.kernels.vec import (
    bilinear_cross2, cross, dot, matvec, rmatvec, symmetric_product,
)


@jit
def accelerations(d, q, qd, z, zd, a, S, W1, W2, gravity):
    """(omegad (nf, 3), A (nf, L + 1, 3)) of the bilinear recursion (module docstring)."""
    nf = d.frame_parent.shape[0]
    Wd = np.zeros((nf, 3))
    A = np.zeros((nf, d.L + 1, 3))
    if gravity:
        for c in range(3):
            A[0, 0, c] = -d.gravity[c]
    for f in range(1, nf):
        p = d.frame_parent[f]
        Wd[f] = Wd[p]
        A[f] = A[p]
        for s in range(d.frame_slots[f], d.frame_slots[f + 1]):
            travel = d.slot_travel[s]
            scale = q[travel] if travel >= 0 else 1.0
            w = S[s] * scale
            t1 = cross(Wd[p], w)
            t2 = bilinear_cross2(W1[p], W2[p], w)
            j = d.slot_param[s]
            for c in range(3):
                A[f, j, c] += t1[c] + t2[c]
            if travel >= 0:
                u1 = cross(W1[p], S[s])
                u2 = cross(W2[p], S[s])
                for c in range(3):
                    A[f, j, c] += u1[c] * z[travel] + u2[c] * qd[travel] + S[s, c] * zd[travel]
        if d.frame_kind[f] == REVOLUTE:
            i = d.frame_joint[f]
            v1 = cross(W1[p], a[f])
            v2 = cross(W2[p], a[f])
            for c in range(3):
                Wd[f, c] += a[f, c] * zd[i] + 0.5 * (v1[c] * z[i] + v2[c] * qd[i])
    return Wd, A


@jit
def _inertia_moment(R, w1, w2, wd, e):
    """R (E_e wd' + (w1' x E_e w2' + w2' x E_e w1') / 2), ' = the body frame."""
    b1, b2, bd = rmatvec(R, w1), rmatvec(R, w2), rmatvec(R, wd)
    t = symmetric_product(e, bd)
    c1 = cross(b1, symmetric_product(e, b2))
    c2 = cross(b2, symmetric_product(e, b1))
    local = np.empty(3)
    for c in range(3):
        local[c] = t[c] + 0.5 * (c1[c] + c2[c])
    return matvec(R, local)


@jit
def _column(d, col, P, a, S, R, W1, W2, Wd, A, out):
    """Row entries (n,) of base column ``col`` into ``out``."""
    b = d.ad_body[col]
    f = d.body_frame[b]
    kind, e, j, l = d.ad_kind[col], d.ad_e[col], d.ad_j[col], d.ad_l[col]
    moment = np.zeros(3)
    u = np.zeros(3)
    force = np.zeros(3)
    if kind == INERTIA:
        moment = _inertia_moment(R[f], W1[f], W2[f], Wd[f], e)
    elif kind == FIRST_MOMENT:
        for c in range(3):
            u[c] = R[f, c, e]
        t1 = cross(Wd[f], u)
        t2 = bilinear_cross2(W1[f], W2[f], u)
        for c in range(3):
            force[c] = t1[c] + t2[c]
    for i in range(d.n):
        out[i] = 0.0
        if d.path_joint[f, i] == 0:
            continue
        fi = d.joint_frame[i]
        if d.frame_kind[fi] == REVOLUTE:
            if kind == INERTIA:
                out[i] = dot(a[fi], moment)
            elif kind == FIRST_MOMENT:
                t = cross(u, A[f, j]) + cross(P[f, j] - P[fi, j], force)
                out[i] = dot(a[fi], t)
            else:
                t = cross(P[f, j] - P[fi, j], A[f, l])
                if j != l:
                    t = t + cross(P[f, l] - P[fi, l], A[f, j])
                out[i] = dot(a[fi], t)
        else:
            slot = d.joint_slot[i]
            sigma = d.slot_param[slot]
            if kind == FIRST_MOMENT:
                if j == sigma:
                    out[i] = dot(S[slot], force)
            elif kind != INERTIA:
                acc = 0.0
                if j == sigma:
                    acc += dot(S[slot], A[f, l])
                if l == sigma and j != sigma:
                    acc += dot(S[slot], A[f, j])
                out[i] = acc


@jit
def regressor(d, q, qd, z, zd, gravity):
    """Y (n x p_d) with Y a_d = M zd + C(q, qd) z (+ g(q) if ``gravity``)."""
    R, a, S, P = poses(d, q)
    W1 = angular_velocities(d, a, qd)
    W2 = angular_velocities(d, a, z)
    Wd, A = accelerations(d, q, qd, z, zd, a, S, W1, W2, gravity)
    pd = d.ad_kind.shape[0]
    Y = np.zeros((d.n, pd))
    column = np.empty(d.n)
    for col in range(pd):
        _column(d, col, P, a, S, R, W1, W2, Wd, A, column)
        for i in range(d.n):
            Y[i, col] = column[i]
    if d.named_d == 0:
        return Y
    out = np.zeros_like(Y)
    for i in range(d.n):
        for c in range(pd):
            acc = 0.0
            for b in range(pd):
                acc += Y[i, b] * d.Td_inv[b, c]
            out[i, c] = acc
    return out


@jit
def Y_d(d, q, qd, z, zd):
    """M(q) zd + C(q, qd) z + g(q) = Y_d(q, qd, z, zd) a_d (Property 4, eq. 4)."""
    return regressor(d, q, qd, z, zd, True)


@jit
def _times(Y, a_d):
    out = np.zeros(Y.shape[0])
    for i in range(Y.shape[0]):
        acc = 0.0
        for b in range(Y.shape[1]):
            acc += Y[i, b] * a_d[b]
        out[i] = acc
    return out


@jit
def inertia(d, q, a_d):
    """M(q) (n x n) for the dynamic parameters a_d."""
    n = d.n
    M = np.empty((n, n))
    zero = np.zeros(n)
    unit = np.zeros(n)
    for k in range(n):
        unit[:] = 0.0
        unit[k] = 1.0
        col = _times(regressor(d, q, zero, zero, unit, False), a_d)
        for i in range(n):
            M[i, k] = col[i]
    _mirror_lower(M)
    return M


@jit
def _mirror_lower(M):
    """M's upper triangle from its lower one: M exactly symmetric."""
    n = M.shape[0]
    for i in range(n):
        for k in range(i + 1, n):
            M[i, k] = M[k, i]


@jit
def coriolis(d, q, qd, a_d):
    """C(q, qd) (n x n), the Christoffel choice: Mdot - 2C is skew-symmetric (Property 3)."""
    n = d.n
    C = np.empty((n, n))
    zero = np.zeros(n)
    unit = np.zeros(n)
    for k in range(n):
        unit[:] = 0.0
        unit[k] = 1.0
        col = _times(regressor(d, q, qd, unit, zero, False), a_d)
        for i in range(n):
            C[i, k] = col[i]
    return C


@jit
def gravity(d, q, a_d):
    """g(q) (n,) for a_d (N.m or N)."""
    zero = np.zeros(d.n)
    return _times(regressor(d, q, zero, zero, zero, True), a_d)
