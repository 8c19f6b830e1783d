"""Gain design for the estimated-inertia law (paper Sec. IV) and Controller I's constant K.

Per task axis the certainty-equivalence loop is the double integrator x'' = u with state
feedback u = -k_p dx - k_v dx' (:mod:`controller.linear`):

    k_p = alpha lambda_c,   k_v = alpha + lambda_c,   poles -alpha, -lambda_c

so (alpha, lambda_c) follow from desired poles by pole placement (``control.place``, or
``control.acker`` for a repeated pole, which ``place`` refuses for one input), checked
against that closed form. A required rate gamma* gives lambda_c = alpha = gamma* (the
paper's choice). Sampled with a hold at period h the loop's poles are not exp(-alpha h),
exp(-lambda_c h); :func:`place_sampled_gains` places the poles of the sampled loop instead.

With constant gain K (Controller I), V1 = s^T M s / 2 gives V1' = -s^T K s, so s decays no
slower than lambda_min(K) / lambda_max(M(q)) (the paper's remark after Theorem 3).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import control
import numpy as np


#: Relative tolerance of the check of placed gains against the closed form.
CLOSED_FORM_RTOL = 1e-8


@dataclass(frozen=True)
class Design:
    """Gains of the estimated-inertia law for given task-axis poles.

    alpha, lambda_c (1/s); k_p = alpha lambda_c (1/s2), k_v = alpha + lambda_c (1/s): the
    state feedback on the task-axis double integrator; poles (1/s) as requested.
    """

    alpha: float
    lambda_c: float
    k_p: float
    k_v: float
    poles: tuple[float, float]


def task_axis_plant() -> control.StateSpace:
    """The task-space double integrator of one axis: state [dx, dx'], input dx''."""
    return control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])


def _place(A, B, poles) -> np.ndarray:
    if len(set(np.round(poles, 12))) < len(poles):
        return np.asarray(control.acker(A, B, poles), dtype=float).ravel()
    return np.asarray(control.place(A, B, poles), dtype=float).ravel()


def _split(k_p: float, k_v: float, where: str) -> tuple[float, float]:
    """(alpha, lambda_c) as the roots of s^2 + k_v s + k_p, slower first."""
    disc = k_v**2 - 4.0 * k_p
    if disc < -CLOSED_FORM_RTOL * k_v**2:
        raise ValueError(f"{where}: k_p = {k_p:.6g}, k_v = {k_v:.6g} give complex poles; "
                         f"the law realises only real poles -alpha, -lambda_c")
    root = np.sqrt(max(disc, 0.0))
    return (k_v - root) / 2.0, (k_v + root) / 2.0


def _real_stable(poles) -> tuple[float, float]:
    poles = np.asarray(poles, dtype=complex).ravel()
    if poles.size != 2:
        raise ValueError(f"poles: expected 2 (-alpha, -lambda_c), got {poles.size}")
    if np.any(np.abs(poles.imag) > 0) or np.any(poles.real >= 0):
        raise ValueError(f"poles: expected two real negative numbers (-alpha, -lambda_c); "
                         f"got {poles.tolist()}")
    return float(poles[0].real), float(poles[1].real)


def place_gains(poles) -> Design:
    """(alpha, lambda_c) whose task-axis poles are ``poles`` = (-alpha, -lambda_c).

    The feedback comes from pole placement; alpha and lambda_c are read back from it as the
    roots of s^2 + k_v s + k_p (alpha the one nearer the first pole) and checked against
    the requested poles and the closed form k_p = alpha lambda_c, k_v = alpha + lambda_c.

    Raises
    ------
    ValueError
        For complex or non-negative poles (the law's structure gives real ones only).
    """
    p_alpha, p_lambda = _real_stable(poles)
    plant = task_axis_plant()
    k_p, k_v = (float(k) for k in _place(plant.A, plant.B, [p_alpha, p_lambda]))
    slow, fast = _split(k_p, k_v, f"poles {[p_alpha, p_lambda]}")
    alpha, lambda_c = (slow, fast) if abs(slow + p_alpha) <= abs(fast + p_alpha) else (fast, slow)
    scale = max(abs(p_alpha), abs(p_lambda))
    closed = np.array([alpha * lambda_c, alpha + lambda_c])
    if (not np.allclose([-alpha, -lambda_c], [p_alpha, p_lambda], rtol=0,
                        atol=1e-6 * scale)
            or not np.allclose([k_p, k_v], closed, rtol=CLOSED_FORM_RTOL)):
        raise ArithmeticError(f"pole placement gave k_p = {k_p}, k_v = {k_v}: poles "
                              f"{[-alpha, -lambda_c]}, requested {[p_alpha, p_lambda]}")
    return Design(float(alpha), float(lambda_c), k_p, k_v, (p_alpha, p_lambda))


def design_for_rate(rate: float, separation: float = 1.0) -> Design:
    """Gains for a required rate gamma* (1/s): alpha = gamma*, lambda_c = separation gamma*.

    ``separation = 1`` is the paper's lambda_c = alpha = gamma* (Theorem 3's rate is
    min(lambda_c, alpha)); a larger one puts the inner s loop faster.
    """
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"rate: expected a positive number (1/s), got {rate!r}")
    if not (np.isfinite(separation) and separation >= 1):
        raise ValueError(f"separation: expected a number >= 1, got {separation!r}")
    return place_gains([-rate, -separation * rate])


def place_sampled_gains(z_poles, h: float) -> Design:
    """(alpha, lambda_c) whose *sampled* task-axis loop (ZOH at ``h`` s, no delay) has the
    z-plane poles ``z_poles``: ``control.place`` on the ZOH-discretised double integrator.

    Raises
    ------
    ValueError
        If the poles are not inside the unit disc, or the gains they need are not of the
        law's form (complex alpha, lambda_c).
    """
    z = np.asarray(z_poles, dtype=complex).ravel()
    if z.size != 2 or np.any(np.abs(z) >= 1) or np.any(np.abs(z.imag) > 0):
        raise ValueError(f"z_poles: expected two real poles inside the unit disc, got "
                         f"{z.tolist()}")
    plant = control.c2d(task_axis_plant(), h, method="zoh")
    k_p, k_v = _place(plant.A, plant.B, z.real)
    alpha, lambda_c = _split(float(k_p), float(k_v), f"z_poles {z.real.tolist()} at h = {h} s")
    return Design(float(alpha), float(lambda_c), float(k_p), float(k_v),
                  (-float(alpha), -float(lambda_c)))


def workspace_inertias(model, a_d, points_per_joint: int | None = None) -> np.ndarray:
    """M(q) (N.m.s2/rad) over a grid of every joint in [-pi, pi): (N, n, n).

    The grid has ``points_per_joint`` values per joint (default: about 10000 in all).
    """
    n = model.n
    m = points_per_joint or max(8, int(round(10000 ** (1.0 / n))))
    axis = np.linspace(-np.pi, np.pi, m, endpoint=False)
    a_d = np.asarray(a_d, dtype=float)
    return np.array([model.inertia(np.array(q), a_d)
                     for q in itertools.product(axis, repeat=n)])


def constant_gain_rate_bound(K, inertias) -> float:
    """lambda_min(K) / max over the configurations of lambda_max(M) (1/s).

    Parameters
    ----------
    K : (n, n) array_like
        Constant joint-space gain (N.m.s/rad), symmetric positive definite.
    inertias : (N, n, n) array_like
        M at the configurations considered.
    """
    K = np.atleast_2d(np.asarray(K, dtype=float))
    top = max(float(np.linalg.eigvalsh(M)[-1]) for M in np.asarray(inertias, dtype=float))
    return float(np.linalg.eigvalsh(0.5 * (K + K.T))[0]) / top


def constant_gain_for_rate(rate: float, inertias) -> float:
    """The smallest k (N.m.s/rad) with K = k I meeting s's bound ``rate`` (1/s):
    k = rate * max lambda_max(M)."""
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"rate: expected a positive number (1/s), got {rate!r}")
    return rate * max(float(np.linalg.eigvalsh(M)[-1]) for M in np.asarray(inertias, float))
