"""Paced runs: each step held to an absolute wall-clock deadline (the scenario's [realtime]).

Step k of a paced run starts at its deadline

    d_k = w_0 + k h / factor          (w_0: time.monotonic() as the first step starts)

computed from k, never by adding periods or sleeps, so no error accumulates: a late step
makes the steps after it start at once (they catch up) and leaves the later deadlines where
they were. Before each deadline the loop sleeps to ``spin_s`` short of it, then spins on the
clock (a sleep wakes late by tens of microseconds). Per step it records, as two columns of
the time series,

    lateness_k = start_k - d_k    (>= 0: a step never starts early)
    compute_k  = end_k - start_k  (plant read, law step, plant write and doStep)

and it counts an overrun when the step's work ends after the next deadline (end_k >
d_{k+1}): the next step cannot start on time. The policy on overruns: ``continue`` (they are
counted), or ``fail``: after ``max_overruns_in_row`` overruns in a row the run stops as
``failed``. metrics.json gets the lateness and compute percentiles, the overruns and the
policy (:meth:`Timing.result`).

:class:`PacedBlocks` runs the master's loop (:class:`cosim.master.loop._Loop`) one block at
a time as its own ``block`` does, with the waits and the timing added; the unpaced loop does
not go through this module.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass

import numpy as np

from robocosim.errors import ScenarioError

#: Time-series columns of a paced run, after the master's own (name -> unit).
COLUMNS = {"lateness": "s", "compute": "s"}
#: Resolution and range of the histograms the percentiles are read from (s): 1 us bins up
#: to 0.1 s; a longer duration is counted in the last bin, and a percentile that falls there
#: is given as the maximum, which is kept exactly.
BIN_S = 1.0e-6
BINS = 100_000


@dataclass(frozen=True)
class Pacing:
    """The [realtime] table of a scenario, checked (:data:`cosim.scenario.keys.REALTIME`)."""

    factor: float
    spin_s: float = 0.0002
    on_overrun: str = "continue"
    max_overruns_in_row: int = 3
    fifo_priority: int = 0

    @property
    def policy(self) -> str:
        if self.on_overrun == "fail":
            return f"fail after {self.max_overruns_in_row} overruns in a row"
        return "continue"

    @staticmethod
    def of(scenario) -> "Pacing | None":
        """The scenario's pacing, or None for a run as fast as it can go."""
        table = scenario.data.get("realtime") or {}
        if table.get("factor") is None:
            return None
        return Pacing(float(table["factor"]), float(table["spin_s"]), table["on_overrun"],
                      int(table["max_overruns_in_row"]), int(table["fifo_priority"]))


def check(scenario) -> None:
    """Refuse, before anything is written, a pacing this process cannot have (SCHED_FIFO
    without the privilege)."""
    pacing = Pacing.of(scenario)
    if pacing is None or pacing.fifo_priority == 0:
        return
    with Fifo(pacing.fifo_priority, scenario.source):
        pass


class Fifo:
    """SCHED_FIFO at ``priority`` for this thread while inside; the previous policy after
    (nothing for priority 0). ``key`` names the scenario key in a refusal."""

    def __init__(self, priority: int, source: str = "realtime", key: str = "realtime"):
        self.priority, self.source, self.key, self.saved = priority, source, key, None

    def __enter__(self):
        if self.priority == 0:
            return self
        if not hasattr(os, "sched_setscheduler"):
            raise ScenarioError(f"{self.source}: {self.key}.fifo_priority: SCHED_FIFO is not "
                                f"available on this system; expected 0")
        self.saved = (os.sched_getscheduler(0), os.sched_getparam(0))
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.priority))
        except OSError as exc:
            self.saved = None
            raise ScenarioError(f"{self.source}: {self.key}.fifo_priority = {self.priority}: "
                                f"SCHED_FIFO refused ({exc.strerror}; it needs CAP_SYS_NICE "
                                f"or an rtprio limit); set it to 0") from None
        return self

    def __exit__(self, *exc):
        if self.saved is not None:
            os.sched_setscheduler(0, *self.saved)
            self.saved = None


class Clock:
    """Absolute deadlines d_k = origin + k * period on a monotonic clock.

    ``now`` and ``sleep`` are time.monotonic and time.sleep unless given (tests give a fake
    clock).
    """

    def __init__(self, period: float, spin_s: float, now=time.monotonic, sleep=time.sleep):
        self.period, self.spin = period, min(spin_s, period)
        self.now, self.sleep = now, sleep
        self.origin: float | None = None

    def start(self) -> None:
        self.origin = self.now()

    def deadline(self, k: int) -> float:
        return self.origin + k * self.period

    def wait(self, k: int) -> float:
        """Return at the deadline of step ``k`` (at once if it has passed): the start time."""
        due = self.origin + k * self.period
        rest = due - self.spin - self.now()
        if rest > 0.0:
            self.sleep(rest)
        now = self.now()
        while now < due:
            now = self.now()
        return now


class Histogram:
    """Counts of non-negative durations in :data:`BIN_S` bins, the exact maximum and the
    count: percentiles to one bin without keeping the samples."""

    def __init__(self):
        self.counts = np.zeros(BINS, dtype=np.int64)
        self.n = 0
        self.max = -math.inf

    def add(self, values: np.ndarray) -> None:
        values = values[np.isfinite(values)]
        if values.size:
            index = np.clip((values / BIN_S).astype(np.int64), 0, BINS - 1)
            np.add.at(self.counts, index, 1)
            self.n += values.size
            self.max = max(self.max, float(values.max()))

    def percentile(self, q: float) -> float | None:
        """The upper edge of the bin holding the ``q`` % sample (never above the maximum;
        the maximum itself when that sample is in the last bin)."""
        if self.n == 0:
            return None
        rank = max(1, math.ceil(q / 100.0 * self.n))
        index = int(np.searchsorted(np.cumsum(self.counts), rank))
        return self.max if index >= BINS - 1 else min((index + 1) * BIN_S, self.max)


class Timing:
    """Lateness, compute time and overruns of a paced run, and the policy's verdict."""

    def __init__(self, pacing: Pacing, period: float):
        self.pacing, self.period = pacing, period
        self.lateness, self.compute = Histogram(), Histogram()
        self.overruns = 0
        self.in_row = 0
        self.most_in_row = 0

    def step_ended(self, end: float, next_deadline: float) -> bool:
        """Account for one step; True when the policy stops the run."""
        if end <= next_deadline:
            self.in_row = 0
            return False
        self.overruns += 1
        self.in_row += 1
        self.most_in_row = max(self.most_in_row, self.in_row)
        return (self.pacing.on_overrun == "fail"
                and self.in_row >= self.pacing.max_overruns_in_row)

    def result(self) -> dict:
        """The metrics.json entries of a paced run."""
        late, comp = self.lateness, self.compute
        return {
            "realtime_factor": self.pacing.factor,
            "wall_period_s": self.period,
            "overrun_policy": self.pacing.policy,
            "lateness_p50_s": late.percentile(50),
            "lateness_p99_s": late.percentile(99),
            "lateness_max_s": late.max if late.n else None,
            "compute_p50_s": comp.percentile(50),
            "compute_p99_s": comp.percentile(99),
            "compute_max_s": comp.max if comp.n else None,
            "overruns": self.overruns,
            "overruns_max_in_row": self.most_in_row,
            "fifo_priority": self.pacing.fifo_priority,
        }


class PacedBlocks:
    """The master's loop run paced: :meth:`block` stands for the loop's own ``block``.

    Parameters
    ----------
    loop : cosim.master.loop._Loop
        The loop (its plant, compiled cycle, recorder and counters).
    pacing : Pacing
    clock : Clock, optional
        The deadlines (default: time.monotonic, period h / factor).
    """

    def __init__(self, loop, pacing: Pacing, clock: Clock | None = None):
        self.loop, self.pacing = loop, pacing
        self.clock = clock or Clock(loop.sc.step / pacing.factor, pacing.spin_s)
        self.timing = Timing(pacing, self.clock.period)
        self.column = loop.rec.columns.index("lateness")     # then "compute"
        self.failure: tuple[str, float] | None = None
        self._fifo = Fifo(pacing.fifo_priority)

    @staticmethod
    def of(scenario, loop) -> "PacedBlocks | None":
        pacing = Pacing.of(scenario)
        return None if pacing is None else PacedBlocks(loop, pacing)

    def block(self, last_row: int, on_rows) -> bool:
        """Run one block paced; return False once the run is over (end, divergence, error or
        the overrun policy, then :attr:`failure` says why)."""
        more = False
        try:
            if self.clock.origin is None:
                self._fifo.__enter__()
                self.clock.start()
            more = self._block(last_row, on_rows)
            return more
        finally:
            if not more:
                self._fifo.__exit__()

    def _block(self, last_row: int, on_rows) -> bool:
        loop, clock, timing, col = self.loop, self.clock, self.timing, self.column
        rows = min(loop.rec.block.shape[0], last_row + 1 - loop.k)
        loop._prefill(rows)
        block = loop.rec.block
        block[:rows, col:col + 2] = np.nan
        plant, h, t0, k0 = loop.plant, loop.sc.step, loop.sc.start_time, loop.k
        read, write, advance, now = plant.read, plant.write, plant.step, clock.now
        params, conv, theta, nxt, y, u = (loop.sc.params, loop.conv, loop.theta,
                                          loop.theta_next, plant.y, plant.u)
        step_fn = loop.step_fn
        flush_at = now() + loop.flush_s
        done = stepped = 0
        try:
            for row in range(rows):
                k = k0 + row
                start = clock.wait(k)
                read()
                status = step_fn(params, conv, theta, nxt, y, u, block, row, h)
                done = row + 1
                last = bool(status) or k == last_row
                if status:
                    loop.verdict = (int(status), t0 + k * h)
                else:
                    if not last:
                        write()
                        advance(t0 + k * h, h)
                        stepped += 1
                end = now()
                block[row, col] = start - clock.deadline(k)
                block[row, col + 1] = end - start
                if timing.step_ended(end, clock.deadline(k + 1)):
                    self.failure = (self._overrun_message(k), t0 + k * h)
                    break
                if last or end > flush_at:
                    break
        finally:
            loop.steps += stepped
            loop._commit(done, on_rows)
            timing.lateness.add(block[:done, col])
            timing.compute.add(block[:done, col + 1])
        return self.failure is None and loop.verdict[0] == 0 and loop.k <= last_row

    def _overrun_message(self, k: int) -> str:
        p = self.pacing
        return (f"{self.timing.in_row} overruns in a row (realtime.on_overrun = \"fail\", "
                f"max_overruns_in_row = {p.max_overruns_in_row}): step {k}'s work ended after "
                f"the next deadline, {1e3 * self.clock.period:.4g} ms apart at real-time "
                f"factor {p.factor:g}")

    def metrics(self) -> dict:
        return self.timing.result()
