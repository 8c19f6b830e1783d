"""Measuring how fast a run's tracking error decays: its transient, and the slope of log|.|.

With exact parameters and no adaptation the error dx(t) is a transient (from the initial
error) on top of a steady error that the reference and the hold keep alive. On a periodic
reference (a circle, period T = 2 pi / omega) the steady error is periodic too, so it is
read off the run's own last period and subtracted:

    d(t) = dx(t) - dx(t_end - T + ((t - t_end + T) mod T))

which leaves the transient alone, decades below the floor, as long as the last period is
itself steady; d is used only before t_end - 2T, where the subtracted sample lies at least
two periods later (a transient decaying at gamma is then off by a factor
1 - exp(-2 gamma T) at most). Without a period nothing is subtracted and the fit stops where |dx|
reaches ten times the level of the run's last tenth.

The rate is minus the least-squares slope of log|d(t)| over the fit window; the window
starts once the faster modes of the linear model have died (:func:`modal_start`) and ends
where d leaves the usable range or falls below the level.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: A transient below this fraction of its peak is at the level of round-off in the run.
RELATIVE_LEVEL = 1e-9
#: Fewest samples a fit window must hold.
MIN_POINTS = 10
#: Without modes to go by, the window starts when the next-slowest mode has lost this many
#: e-folds to the slowest.
E_FOLDS = 3.0
#: Modes decaying within this factor of the slowest rate count as the slowest.
GROUP = 1.1
#: The fit starts when the faster modes carry less than this share of the error.
SHARE = 0.05


@dataclass(frozen=True)
class Transient:
    """The transient part d (N, n) of an error at times t (N,) (s), usable up to
    ``usable_until`` (s) and meaningful above ``level`` (m); ``subtracted`` says whether a
    periodic steady state was removed."""

    t: np.ndarray
    d: np.ndarray
    usable_until: float
    level: float
    subtracted: bool


@dataclass(frozen=True)
class RateFit:
    """A fitted decay rate (1/s) over ``window`` (s), or None and the ``reason``."""

    rate: float | None
    window: tuple[float, float] | None
    points: int
    reason: str | None = None


def period(trajectory) -> float | None:
    """The reference's period (s): 2 pi / |omega| for a circle, None otherwise."""
    omega = getattr(trajectory, "omega", None)
    if omega is None or not math.isfinite(omega) or omega == 0:
        return None
    return 2.0 * math.pi / abs(omega)


def transient(t, dx, trajectory) -> Transient:
    """Split the error rows ``dx`` (N, n) (m) at times ``t`` (s) as the module says."""
    t, dx = np.asarray(t, dtype=float), np.atleast_2d(np.asarray(dx, dtype=float))
    if t.shape[0] != dx.shape[0] or t.shape[0] < 2:
        raise ValueError(f"transient: expected matching rows of t and dx (at least 2), got "
                         f"{t.shape[0]} and {dx.shape[0]}")
    T, t_end = period(trajectory), float(t[-1])
    if T is not None and t_end - t[0] >= 3.0 * T:
        start = t_end - T
        last = t >= start - 1e-9 * T
        phase = start + np.mod(t - start, T)
        steady = np.column_stack([np.interp(phase, t[last], dx[last, i])
                                  for i in range(dx.shape[1])])
        d = dx - steady
        peak = float(np.max(np.linalg.norm(d, axis=1)))
        early = t[t < start - T * (1.0 + 1e-9)]
        until = float(early[-1]) if early.size else float(t[0]) - 1.0
        return Transient(t, d, until, RELATIVE_LEVEL * peak, True)
    tail = t >= t[0] + 0.9 * (t_end - t[0])
    level = 10.0 * float(np.max(np.linalg.norm(dx[tail], axis=1)))
    return Transient(t, dx, t_end, level, False)


def fit_start(t0: float, rates) -> float:
    """When the slowest mode dominates, from the rates alone: t0 + E_FOLDS / (r2 - r1) for
    the slowest rate r1 and the first one beyond GROUP r1 (1/s); t0 if there is none."""
    rates = np.sort(np.asarray(rates, dtype=float))
    faster = rates[rates > GROUP * rates[0]]
    return float(t0) if faster.size == 0 else float(t0 + E_FOLDS / (faster[0] - rates[0]))


def modal_start(A, C, zeta0, h: float, t0: float, horizon: float) -> float:
    """When the slowest modes of the loop x_{k+1} = A x_k, e = C x, started from ``zeta0``,
    carry all but SHARE of the error: the first t0 + k h after which the faster modes'
    summed contributions stay below SHARE of the slowest ones'.

    Modes within GROUP of the slowest rate count as slowest (they cannot be told apart
    over a run). A defective A (no eigenbasis) falls back to :func:`fit_start`.
    """
    lam, V = np.linalg.eig(np.asarray(A, dtype=float))
    rates = -np.log(np.abs(lam)) / h
    if np.linalg.cond(V) > 1e8:
        return fit_start(t0, rates)
    c = np.linalg.solve(V, np.asarray(zeta0, dtype=float))
    size = np.linalg.norm(np.asarray(C) @ (V * c), axis=0)
    slow = rates <= GROUP * rates.min()
    k = np.arange(int(horizon / h) + 1)[:, None]
    share = np.abs(lam)[None, :] ** k * size[None, :]
    ok = share[:, ~slow].sum(axis=1) <= SHARE * share[:, slow].sum(axis=1)
    if ok.all():
        return float(t0)
    bad = np.flatnonzero(~ok)
    return float(t0 + (bad[-1] + 1) * h)


def fit_rate(tr: Transient, start: float) -> RateFit:
    """Decay rate (1/s) of |d| from ``start`` (s) while d is usable and above its level."""
    norm = np.linalg.norm(tr.d, axis=1)
    inside = (tr.t >= start - 1e-12) & (tr.t <= tr.usable_until + 1e-12)
    idx = np.flatnonzero(inside)
    if idx.size == 0:
        return RateFit(None, None, 0, f"no samples between t = {start:.3g} s and "
                                      f"{tr.usable_until:.3g} s")
    below = np.flatnonzero(~(norm[idx] > tr.level))
    if below.size:
        idx = idx[:below[0]]
    if idx.size < MIN_POINTS:
        return RateFit(None, None, int(idx.size),
                       f"only {idx.size} samples above {tr.level:.3g} m from t = "
                       f"{start:.3g} s; need {MIN_POINTS}")
    slope = np.polyfit(tr.t[idx], np.log(norm[idx]), 1)[0]
    return RateFit(float(-slope), (float(tr.t[idx[0]]), float(tr.t[idx[-1]])), int(idx.size))
