"""Measures the suite report compares runs by, computed from every recorded row.

Each is defined in its docstring and stated in the report next to its numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reports import series
from reports.loading import folder_error_columns

#: Convergence level, as a fraction of the initial error |Δx(0)|.
SETTLE_FRACTION = 0.2


def convergence_time(t: np.ndarray, err: np.ndarray, level: float) -> float | None:
    """The first time after which ``err`` stays at or below ``level`` to the end of the run.

    Returns ``t[0]`` if it never exceeds the level and None if it exceeds it on the last
    row (it never settled within the run). Non-finite errors count as above the level.
    """
    above = np.flatnonzero(~(err <= level))
    if above.size == 0:
        return float(t[0])
    if above[-1] == err.size - 1:
        return None
    return float(t[above[-1] + 1])


def axis_peaks(t: np.ndarray, dx: np.ndarray, window) -> np.ndarray | None:
    """max |Δx_i| over ``window`` (inclusive) for each task axis i; None if no row is in it.

    ``dx`` has one row per task axis.
    """
    inside = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    if not inside.any():
        return None
    return np.max(np.abs(dx[:, inside]), axis=1)


def axis_imbalance(peaks: np.ndarray | None) -> float | None:
    """Largest over smallest per-axis peak error: 1 when the error is the same along every
    task axis, larger when one direction lags; None if undefined."""
    if peaks is None or not np.all(np.isfinite(peaks)) or peaks.min() <= 0:
        return None
    return float(peaks.max() / peaks.min())


@dataclass
class ErrorMeasures:
    """Convergence and uniformity of one run's task-space error (SI units)."""

    initial_err_m: float
    level_m: float
    convergence_s: float | None
    axis_peaks_m: list[float] | None
    imbalance: float | None
    ended_s: float


def error_measures(folder: Path, window) -> ErrorMeasures:
    """The :class:`ErrorMeasures` of the run in ``folder`` over its error ``window``."""
    names, _ = folder_error_columns(folder)      # positions (m); rotation rows aside
    data = series.full(folder, ["t", *names])
    t = data["t"]
    dx = np.vstack([data[c] for c in names])
    err = np.sqrt(np.sum(dx**2, axis=0))
    level = SETTLE_FRACTION * float(err[0])
    peaks = axis_peaks(t, dx, window) if window else None
    return ErrorMeasures(float(err[0]), level,
                         convergence_time(t, err, level) if level > 0 else None,
                         None if peaks is None else peaks.tolist(), axis_imbalance(peaks),
                         float(t[-1]))
