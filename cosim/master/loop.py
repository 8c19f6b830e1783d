"""The co-simulation master: one fixed communication step at a time (docs/step-contract.md).

    t_k = t0 + k h                      (integer step counter; never t += h)
    y_k = plant outputs at t_k
    r_k = trajectory(t_k)
    u_k, theta_{k+1}, diag_k = law step(params, theta_k, y_k, r_k, h)
    plant.set(u_k); plant.do_step(t_k, h)     (u_k held over [t_k, t_k + h])
    record(t_k, y_k, r_k, u_k, theta_k, diag_k)

The controller acts on y_k at once: the loop has the hold's half-step lag but no extra
one-step delay. Rows k = 0..N are recorded (N = duration / h doSteps; the last row has no
step after it). A law or limit verdict ends the run as ``diverged`` at t_k; an FMU error
ends it as ``failed``; either way every row up to it is on disk.
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from controller._jit import compiled_for
from cosim import fmu as fmu_access
from cosim.master import cycle as cyc
from cosim.master.metrics import MetricsAccumulator
from cosim.master.recorder import Recorder
from cosim.plant import setup as plant_setup
from cosim.scenario import Scenario
from robocosim import runfolder
from robocosim.errors import FmuError

BLOCK_ROWS = 8192
FLUSH_SECONDS = 0.5
#: metrics.json while a run goes; a run that was killed keeps it.
INCOMPLETE = {"status": "incomplete",
              "message": "the run did not finish: it is still running or was killed"}


def columns(scenario: Scenario) -> dict[str, str]:
    """Time-series columns and their units, in record order (:func:`cosim.master.cycle.layout`)."""
    m, torque = scenario.model, scenario.law.command == "torque"
    idx = range(1, m.n + 1)
    cols = {"step": "1", "t": "s"}
    for sig, unit in (("q", "rad"), ("qd", "rad/s"), ("x", "m"), ("xd", "m/s"),
                      ("x_d", "m"), ("xd_d", "m/s"), ("xdd_d", "m/s2")):
        cols.update({f"{sig}{i}": unit for i in idx})
    cols.update({f"tau{i}" if torque else f"qd_cmd{i}": "N.m" if torque else "rad/s"
                 for i in idx})
    if scenario.law.adapts_dynamics:
        cols.update({f"ahat_d{i}": "model" for i in range(1, m.n_ad + 1)})
    cols.update({f"ahat_k{i}": "m" for i in range(1, m.n_ak + 1)})
    for sig, unit in (("dx", "m"), ("dxd", "m/s"), ("s", "rad/s")):
        cols.update({f"{sig}{i}": unit for i in idx})
    cols.update({"det_J_hat": "m2", "projected": "1", "status": "1"})
    return cols


@dataclass
class RunResult:
    """A finished run: its folder and metrics."""

    folder: Path
    metrics: dict

    @property
    def status(self) -> str:
        return self.metrics["status"]

    def timeseries(self):
        return runfolder.RunFolder(self.folder).timeseries()


def manifest(scenario: Scenario, setup: plant_setup.PlantSetup, cols: dict) -> dict:
    info = setup.info
    text = scenario.to_toml()
    return {
        "robocosim_run": 1,
        "created_utc": runfolder.utc_now(),
        "scenario": {"name": scenario.name, "source": scenario.source,
                     "sha256": runfolder.scenario_hash(text)},
        "fmu": {"path": str(info.path), "name": info.name, "sha256": info.sha256,
                "guid": info.guid, "fmi_version": info.fmi_version,
                "model_name": info.model_name, "description": info.description,
                "generation_tool": info.generation_tool, "interface": setup.interface,
                "isolated": setup.isolate,
                "port_map": setup.ports.source, "parameters": setup.parameters},
        "law": {"name": scenario.law.name, "title": scenario.law.title,
                "equations": scenario.law.equations, "command": scenario.law.command},
        "robot": {"model": scenario.model.name, "ak_names": scenario.model.ak_names,
                  "ad_names": scenario.model.ad_names},
        "true_parameters": setup.true_parameters,
        "step_order": "sample y_k, law step, set u_k, doStep(t_k, h); zero-order hold",
        "columns": cols,
        "packages": runfolder.package_versions(),
        "platform": runfolder.environment(),
    }


class _Loop:
    """The inner loop over blocks of rows; owns no files."""

    def __init__(self, scenario: Scenario, setup, plant, recorder: Recorder,
                 metrics: MetricsAccumulator):
        self.sc, self.plant, self.rec, self.metrics = scenario, plant, recorder, metrics
        n = scenario.model.n
        ports = setup.ports
        ys, yo = ports.output_scaling()
        inp = ports.input_for(scenario.law.command)
        lim = scenario.data["limits"]
        self.cols = cyc.layout(n, scenario.theta0.size)
        self.conv = cyc.conversions(ys, yo, inp.scale, inp.offset, lim["max_task_error_m"],
                                    lim["max_joint_speed_rad_s"], lim["max_abs_command"])
        self.theta = scenario.theta0.astype(float).copy()
        self.theta_next = np.empty_like(self.theta)
        self.step_fn = compiled_for(cyc.cycle, scenario.params, self.conv, self.theta.copy(),
                                    self.theta_next.copy(), plant.y.copy(), plant.u.copy(),
                                    recorder.block.copy(), 0, scenario.step)
        self.k = 0                       # rows recorded so far
        self.steps = 0                   # doSteps completed
        self.verdict = (0, None)         # (status code, t)

    def _prefill(self, rows: int) -> None:
        block, sc = self.rec.block, self.sc
        steps = self.k + np.arange(rows)
        t = sc.start_time + steps * sc.step
        block[:rows, 0] = steps
        block[:rows, 1] = t
        block[:rows, self.cols.r:self.cols.u] = sc.trajectory.sample(t)

    def block(self, last_row: int, on_rows) -> bool:
        """Run one block; return False once the run is over (end, divergence or error)."""
        rows = min(self.rec.block.shape[0], last_row + 1 - self.k)
        self._prefill(rows)
        plant, h, t0, k0 = self.plant, self.sc.step, self.sc.start_time, self.k
        read, write, advance = plant.read, plant.write, plant.step
        params, conv, theta, nxt, y, u, block = (self.sc.params, self.conv, self.theta,
                                                 self.theta_next, plant.y, plant.u,
                                                 self.rec.block)
        step_fn, monotonic = self.step_fn, time.monotonic
        deadline = monotonic() + FLUSH_SECONDS
        done = stepped = 0
        try:
            for row in range(rows):
                read()
                status = step_fn(params, conv, theta, nxt, y, u, block, row, h)
                done = row + 1
                if status:
                    self.verdict = (int(status), t0 + (k0 + row) * h)
                    break
                if k0 + row == last_row:
                    break
                write()
                advance(t0 + (k0 + row) * h, h)
                stepped += 1
                if (row & 255) == 255 and monotonic() > deadline:
                    break
        finally:
            self.steps += stepped
            self._commit(done, on_rows)
        return self.verdict[0] == 0 and self.k <= last_row

    def _commit(self, rows: int, on_rows) -> None:
        if rows:
            self.metrics.update(self.rec.block[:rows])
            self.rec.flush(rows)
            self.k += rows
            on_rows(rows)


def run(scenario: Scenario, out: str | Path, *, progress: bool = True) -> RunResult:
    """Run ``scenario`` and write its run folder ``out``; return its metrics.

    Raises only for bad input found before the run starts (ScenarioError, PortMapError,
    FmuOpenError); nothing is written then. Anything that goes wrong once the run has
    started is a status in metrics.json, with the data up to it kept.
    """
    setup = plant_setup.prepare(scenario)
    cols = columns(scenario)
    wall0 = time.perf_counter()
    log = fmu_access.MessageLog()
    plant = fmu_access.open_plant(setup.info, setup.inputs, setup.outputs, setup.parameters,
                                  start_time=scenario.start_time, log=log,
                                  interface=setup.interface, isolate=setup.isolate)
    try:
        plant.read()
        ys, yo = setup.ports.output_scaling()
        plant_setup.check_initial_state(scenario, setup, ys * plant.y + yo)
        folder = runfolder.prepare(Path(out))
        (folder / "scenario.toml").write_text(scenario.to_toml(), encoding="utf-8")
        runfolder.write_json(folder / runfolder.MARKER, manifest(scenario, setup, cols))
        runfolder.write_json(folder / "metrics.json", INCOMPLETE)
        with open(folder / "fmu.log", "w", encoding="utf-8") as log_file:
            log.attach(log_file)
            metrics = _simulate(scenario, setup, plant, folder, cols, progress)
            log.sink = None
    finally:
        plant.close()
    metrics["wall_s"] = time.perf_counter() - wall0
    runfolder.write_json(folder / "metrics.json", metrics)
    return RunResult(folder, metrics)


def _simulate(scenario, setup, plant, folder, cols, progress) -> dict:
    recorder = Recorder(folder / "timeseries", cols, BLOCK_ROWS)
    acc = MetricsAccumulator(cyc.layout(scenario.model.n, scenario.theta0.size),
                             scenario.model.n, scenario.data["error_window"],
                             scenario.law.command == "torque")
    with _slow_notice(f"compiling {scenario.law.name} for {scenario.model.name} (numba; "
                      f"cached after the first run)...", progress):
        loop = _Loop(scenario, setup, plant, recorder, acc)
    bar = _progress(scenario, progress)
    failure = None
    try:
        while loop.block(scenario.steps, bar.update):
            pass
    except FmuError as exc:
        failure = str(exc)
    except KeyboardInterrupt:
        failure = "interrupted by the user"
    finally:
        bar.close()
    return _metrics(scenario, loop, acc, failure)


def _metrics(scenario, loop: _Loop, acc: MetricsAccumulator, failure: str | None) -> dict:
    code, t_div = loop.verdict
    status = "failed" if failure else ("diverged" if code else "ok")
    n_ad = scenario.model.n_ad if scenario.law.adapts_dynamics else 0
    return {
        "scenario": scenario.name,
        "law": scenario.law.name,
        "status": status,
        "message": failure or (cyc.STATUS_NAMES[code] if code else None),
        "diverged_at_s": t_div,
        **acc.result(),
        "final_ahat_d": loop.theta[:n_ad].tolist() if n_ad else None,
        "final_ahat_k": loop.theta[n_ad:].tolist(),
        "steps": loop.steps,
        "rows": loop.k,
        "step_s": scenario.step,
        "duration_s": scenario.duration,
    }


@contextlib.contextmanager
def _slow_notice(message: str, enabled: bool, after_s: float = 2.0):
    """Say ``message`` on stderr if the block takes longer than ``after_s``."""
    timer = threading.Timer(after_s, lambda: print(message, file=sys.stderr, flush=True))
    if enabled:
        timer.start()
    try:
        yield
    finally:
        timer.cancel()


class _NoBar:
    def update(self, rows):
        pass

    def close(self):
        pass


def _progress(scenario: Scenario, enabled: bool):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=scenario.steps + 1, unit="step", delay=1.0, leave=False,
                desc=scenario.name, mininterval=0.5)
