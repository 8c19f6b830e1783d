"""Run metrics accumulated block by block, so that no run is ever held in memory.

A run's rows reach :meth:`MetricsAccumulator.update` in blocks whose sizes depend on the wall
clock (the master flushes every fraction of a second), so every sum here runs left to right
over the rows (:func:`_add`): the metrics have the same bits however the rows were split.
"""

from __future__ import annotations

import math

import numpy as np

from cosim.master.layout import Layout


class MetricsAccumulator:
    """Error, command and det(J_hat) statistics over the blocks of a run.

    The task error is |x - x_d| over the position rows (m); with an orientation task, the
    orientation error |dx| over its three rows (rad, the rotation vector the law computes)
    is accounted the same way under ``*_err_rad``.

    Parameters
    ----------
    cols : Layout
        Record layout (:func:`cosim.master.layout.layout`).
    window : (float, float)
        Error window (s), inclusive at both ends.
    torque : bool
        Whether u is a torque (N.m); for velocity laws it is qd_cmd (rad/s).
    """

    def __init__(self, cols: Layout, window, torque: bool):
        self.cols, self.n, self.window, self.torque = cols, cols.n, tuple(window), torque
        self.orient = cols.m > cols.m_pos
        self.err = _Series()
        self.rot = _Series()
        self.peak_u = 0.0
        self.peak_u_window = 0.0
        self.sum_u_sq = 0.0
        self.rows = 0
        self.min_det = math.inf

    def update(self, block: np.ndarray) -> None:
        """Account for rows of the record (only rows with status 0 carry a command)."""
        c, n = self.cols, self.n
        ok = block[:, c.status] == 0
        t = block[:, 1]
        err = np.linalg.norm(block[:, c.x:c.x + c.m_pos] - block[:, c.r:c.r + c.m_pos], axis=1)
        inside = (t >= self.window[0] - 1e-9) & (t <= self.window[1] + 1e-9)
        self.err.update(err, inside)
        if self.orient:
            rot = np.linalg.norm(block[:, c.diag + c.m_pos:c.diag + c.m], axis=1)
            rot[~ok] = np.nan
            self.rot.update(rot, inside)
        u = np.abs(block[ok, c.u:c.u + n])
        if u.size:
            self.peak_u = max(self.peak_u, float(u.max()))
            self.sum_u_sq = _add(self.sum_u_sq, u**2)
            self.rows += int(ok.sum())
            u_in = u[(inside & np.isfinite(err))[ok]]
            if u_in.size:
                self.peak_u_window = max(self.peak_u_window, float(u_in.max()))
        det = np.abs(block[ok, c.diag + 2 * c.m + n])
        if det.size:
            self.min_det = min(self.min_det, float(det.min()))

    def result(self) -> dict:
        """The error and command metrics (names with their SI units)."""
        full = self.err.count > 0
        rms_u = math.sqrt(self.sum_u_sq / (self.rows * self.n)) if self.rows else None
        out = {"error_window_s": list(self.window), **self.err.result("m")}
        if self.orient:
            out.update(self.rot.result("rad"))
        out["min_abs_det_Jhat"] = None if math.isinf(self.min_det) else self.min_det
        key = "tau_Nm" if self.torque else "qd_cmd_rad_s"
        out[f"peak_abs_{key}"] = self.peak_u if self.rows else None
        out[f"peak_abs_{key}_in_window"] = self.peak_u_window if full else None
        out[f"rms_{key}"] = rms_u
        if not self.torque:
            out["peak_abs_tau_Nm"] = None
        return out


def _add(total: float, values: np.ndarray) -> float:
    """total + values[0] + values[1] + ... in that order (row-major): numpy's sum adds
    pairwise within one call, which would make the result depend on the block sizes."""
    if values.size == 0:
        return total
    return float(np.cumsum(np.concatenate(([total], values.reshape(-1))))[-1])


class _Series:
    """max, RMS (over the window) and last finite value of one error signal."""

    def __init__(self):
        self.max = 0.0
        self.sum_sq = 0.0
        self.count = 0
        self.last = math.nan

    def update(self, err: np.ndarray, inside: np.ndarray) -> None:
        inside = inside & np.isfinite(err)
        if inside.any():
            self.max = max(self.max, float(err[inside].max()))
            self.sum_sq = _add(self.sum_sq, err[inside] ** 2)
            self.count += int(inside.sum())
        if np.isfinite(err).any():
            self.last = float(err[np.isfinite(err)][-1])

    def result(self, unit: str) -> dict:
        full = self.count > 0
        return {f"max_err_{unit}": self.max if full else None,
                f"rms_err_{unit}": math.sqrt(self.sum_sq / self.count) if full else None,
                f"final_err_{unit}": None if math.isnan(self.last) else self.last}
