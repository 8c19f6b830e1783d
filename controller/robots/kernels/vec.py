"""3-vector and 3x3 helpers of the kernels, each written out in one fixed order of operations
(the C kernels, ``controller/native/c/vec.h``, do the same, so that both give the same bits).
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit


@jit(inline="always")
def cross(a, b):
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@jit(inline="always")
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@jit(inline="always")
def matvec(R, v):
    """R v."""
    out = np.empty(3)
    for i in range(3):
        out[i] = R[i, 0] * v[0] + R[i, 1] * v[1] + R[i, 2] * v[2]
    return out


@jit(inline="always")
def rmatvec(R, v):
    """R^T v."""
    out = np.empty(3)
    for i in range(3):
        out[i] = R[0, i] * v[0] + R[1, i] * v[1] + R[2, i] * v[2]
    return out


@jit(inline="always")
def matmul(A, B):
    out = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]
    return out


@jit(inline="always")
def axis_rotation(k, c, s):
    """Rotation by the angle of cosine c and sine s about the unit axis k (Rodrigues:
    c I + s [k]x + (1 - c) k k^T)."""
    t = 1.0 - c
    R = np.empty((3, 3))
    R[0, 0] = c + t * k[0] * k[0]
    R[0, 1] = t * k[0] * k[1] - s * k[2]
    R[0, 2] = t * k[0] * k[2] + s * k[1]
    R[1, 0] = t * k[1] * k[0] + s * k[2]
    R[1, 1] = c + t * k[1] * k[1]
    R[1, 2] = t * k[1] * k[2] - s * k[0]
    R[2, 0] = t * k[2] * k[0] - s * k[1]
    R[2, 1] = t * k[2] * k[1] + s * k[0]
    R[2, 2] = c + t * k[2] * k[2]
    return R


@jit(inline="always")
def symmetric_product(e, v):
    """E_e v for the symmetric unit matrix E_e of inertia entry e (xx, xy, xz, yy, yz, zz)."""
    out = np.zeros(3)
    if e == 0:
        out[0] = v[0]
    elif e == 1:
        out[0] = v[1]
        out[1] = v[0]
    elif e == 2:
        out[0] = v[2]
        out[2] = v[0]
    elif e == 3:
        out[1] = v[1]
    elif e == 4:
        out[1] = v[2]
        out[2] = v[1]
    else:
        out[2] = v[2]
    return out


@jit(inline="always")
def bilinear_cross2(w1, w2, u):
    """(w1 x (w2 x u) + w2 x (w1 x u)) / 2: the symmetric part of w x (w x u) in (w1, w2)."""
    a = cross(w1, cross(w2, u))
    b = cross(w2, cross(w1, u))
    out = np.empty(3)
    for c in range(3):
        out[c] = 0.5 * (a[c] + b[c])
    return out
