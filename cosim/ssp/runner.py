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
from cosim.fmu.instance import REAL_TYPES, WARNING
from cosim.master import RunResult
from cosim.master.recorder import Recorder
from cosim.ssp import record
from cosim.ssp.check import BoundSystem
from cosim.ssp.order import Action, schedule
from cosim.ssp.roles import Roles, find_roles
from robocosim import runfolder
from robocosim.errors import FmuError, SspError

__all__ = ["Timing", "timing", "run_system"]

#: The time-series budget of an SSP run by default (B): a scenario's max_data_bytes.
DEFAULT_MAX_DATA_BYTES = 2.0e9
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


def all_finite(values) -> bool:
    """Whether every entry is finite."""
    return bool(np.isfinite(values).all())


def _reals_first(bound: BoundSystem, action: Action) -> Action:
    """A get with its Real outputs first (they are read straight into the value slots)."""
    if action.kind != "get":
        return action
    variables = bound.components[action.component].info.variables
    real = [n for n in action.names if variables[n].type in REAL_TYPES]
    return Action("get", action.component, tuple(real + [n for n in action.names
                                                         if n not in real]))


class _Plan:
    """The schedule laid out on value slots: one float64 per recorded output, read in place;
    an input group whose sources are consecutive slots (and need no transformation) is set
    straight from them."""

    def __init__(self, bound: BoundSystem, actions: list[Action]):
        self.actions = [_reals_first(bound, a) for a in actions]
        self.columns = [(a.component, n) for a in self.actions if a.kind == "get"
                        for n in a.names]
        slot = {c: i for i, c in enumerate(self.columns)}
        self.values = np.full(len(self.columns), np.nan)
        links = {link.connection.end: link for link in bound.links}
        self.groups = {name: {"set": [], "get": []} for name in bound.components}
        self._steps = []
        for a in self.actions:
            if a.kind == "get":
                variables = bound.components[a.component].info.variables
                lo = slot[(a.component, a.names[0])]
                n_real = sum(variables[n].type in REAL_TYPES for n in a.names)
                self.groups[a.component]["get"].append(
                    (a.names, self.values[lo:lo + n_real]))
                self._steps.append(("get", a.component, lo + n_real, lo + len(a.names)))
                continue
            ls = [links[(a.component, n)] for n in a.names]
            src = np.array([slot[x.connection.start] for x in ls])
            plain = all(x.factor == 1.0 and x.offset == 0.0 for x in ls)
            consecutive = bool(np.all(np.diff(src) == 1))
            shared = plain and consecutive
            self.groups[a.component]["set"].append(
                (a.names, self.values[src[0]:src[0] + len(src)] if shared else None))
            gather = None if shared else (src, None if plain else (
                np.array([x.factor for x in ls]), np.array([x.offset for x in ls])))
            self._steps.append(("set", a.component, gather, src))
        self.ops: list[tuple] = []

    def bind(self, comps: dict[str, SystemComponent]) -> None:
        """Turn the steps into FMI calls on the open components."""
        self.finite = all_finite
        count = {name: {"set": 0, "get": 0} for name in comps}
        for kind, name, a, b in self._steps:
            comp, i = comps[name], count[name][kind]
            count[name][kind] += 1
            if kind == "get":
                real, ints = comp.get_calls(i)
                self.ops.append((True, comp, real, ints, a, b, comp.integer_values[i]))
            else:
                self.ops.append((False, comp, comp.set_call(i), comp.input_values[i], a, b))

    def evaluate(self) -> str | None:
        """One step's gets and sets; the source of the first non-finite value to pass on
        (it is not passed on), or None."""
        values, finite = self.values, self.finite
        for op in self.ops:
            if op[0]:
                _, comp, real, ints, lo, hi, ivals = op
                for call in (real, ints):
                    if call is not None:
                        status = call[0](*call[1])
                        if status > WARNING:
                            raise comp.fail(call[2], status, comp.time)
                if ints is not None:
                    values[lo:hi] = ivals
                continue
            _, comp, call, buf, gather, src = op
            if gather is not None:
                np.take(values, gather[0], out=buf)
                if gather[1] is not None:
                    buf *= gather[1][0]
                    buf += gather[1][1]
            if not finite(buf):
                bad = src[int(np.flatnonzero(~np.isfinite(buf))[0])]
                return ".".join(self.columns[bad])
            status = call[0](*call[1])
            if status > WARNING:
                raise comp.fail(call[2], status, comp.time)
        return None


def _open(bound: BoundSystem, plan: _Plan, t0: float, log, stack: ExitStack):
    comps = {}
    for name, b in bound.components.items():
        path = bound.archive.path_of(b.component.source.removeprefix("./"))
        info = fmu_access.read_info(path)
        comps[name] = stack.enter_context(SystemComponent(
            info, plan.groups[name]["set"], plan.groups[name]["get"], b.parameters,
            start_time=t0, log=log, name=name))
    plan.bind(comps)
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


def data_budget(tm: Timing, columns: int, out: Path, limit: float) -> None:
    """Refuse a run whose time series would exceed ``limit`` bytes, or the free space of
    ``out``'s disk (the estimate of scenario runs, :mod:`cosim.master.budget`)."""
    from cosim.master import budget

    rows = tm.steps + 1
    size = rows * (columns + 3) * budget.BYTES_PER_VALUE      # + step, t, status
    what = (f"the run would write about {budget.size_text(size)} ({rows} rows of "
            f"{columns + 3} columns)")
    if size > limit:
        raise SspError(f"{what}; the limit is {budget.size_text(limit)} (--max-data-bytes): "
                       "shorten the stop time, lengthen the step or raise the limit")
    free = budget.free_space(out)
    if size > free:
        raise SspError(f"{what} into {out}, whose disk has {budget.size_text(free)} free: free "
                       "space, or write elsewhere with --out")


def run_system(bound: BoundSystem, out: str | Path, tm: Timing,
               max_data_bytes: float = DEFAULT_MAX_DATA_BYTES) -> RunResult:
    """Run ``bound`` with ``tm`` into the run folder ``out``; return its metrics.

    Raises only for bad input found before the run starts (SspError, FmuOpenError, a time
    series over ``max_data_bytes`` or the disk's free space); anything that goes wrong once
    it runs is a status in metrics.json.
    """
    actions = schedule(bound)
    roles: Roles | None = find_roles(bound)
    log = fmu_access.MessageLog()
    wall0 = time.perf_counter()
    with ExitStack() as stack:
        plan = _Plan(bound, actions)
        data_budget(tm, len(plan.columns), Path(out), max_data_bytes)
        comps = _open(bound, plan, tm.start, log, stack)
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
