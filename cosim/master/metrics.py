"""Run metrics accumulated block by block, so that no run is ever held in memory."""

from __future__ import annotations

import math

import numpy as np

from cosim.master.cycle import Layout


class MetricsAccumulator:
    """Error, torque and det(J_hat) statistics over the blocks of a run.

    Parameters
    ----------
    cols : Layout
        Record layout (:func:`cosim.master.cycle.layout`).
    n : int
        Joints (= task coordinates).
    window : (float, float)
        Error window (s), inclusive at both ends.
    torque : bool
        Whether u is a torque (N.m); for velocity laws it is qd_cmd (rad/s).
    """

    def __init__(self, cols: Layout, n: int, window, torque: bool):
        self.cols, self.n, self.window, self.torque = cols, n, tuple(window), torque
        self.max_err = 0.0
        self.sum_sq = 0.0
        self.count = 0
        self.peak_u = 0.0
        self.peak_u_window = 0.0
        self.sum_u_sq = 0.0
        self.rows = 0
        self.min_det = math.inf
        self.last_err = math.nan

    def update(self, block: np.ndarray) -> None:
        """Account for rows of the record (only rows with status 0 carry a command)."""
        c, n = self.cols, self.n
        ok = block[:, c.status] == 0
        t = block[:, 1]
        err = np.linalg.norm(block[:, c.y + 2 * n:c.y + 3 * n] - block[:, c.r:c.r + n], axis=1)
        inside = (t >= self.window[0] - 1e-9) & (t <= self.window[1] + 1e-9) & np.isfinite(err)
        if inside.any():
            self.max_err = max(self.max_err, float(err[inside].max()))
            self.sum_sq += float(np.sum(err[inside] ** 2))
            self.count += int(inside.sum())
        if np.isfinite(err).any():
            self.last_err = float(err[np.isfinite(err)][-1])
        u = np.abs(block[ok, c.u:c.u + n])
        if u.size:
            self.peak_u = max(self.peak_u, float(u.max()))
            self.sum_u_sq += float(np.sum(u**2))
            self.rows += int(ok.sum())
            u_in = u[inside[ok]]
            if u_in.size:
                self.peak_u_window = max(self.peak_u_window, float(u_in.max()))
        det = np.abs(block[ok, c.diag + 3 * n])
        if det.size:
            self.min_det = min(self.min_det, float(det.min()))

    def result(self) -> dict:
        """The error and command metrics (names with their SI units)."""
        full = self.count > 0
        rms_u = math.sqrt(self.sum_u_sq / (self.rows * self.n)) if self.rows else None
        out = {
            "error_window_s": list(self.window),
            "max_err_m": self.max_err if full else None,
            "rms_err_m": math.sqrt(self.sum_sq / self.count) if full else None,
            "final_err_m": None if math.isnan(self.last_err) else self.last_err,
            "min_abs_det_Jhat": None if math.isinf(self.min_det) else self.min_det,
        }
        key = "tau_Nm" if self.torque else "qd_cmd_rad_s"
        out[f"peak_abs_{key}"] = self.peak_u if self.rows else None
        out[f"peak_abs_{key}_in_window"] = self.peak_u_window if full else None
        out[f"rms_{key}"] = rms_u
        if not self.torque:
            out["peak_abs_tau_Nm"] = None
        return out
