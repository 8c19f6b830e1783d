"""Evaluating raw columns at many states, for the identification of the base sets.

The C kernels do the work (:class:`controller.native.robot.NativeRobot`, compiled once per
installation): no JIT compile in a derivation. ``ROBOCOSIM_KERNELS=numba`` runs the numba
reference instead (:mod:`controller.robots.backend`).
"""

from __future__ import annotations

import numpy as np

from controller.robots.backend import kernels_for


def _poses(kernels, data, q):
    if hasattr(kernels, "poses"):
        return kernels.poses(q)
    from controller.robots import kernels as reference

    return reference.poses(data, np.ascontiguousarray(q, float))


def tip_columns(data, states) -> np.ndarray:
    """Rows of the tip's position columns P_tip[1..L] (task rows) at each state's q."""
    kernels = kernels_for(data)
    rows = []
    for q, *_ in states:
        P = _poses(kernels, data, q)[3]
        rows.append(P[data.tip, 1:, :][:, data.task_rows].T)
    return np.vstack(rows)


def regressor_rows(data, states) -> np.ndarray:
    """Rows of the regressor of every column of ``data`` at each (q, qd, z, zd)."""
    kernels = kernels_for(data)
    if hasattr(kernels, "regressor"):
        return np.vstack([kernels.regressor(q, qd, z, zd, True) for q, qd, z, zd in states])
    from controller.robots import kernels as reference

    return np.vstack([reference.regressor(data, q, qd, z, zd, True)
                      for q, qd, z, zd in states])


def still_joints(data, a_k, qs) -> list[int]:
    """The joints whose column of J(q, a_k) is zero (relative to J's largest entry) at
    every q: joints that do not move the task point at all."""
    kernels = kernels_for(data)
    moving = np.zeros(data.n, dtype=bool)
    for q in qs:
        J = np.abs(kernels.jacobian(q, a_k))
        moving |= J.max(axis=0) > 1e-9 * max(float(J.max()), 1e-300)
    return [j for j in range(data.n) if not moving[j]]


def singular_values(data, a_k, qs) -> np.ndarray:
    """sigma_min / sigma_max of J(q, a_k) at each q."""
    kernels = kernels_for(data)
    out = []
    for q in qs:
        sv = np.linalg.svd(kernels.jacobian(q, a_k), compute_uv=False)
        out.append(sv[-1] / sv[0] if sv[0] > 0 else 0.0)
    return np.array(out)
