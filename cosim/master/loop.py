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

from cosim import fmu as fmu_access
from cosim.master import budget
from cosim.master import layout, native_loop, pacing
from controller.laws.base import sizes_of
from cosim.master.metrics import MetricsAccumulator
from cosim.master.recorder import NullRecorder, Recorder
from cosim.master.watch import RunWatch
from cosim.plant import setup as plant_setup
from cosim.scenario import Scenario
from robocosim import runfolder
from robocosim.errors import FmuError

BLOCK_ROWS = 8192
#: Longest wall time between flushes with the FMU in this process (s): a crash of its
#: binary loses at most the rows of the last FLUSH_SECONDS (and one step).
FLUSH_SECONDS = 0.1
#: The same with the FMU in a worker process, whose crash leaves the master running (s).
ISOLATED_FLUSH_SECONDS = 0.5
#: The most characters of the FMU's messages written to fmu.log.
FMU_LOG_CHARS = 10_000_000
#: metrics.json while a run goes; a run that was killed keeps it.
INCOMPLETE = {"status": "incomplete",
              "message": "the run did not finish: it is still running or was killed"}


#: Units of the joint columns by joint kind: q, qd (and s), tau, qd_cmd.
JOINT_UNITS = {"revolute": ("rad", "rad/s", "N.m", "rad/s"),
               "prismatic": ("m", "m/s", "N", "m/s")}


def robot_manifest(model) -> dict:
    """The manifest's ``robot`` entry: the model, its parameters' names, joints and task."""
    return {"model": model.name, "ak_names": model.ak_names, "ad_names": model.ad_names,
            "joints": model.n, "task": list(model.task_names),
            "redundant": bool(model.redundant)}


def columns(scenario: Scenario) -> dict[str, str]:
    """Time-series columns and their units, in record order (:func:`cosim.master.layout.layout`)."""
    m, torque = scenario.model, scenario.law.command == "torque"
    idx = range(1, m.n + 1)
    joint = [JOINT_UNITS[m.joint_kind(i - 1)] for i in idx]
    sz = sizes_of(m)
    names, units = layout.task_names(sz), layout.task_units(sz)
    cols = {"step": "1", "t": "s"}
    cols.update({f"q{i}": joint[i - 1][0] for i in idx})
    cols.update({f"qd{i}": joint[i - 1][1] for i in idx})
    for sig in ("x", "xd", "x_d", "xd_d", "xdd_d"):
        cols.update(dict(zip(names[sig], units[sig])))
    cols.update({f"tau{i}" if torque else f"qd_cmd{i}": joint[i - 1][2 if torque else 3]
                 for i in idx})
    if scenario.law.adapts_dynamics:
        cols.update({f"ahat_d{i}": "model" for i in range(1, m.n_ad + 1)})
    cols.update({f"ahat_k{i}": "m" for i in range(1, m.n_ak + 1)})
    for sig in ("dx", "dxd"):
        cols.update(dict(zip(names[sig], units[sig])))
    cols.update({f"s{i}": joint[i - 1][1] for i in idx})
    # det J (square) or sqrt(det(J J^T)) (redundant): a length per position row
    det_unit = {1: "m", 2: "m2", 3: "m3"}[m.m_pos]
    cols.update({"det_J_hat": det_unit, "projected": "1", "status": "1"})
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
        "status": "incomplete",               # the run's status once it has ended
        "stopped_at_s": None,
        "scenario": {"name": scenario.name, "source": scenario.source,
                     "sha256": runfolder.scenario_hash(text)},
        "fmu": {"path": str(info.path), "name": info.name, "sha256": info.sha256,
                "guid": info.guid, "fmi_version": info.fmi_version,
                "model_name": info.model_name, "description": info.description,
                "generation_tool": info.generation_tool, "interface": setup.interface,
                "isolated": setup.isolate, "isolated_because": setup.isolate_reason,
                "port_map": setup.ports.source, "parameters": setup.parameters},
        "law": {"name": scenario.law.name, "title": scenario.law.title,
                "equations": scenario.law.equations, "command": scenario.law.command},
        "robot": robot_manifest(scenario.model),
        "true_parameters": setup.true_parameters,
        "step_order": "sample y_k, law step, set u_k, doStep(t_k, h); zero-order hold",
        "columns": cols,
        "packages": runfolder.package_versions(),
        "platform": runfolder.environment(),
    }


class _Loop:
    """The inner loop over blocks of rows; owns no files."""

    def __init__(self, scenario: Scenario, setup, plant, recorder: Recorder,
                 metrics: MetricsAccumulator, on_flush=None):
        self.sc, self.plant, self.rec, self.metrics = scenario, plant, recorder, metrics
        self.flush_s = ISOLATED_FLUSH_SECONDS if setup.isolate else FLUSH_SECONDS
        self.on_flush = on_flush or (lambda rows, t_last: None)
        self.task_limit, self.cols, self.conv = native_loop.run_constants(scenario, setup,
                                                                          plant)
        self.theta = scenario.theta0.astype(float).copy()
        self.theta_next = np.empty_like(self.theta)
        self.step_fn = native_loop.cycle_function(scenario, self.conv)
        self.numba = self.step_fn is None
        if self.numba:
            from controller._jit import compiled_for
            from cosim.master import cycle as cyc

            self.step_fn = compiled_for(cyc.cycle, scenario.params, self.conv,
                                        self.theta.copy(), self.theta_next.copy(),
                                        plant.y.copy(), plant.u.copy(), recorder.block.copy(),
                                        0, scenario.step)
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
        deadline = monotonic() + self.flush_s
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
                if monotonic() > deadline:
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
            self.on_flush(self.k, self.rec.block[rows - 1, 1])
            on_rows(rows)


def run(scenario: Scenario, out: str | Path, *, progress: bool = True) -> RunResult:
    """Run ``scenario`` and write its run folder ``out``; return its metrics.

    Raises only for bad input found before the run starts (ScenarioError, PortMapError,
    FmuOpenError); nothing is written then. Anything that goes wrong once the run has
    started is a status in metrics.json (and manifest.json), with the data up to it kept.
    With the FMU in this process, a watcher process (:mod:`cosim.master.watch`) tells
    what happened if its binary kills the process.
    """
    setup = plant_setup.prepare(scenario)
    cols = columns(scenario)
    # -- paced runs (issue 23): two timing columns, and a pacing this process can have
    if pacing.Pacing.of(scenario) is not None:
        cols.update(pacing.COLUMNS)
        pacing.check(scenario)
    # --
    budget.check(scenario, Path(out), len(cols))
    wall0 = time.perf_counter()
    log = fmu_access.MessageLog()
    with RunWatch(not setup.isolate, Path(out), scenario.name, setup.info.name) as watch:
        plant = fmu_access.open_plant(setup.info, setup.inputs, setup.outputs,
                                      setup.parameters, start_time=scenario.start_time,
                                      log=log, interface=setup.interface,
                                      isolate=setup.isolate, timeout=setup.step_timeout)
        try:
            plant.read()
            ys, yo = setup.ports.output_scaling()
            plant_setup.check_initial_state(scenario, setup, ys * plant.y + yo)
            folder = runfolder.prepare(Path(out))
            (folder / "scenario.toml").write_text(scenario.to_toml(), encoding="utf-8")
            described = manifest(scenario, setup, cols)
            runfolder.write_json(folder / runfolder.MARKER, described)
            runfolder.write_json(folder / "metrics.json", INCOMPLETE)
            watch.started()
            with open(folder / "fmu.log", "w", encoding="utf-8") as log_file:
                log.attach(log_file, FMU_LOG_CHARS)
                recorder = Recorder(folder / "timeseries", cols, BLOCK_ROWS)
                metrics = _simulate(scenario, setup, plant, recorder, progress, watch.rows)
                log.sink = None
        finally:
            plant.close()
    metrics["wall_s"] = time.perf_counter() - wall0
    runfolder.write_json(folder / "metrics.json", metrics)
    described.update(status=metrics["status"], stopped_at_s=metrics["stopped_at_s"])
    runfolder.write_json(folder / runfolder.MARKER, described)
    return RunResult(folder, metrics)


def run_metrics(scenario: Scenario) -> dict:
    """Run ``scenario`` for its metrics alone, with no run folder: nothing is written.

    The loop of :func:`run` (the compiled one where it applies) and the same
    :class:`MetricsAccumulator`, with a recorder that keeps nothing: the dict is the
    metrics.json :func:`run` writes for the same scenario, to the bit, but for ``wall_s``.
    For sweeps of many members (cosim.sweep, ``record = "summary"``). Raises as :func:`run`
    does for bad input found before the run starts (no disk budget: nothing is recorded);
    once it has started, what goes wrong is the status and message. No watcher process: a
    crash of the FMU's binary kills this process, and its caller tells it (a sweep: the
    member's KilledWorker).
    """
    setup = plant_setup.prepare(scenario)
    cols = columns(scenario)
    if pacing.Pacing.of(scenario) is not None:
        cols.update(pacing.COLUMNS)
        pacing.check(scenario)
    wall0 = time.perf_counter()
    plant = fmu_access.open_plant(setup.info, setup.inputs, setup.outputs, setup.parameters,
                                  start_time=scenario.start_time, log=fmu_access.MessageLog(),
                                  interface=setup.interface, isolate=setup.isolate,
                                  timeout=setup.step_timeout)
    try:
        plant.read()
        ys, yo = setup.ports.output_scaling()
        plant_setup.check_initial_state(scenario, setup, ys * plant.y + yo)
        metrics = _simulate(scenario, setup, plant, NullRecorder(cols, BLOCK_ROWS), False,
                            None)
    finally:
        plant.close()
    metrics["wall_s"] = time.perf_counter() - wall0
    return metrics


def _simulate(scenario, setup, plant, recorder, progress, on_flush) -> dict:
    acc = MetricsAccumulator(layout.layout(sizes_of(scenario.model), scenario.theta0.size),
                             scenario.data["error_window"], scenario.law.command == "torque")
    if native_loop.unsupported(scenario, plant) is None:
        # the compiled loop: the law, the cycle and the block of steps in C
        loop = native_loop.NativeLoop(scenario, setup, plant, recorder, acc, on_flush)
    elif native_loop.available(scenario):
        # a plant in a worker process: one step at a time, the cycle in C
        loop = _Loop(scenario, setup, plant, recorder, acc, on_flush)
    else:
        # the numba reference (ROBOCOSIM_KERNELS=numba)
        with _slow_notice(f"compiling {scenario.law.name} for {scenario.model.name} "
                          f"(numba; cached after the first run)...", progress):
            loop = _Loop(scenario, setup, plant, recorder, acc, on_flush)
    # -- paced runs (issue 23): the same loop, each step held to a wall-clock deadline
    paced = pacing.PacedBlocks.of(scenario, loop)
    blocks = loop.block if paced is None else paced.block
    # --
    bar = _progress(scenario, progress)
    failure = None
    try:
        while blocks(scenario.steps, bar.update):
            pass
    except FmuError as exc:
        failure = (str(exc), exc.time)
    except KeyboardInterrupt:
        failure = ("interrupted by the user", None)
    finally:
        bar.close()
    if paced is None:
        return _metrics(scenario, loop, acc, failure)
    return {**_metrics(scenario, loop, acc, failure or paced.failure), **paced.metrics()}


def _metrics(scenario, loop: _Loop, acc: MetricsAccumulator,
             failure: tuple[str, float | None] | None) -> dict:
    """The run's metrics; ``failure`` is (message, time of the failing call or None)."""
    code, t_div = loop.verdict
    status = "failed" if failure else ("diverged" if code else "ok")
    n_ad = scenario.model.n_ad if scenario.law.adapts_dynamics else 0
    last_row = scenario.start_time + (loop.k - 1) * scenario.step if loop.k else None
    stopped = (failure[1] if failure[1] is not None else last_row) if failure else t_div
    limit, why = loop.task_limit
    verdict = layout.STATUS_NAMES[code] if code else None
    if code == layout.TASK_ERROR_LIMIT:
        verdict = f"{verdict} = {limit:.3g} m" + (f" ({why})" if why else "")
    return {
        "scenario": scenario.name,
        "law": scenario.law.name,
        "status": status,
        "message": failure[0] if failure else verdict,
        "stopped_at_s": stopped,
        "diverged_at_s": t_div,
        "max_task_error_m": limit,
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
