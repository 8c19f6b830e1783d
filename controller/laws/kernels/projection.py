"""Parameter projection for the kinematic estimates (Remark 4), optional.

The paper assumes J_hat(q) = J(q, ahat_k) stays nonsingular and points to projection
algorithms for it. Here the admissible set at configuration q is

    A(q) = { a : lower <= a <= upper,  d(q, a) >= det_floor }

with d = |det J(q, a)| for a square task and d = sqrt(det(J J^T)) for a redundant arm.
Two operations keep the estimate in it:

* :func:`restore` (at the start of a step): if the current estimate violates the floor at
  the current q (the arm moved, or the estimate started outside), it is moved along the
  gradient of d with respect to a, by Newton steps, until the floor holds.
* :func:`project_rate` (on the update): the component of the adaptation rate that would
  decrease d is removed when the estimate is on the boundary (the classical projection
  operator), and the Euler update is clipped to the box.

Both report what they did through the ``projected`` bits of :mod:`controller.laws.base`.
"""

from __future__ import annotations

import numpy as np

from controller._jit import jit
from controller.laws.base import PROJECTED_BOX, PROJECTED_DET
from controller.laws.kernels.linalg import cholesky, cholesky_solve, lu_factor, lu_solve, matmul_t
from controller.robots.kernels import jacobian


@jit
def _dJ_da(robot, q, i, p):
    """dJ/da_i: J(q, e_i) in the position rows (J is linear in a there), 0 in the
    orientation rows (which hold no a)."""
    e = np.zeros(p)
    e[i] = 1.0
    Ji = jacobian(robot, q, e)
    for r in range(robot.m_pos, Ji.shape[0]):
        for j in range(Ji.shape[1]):
            Ji[r, j] = 0.0
    return Ji


@jit
def abs_det_and_gradient(robot, q, a):
    """d(q, a) and its gradient with respect to a, by Jacobi's formula:
    d det J / d a_i = det(J) tr(J^-1 dJ/da_i), and for w = sqrt(det(J J^T)),
    d w / d a_i = w tr((J J^T)^-1 dJ/da_i J^T)."""
    J = jacobian(robot, q, a)
    p = a.shape[0]
    grad = np.zeros(p)
    if J.shape[0] == J.shape[1]:
        LU, piv, det = lu_factor(J)
        if det == 0.0:
            return 0.0, grad
        for i in range(p):
            Ji = _dJ_da(robot, q, i, p)
            tr = 0.0
            for j in range(Ji.shape[0]):
                tr += lu_solve(LU, piv, Ji[:, j].copy())[j]
            grad[i] = abs(det) * tr
        return abs(det), grad
    A = matmul_t(J, J)
    L, ok = cholesky(A)
    if not ok:
        return 0.0, grad
    w = 1.0
    for r in range(L.shape[0]):
        w *= L[r, r]
    for i in range(p):
        B = matmul_t(_dJ_da(robot, q, i, p), J)
        tr = 0.0
        for j in range(B.shape[0]):
            tr += cholesky_solve(L, B[:, j].copy())[j]
        grad[i] = w * tr
    return w, grad


@jit
def restore(robot, proj, q, a):
    """Return (estimate inside A(q), flag bits); ``a`` is not modified."""
    if not proj.enabled:
        return a, 0
    out = np.minimum(np.maximum(a, proj.lower), proj.upper)
    flag = PROJECTED_BOX if np.any(out != a) else 0
    for _ in range(8):
        d, g = abs_det_and_gradient(robot, q, out)
        if d >= proj.det_floor:
            break
        gg = np.sum(g * g)
        if gg == 0.0:
            break
        flag |= PROJECTED_DET
        out = out + (1.0001 * proj.det_floor - d) / gg * g
        out = np.minimum(np.maximum(out, proj.lower), proj.upper)
    return out, flag


@jit
def project_rate(robot, proj, q, a, rate, h):
    """The projected Euler update a + h * rate, and the flag bits.

    Near the floor (d below 1.05 det_floor) a rate that decreases d loses its component
    along the gradient; the result is clipped to the box.
    """
    nxt = a + h * rate
    if not proj.enabled:
        return nxt, 0
    flag = 0
    d, g = abs_det_and_gradient(robot, q, a)
    along = np.sum(g * rate)
    if d < 1.05 * proj.det_floor and along < 0.0:
        gg = np.sum(g * g)
        if gg > 0.0:
            nxt = a + h * (rate - along / gg * g)
            flag |= PROJECTED_DET
    clipped = np.minimum(np.maximum(nxt, proj.lower), proj.upper)
    if np.any(clipped != nxt):
        flag |= PROJECTED_BOX
    return clipped, flag
