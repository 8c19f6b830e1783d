"""The run folder of a served session: every exchange is a row, as every step of a run is.

The folder has a run folder's format (:mod:`robocosim.runfolder`): scenario.toml,
manifest.json, metrics.json (``incomplete`` while the session goes), timeseries/ streamed
by the master's recorder, and service.log (the dropped requests and the silences), so that
``robocosim report`` works on it. A row holds the run's columns, filled by the same compiled
step (:mod:`cosim.service.controller`), then the request's sequence number, its arrival
time since the first request's and the service's time from arrival to reply sent.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cosim.master import budget
from cosim.master.loop import BLOCK_ROWS, FLUSH_SECONDS, INCOMPLETE, columns, robot_manifest
from cosim.master.metrics import MetricsAccumulator
from cosim.master.pacing import Histogram
from cosim.master.recorder import Recorder
from cosim.scenario import Scenario
from cosim.service import packets
from cosim.service.controller import layout_of
from robocosim import runfolder

#: Time-series columns of a served session, after the run's (name -> unit).
COLUMNS = {"seq": "1", "received": "s", "compute": "s"}
#: Lines of service.log at most (the counts in metrics.json are complete).
LOG_LINES = 10_000


def manifest(scenario: Scenario, cols: dict, service: dict) -> dict:
    """A run's manifest for a session: no FMU (the plant is the client's)."""
    return {
        "robocosim_run": 1,
        "created_utc": runfolder.utc_now(),
        "status": "incomplete",
        "stopped_at_s": None,
        "scenario": {"name": scenario.name, "source": scenario.source,
                     "sha256": runfolder.scenario_hash(scenario.to_toml())},
        "fmu": None,
        "law": {"name": scenario.law.name, "title": scenario.law.title,
                "equations": scenario.law.equations, "command": scenario.law.command},
        "robot": robot_manifest(scenario.model),
        "true_parameters": None,
        "step_order": "served over UDP: y_k from the client's request, law step, u_k in the "
                      "reply; the client holds it over its step",
        "service": service,
        "columns": cols,
        "packages": runfolder.package_versions(),
        "platform": runfolder.environment(),
    }


class Session:
    """Rows, counts and files of one served session in the run folder ``out``."""

    def __init__(self, scenario: Scenario, out: Path, service: dict):
        self.sc = scenario
        self.cols = {**columns(scenario), **COLUMNS}
        budget.check(scenario, Path(out), len(self.cols))
        self.folder = runfolder.prepare(Path(out))
        (self.folder / "scenario.toml").write_text(scenario.to_toml(), encoding="utf-8")
        self.described = manifest(scenario, self.cols, service)
        runfolder.write_json(self.folder / runfolder.MARKER, self.described)
        runfolder.write_json(self.folder / "metrics.json", INCOMPLETE)
        self.recorder = Recorder(self.folder / "timeseries", self.cols, BLOCK_ROWS)
        self.acc = MetricsAccumulator(layout_of(scenario), scenario.data["error_window"],
                                      scenario.law.command == "torque")
        self.seq_col = list(self.cols).index("seq")
        self.row = 0                 # rows of the block not yet written
        self.rows = 0                # rows written
        self.flush_s = FLUSH_SECONDS
        self.compute = Histogram()
        self.dropped = dict.fromkeys((*packets.REASONS, "duplicate", "out_of_order",
                                      "foreign"), 0)
        self.received = 0
        self.silences = 0
        self.longest_silence_s = 0.0
        self._log = open(self.folder / "service.log", "w", encoding="utf-8")
        self._lines = 0

    @property
    def block(self) -> np.ndarray:
        return self.recorder.block

    def full(self) -> bool:
        return self.row == self.block.shape[0]

    def timing(self, seq: int, received: float, compute: float) -> None:
        """The service columns of the row just stepped; the row is then kept."""
        c = self.seq_col
        self.block[self.row, c:c + 3] = (seq, received, compute)
        self.row += 1

    def flush(self) -> None:
        if self.row:
            rows = self.block[:self.row]
            self.acc.update(rows)
            self.compute.add(rows[:, self.seq_col + 2])
            self.recorder.flush(self.row)
            self.rows += self.row
            self.row = 0

    def note(self, line: str) -> None:
        """One line of service.log (the first :data:`LOG_LINES`)."""
        if self._lines < LOG_LINES:
            self._log.write(line + "\n")
            self._lines += 1
            if self._lines == LOG_LINES:
                self._log.write("(further lines left out; metrics.json counts them all)\n")

    def drop(self, reason: str, seconds: float, sender) -> None:
        self.dropped[reason] += 1
        self.note(f"{seconds:.6f} s: dropped a request from {sender[0]}:{sender[1]}: {reason}")

    def finish(self, ctrl, status: str, message: str | None, stopped: float | None,
               diverged: float | None, wall_s: float) -> dict:
        """Write the rows left, metrics.json and the manifest's status; return the metrics."""
        self.flush()
        self._log.close()
        sc = self.sc
        n_ad = sc.model.n_ad if sc.law.adapts_dynamics else 0
        limit = ctrl.task_limit[0] if ctrl.task_limit else None
        metrics = {
            "scenario": sc.name, "law": sc.law.name, "status": status, "message": message,
            "stopped_at_s": stopped, "diverged_at_s": diverged, "max_task_error_m": limit,
            **self.acc.result(),
            "final_ahat_d": ctrl.theta[:n_ad].tolist() if n_ad else None,
            "final_ahat_k": ctrl.theta[n_ad:].tolist(),
            "steps": max(self.rows - 1, 0), "rows": self.rows, "step_s": sc.step,
            "duration_s": sc.duration,
            "requests_received": self.received, "exchanges": self.rows,
            "dropped": dict(self.dropped), "silences": self.silences,
            "longest_silence_s": self.longest_silence_s,
            "compute_p50_s": self.compute.percentile(50),
            "compute_p99_s": self.compute.percentile(99),
            "compute_max_s": self.compute.max if self.compute.n else None,
            "wall_s": wall_s,
        }
        runfolder.write_json(self.folder / "metrics.json", metrics)
        self.described.update(status=status, stopped_at_s=stopped)
        runfolder.write_json(self.folder / runfolder.MARKER, self.described)
        return metrics
