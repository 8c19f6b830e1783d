"""robocosim's master on an SSP system of several FMUs, into a run folder like any run's.

Per communication step k (t_k = t_0 + k h, an integer count): the gets and sets of
:func:`cosim.ssp.order.schedule` (each output read after the inputs it depends on directly),
then doStep(t_k, h) of every component. Row k records every output connector at t_k, named
``component.connector``. A non-finite value on a connector ends the run as ``diverged`` at
t_k (it is never passed on); an FMU error ends it as ``failed``; the rows up to it are kept.
"""

from __future__ import annotations

import math
import time
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cosim import fmu as fmu_access
from cosim.fmu.component import SystemComponent
from cosim.master import RunResult
from cosim.master.recorder import Recorder
from cosim.ssp import record
from cosim.ssp.check import BoundSystem
from cosim.ssp.order import Action, schedule
from cosim.ssp.roles import Roles, find_roles
from robocosim import runfolder
from robocosim.errors import FmuError, SspError

__all__ = ["Timing", "timing", "run_system"]

BLOCK_ROWS = 8192
FLUSH_SECONDS = 0.5
NONFINITE = 4   # the record status of a non-finite value (cosim.master.cycle's code for it)


@dataclass(frozen=True)
class Timing:
    """t_0, h and the number of steps N (rows 0..N), and the error window (s)."""

    start: float
    step: float
    steps: int
    error_window: tuple[float, float]

    @property
    def stop(self) -> float:
        return self.start + self.steps * self.step


def timing(bound: BoundSystem, step: float | None = None, stop_time: float | None = None
           ) -> Timing:
    """The run's timing from the system's default experiment, or ``step``/``stop_time``."""
    system = bound.system
    h = step if step is not None else system.step_size
    stop = stop_time if stop_time is not None else system.stop_time
    where = f"{bound.archive.path.name}: DefaultExperiment"
    if h is None or not h > 0 or not math.isfinite(h):
        raise SspError(f"{where}: no positive communication step (expected the annotation "
                       f"osp:FixedStepAlgorithm baseStepSize, or --step), got {h}")
    if stop is None or not stop > system.start_time:
        raise SspError(f"{where}: stopTime {stop}: expected a time after startTime "
                       f"{system.start_time}")
    n = (stop - system.start_time) / h
    if abs(n - round(n)) > 1e-9 * max(1.0, n):
        raise SspError(f"{where}: stopTime - startTime = {stop - system.start_time} s is not "
                       f"a whole number of steps of {h} s")
    steps = int(round(n))
    duration = steps * h
    window = system.error_window or (system.start_time + 0.6 * duration,
                                     system.start_time + duration)
    return Timing(system.start_time, h, steps, (float(window[0]), float(window[1])))


class _Plan:
    """The schedule on open components: value slots, input gathers, output reads."""

    def __init__(self, bound: BoundSystem, actions: list[Action],
                 comps: dict[str, SystemComponent]):
        self.columns: list[tuple[str, str]] = []
        self.ops = []
        gets = [a for a in actions if a.kind == "get"]
        slot = {}
        for a in gets:
            for name in a.names:
                slot[(a.component, name)] = len(self.columns)
                self.columns.append((a.component, name))
        self.values = np.full(len(self.columns), np.nan)
        links = {link.connection.end: link for link in bound.links}
        groups = {"get": {}, "set": {}}
        for a in actions:
            i = groups[a.kind].setdefault(a.component, 0)
            groups[a.kind][a.component] = i + 1
            if a.kind == "get":
                lo = slot[(a.component, a.names[0])]
                self.ops.append((True, comps[a.component], i, lo, lo + len(a.names)))
            else:
                ls = [links[(a.component, n)] for n in a.names]
                src = np.array([slot[link.connection.start] for link in ls])
                factor, offset = np.array([x.factor for x in ls]), np.array([x.offset for x in ls])
                plain = bool(np.all(factor == 1.0) and np.all(offset == 0.0))
                self.ops.append((False, comps[a.component], i, src,
                                 None if plain else (factor, offset)))

    def evaluate(self) -> str | None:
        """One step's gets and sets; the first non-finite connector read, or None."""
        values = self.values
        for is_get, comp, i, a, b in self.ops:
            if is_get:
                out = comp.read_outputs(i)
                values[a:b] = out
                if not math.isfinite(out.sum()):
                    bad = a + int(np.flatnonzero(~np.isfinite(out))[0])
                    return ".".join(self.columns[bad])
            else:
                buf = comp.inputs[i]
                np.take(values, a, out=buf)
                if b is not None:
                    buf *= b[0]
                    buf += b[1]
                comp.write_inputs(i)
        return None


def _groups(actions: list[Action], name: str, kind: str) -> list[tuple[str, ...]]:
    return [a.names for a in actions if a.component == name and a.kind == kind]


def _open(bound: BoundSystem, actions, t0: float, log, stack: ExitStack):
    comps = {}
    for name, b in bound.components.items():
        path = bound.archive.path_of(b.component.source.removeprefix("./"))
        info = fmu_access.read_info(path)
        comps[name] = stack.enter_context(SystemComponent(
            info, _groups(actions, name, "set"), _groups(actions, name, "get"), b.parameters,
            start_time=t0, log=log, name=name))
    return comps


def _loop(plan: _Plan, comps, tm: Timing, recorder: Recorder, on_rows) -> tuple:
    """Steps 0..N; returns (verdict message or None, its time, doSteps done, FMU failure)."""
    block, m = recorder.block, len(plan.columns)
    rows = steps = 0
    deadline = time.monotonic() + FLUSH_SECONDS
    members = list(comps.values())
    try:
        for k in range(tm.steps + 1):
            t = tm.start + k * tm.step
            bad = plan.evaluate()
            block[rows, 0], block[rows, 1] = k, t
            block[rows, 2:2 + m] = plan.values
            block[rows, 2 + m] = NONFINITE if bad else 0
            rows += 1
            if bad or k == tm.steps:
                if bad:
                    return f"a non-finite value on {bad}", t, steps, None
                return None, None, steps, None
            for comp in members:
                comp.step(t, tm.step)
            steps += 1
            if rows == block.shape[0] or ((k & 255) == 255 and time.monotonic() > deadline):
                on_rows(rows)
                rows, deadline = 0, time.monotonic() + FLUSH_SECONDS
    except FmuError as exc:
        return None, None, steps, str(exc)
    finally:
        on_rows(rows)
    return None, None, steps, None


def run_system(bound: BoundSystem, out: str | Path, tm: Timing) -> RunResult:
    """Run ``bound`` with ``tm`` into the run folder ``out``; return its metrics.

    Raises only for bad input found before the run starts (SspError, FmuOpenError);
    anything that goes wrong once it runs is a status in metrics.json.
    """
    actions = schedule(bound)
    roles: Roles | None = find_roles(bound)
    log = fmu_access.MessageLog()
    wall0 = time.perf_counter()
    with ExitStack() as stack:
        comps = _open(bound, actions, tm.start, log, stack)
        plan = _Plan(bound, actions, comps)
        folder = record.prepare(Path(out), bound, plan.columns, roles, tm)
        recorder = Recorder(folder / "timeseries", record.column_units(bound, plan.columns),
                            BLOCK_ROWS)
        metrics = record.Metrics(bound.system.scenario or bound.system.name, roles,
                                 plan.columns, tm)
        state = {"rows": 0}

        def on_rows(rows: int) -> None:
            metrics.update(recorder.block[:rows])
            recorder.flush(rows)
            state["rows"] += rows

        with open(folder / "fmu.log", "w", encoding="utf-8") as log_file:
            log.attach(log_file)
            verdict, t_bad, steps, failure = _loop(plan, comps, tm, recorder, on_rows)
            log.sink = None
    result = metrics.result(verdict, t_bad, failure, steps, state["rows"])
    result["wall_s"] = time.perf_counter() - wall0
    runfolder.write_json(folder / "metrics.json", result)
    return RunResult(folder, result)
