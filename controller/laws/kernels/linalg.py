"""Small dense linear algebra for the compiled laws: LU with partial pivoting, Cholesky.

The Jacobians the laws invert are n x n with n the task dimension (2 to 6). A hand-rolled
LU costs a few tens of nanoseconds there, against about a microsecond for a LAPACK call
through numba, and it gives the determinant and a singularity verdict from the same pass.
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit


@jit
def lu_factor(A):
    """LU factorisation with partial pivoting of a copy of the square matrix ``A``.

    Returns
    -------
    LU : (n, n) ndarray
        L (unit lower, below the diagonal) and U (on and above it), packed.
    piv : (n,) int64 ndarray
        Row permutation: row i of LU came from row ``piv[i]`` of A.
    det : float
        det(A); exactly 0.0 when a pivot is zero.
    """
    n = A.shape[0]
    LU = A.copy()
    piv = np.arange(n)
    det = 1.0
    for k in range(n):
        p = k
        big = abs(LU[k, k])
        for i in range(k + 1, n):
            if abs(LU[i, k]) > big:
                big = abs(LU[i, k])
                p = i
        if p != k:
            for j in range(n):
                LU[k, j], LU[p, j] = LU[p, j], LU[k, j]
            piv[k], piv[p] = piv[p], piv[k]
            det = -det
        pivot = LU[k, k]
        det *= pivot
        if pivot == 0.0:
            return LU, piv, 0.0
        for i in range(k + 1, n):
            LU[i, k] /= pivot
            f = LU[i, k]
            for j in range(k + 1, n):
                LU[i, j] -= f * LU[k, j]
    return LU, piv, det


@jit
def lu_solve(LU, piv, b):
    """Solve A x = b from :func:`lu_factor`'s output (A must be nonsingular)."""
    n = LU.shape[0]
    x = np.empty(n)
    for i in range(n):
        acc = b[piv[i]]
        for j in range(i):
            acc -= LU[i, j] * x[j]
        x[i] = acc
    for i in range(n - 1, -1, -1):
        acc = x[i]
        for j in range(i + 1, n):
            acc -= LU[i, j] * x[j]
        x[i] = acc / LU[i, i]
    return x


@jit
def is_near_singular(A, det):
    """True when |det A| is below 1e-12 of the product of A's row norms (Hadamard bound).

    The ratio is scale-free: it is 1 for orthogonal rows and 0 for dependent ones.
    """
    bound = 1.0
    for i in range(A.shape[0]):
        row = 0.0
        for j in range(A.shape[1]):
            row += A[i, j] * A[i, j]
        bound *= np.sqrt(row)
    return not (abs(det) > 1e-12 * bound)


@jit
def matvec(A, x):
    """A @ x for a small dense A (no BLAS call)."""
    m, n = A.shape
    out = np.zeros(m)
    for i in range(m):
        acc = 0.0
        for j in range(n):
            acc += A[i, j] * x[j]
        out[i] = acc
    return out


@jit
def rmatvec(A, x):
    """A.T @ x for a small dense A (no BLAS call)."""
    m, n = A.shape
    out = np.zeros(n)
    for i in range(m):
        xi = x[i]
        for j in range(n):
            out[j] += A[i, j] * xi
    return out


@jit
def cholesky(A):
    """The lower Cholesky factor L of the symmetric A (A = L L^T) and whether every pivot
    was positive; a non-positive pivot stops the factorisation (L is then not usable)."""
    m = A.shape[0]
    L = np.zeros((m, m))
    for i in range(m):
        for j in range(i + 1):
            acc = A[i, j]
            for k in range(j):
                acc -= L[i, k] * L[j, k]
            if i == j:
                if not acc > 0.0:
                    return L, False
                L[i, i] = np.sqrt(acc)
            else:
                L[i, j] = acc / L[j, j]
    return L, True


@jit
def cholesky_solve(L, b):
    """Solve (L L^T) x = b."""
    m = L.shape[0]
    y = np.empty(m)
    for i in range(m):
        acc = b[i]
        for k in range(i):
            acc -= L[i, k] * y[k]
        y[i] = acc / L[i, i]
    x = np.empty(m)
    for i in range(m - 1, -1, -1):
        acc = y[i]
        for k in range(i + 1, m):
            acc -= L[k, i] * x[k]
        x[i] = acc / L[i, i]
    return x


@jit
def matmul_t(A, B):
    """A @ B.T for small dense matrices (no BLAS call)."""
    m, k = A.shape
    n = B.shape[0]
    out = np.zeros((m, n))
    for i in range(m):
        for j in range(n):
            acc = 0.0
            for c in range(k):
                acc += A[i, c] * B[j, c]
            out[i, j] = acc
    return out
