"""The master's inner loop in C, for a Co-Simulation plant in this process (no numba).

:class:`NativeLoop` is the twin of ``cosim.master.loop._Loop``: the same constructor, the same
attributes (``k``, ``steps``, ``verdict``, ``task_limit``, ``cols``, ``conv``, ``theta``) and a
:meth:`~NativeLoop.block` with the semantics of ``_Loop.block``, equal to the bit. The Python
master keeps everything around it (the step contract, the scenario, the verdicts, the run
folder): it prefills a block's step, t and r, hands the block to ``rc_run_block``
(``controller/native/c/cycle.h``), which loops over rows calling the FMU's own fmi2GetReal /
fmi3GetFloat64, the law, the divergence limits, fmi2SetReal / fmi3SetFloat64 and doStep, and
takes back the rows and a status. A failed FMI call raises the FmuError the plant's own
methods raise (the same message, function, time and logged lines), after the rows up to it
are committed; FMI 3.0's terminateSimulation likewise.

The plant's callbacks (its logger) stay alive with the plant; the FMU calls them during a
block as during a Python call. :func:`unsupported` says when the compiled loop cannot run
(an isolated or Model Exchange plant, a law without C kernels): use ``_Loop`` then. A paced
run (cosim.master.pacing.PacedBlocks) steps the plant row by row itself: it takes
:meth:`NativeLoop.step_fn`, the cycle in C with the numba cycle's signature.
"""

from __future__ import annotations

import ctypes
import time

import numpy as np

from controller.laws.base import NONFINITE, sizes_of
from controller.native.cycle import (
    CALL_DO_STEP, CALL_GET, CALL_NONE, CALL_SET, CALL_TERMINATE, FmuCalls, NativeCycle,
)
from controller.native.laws import law_of
from cosim.master import layout
from cosim.master.limits import task_error_limit
from cosim.master.metrics import MetricsAccumulator
from cosim.master.recorder import Recorder
from cosim.scenario import Scenario
from robocosim.errors import FmuError

#: Longest wall time between flushes with the FMU in this process (s), as loop.FLUSH_SECONDS.
FLUSH_SECONDS = 0.1


def unsupported(scenario: Scenario, plant) -> str | None:
    """Why :class:`NativeLoop` cannot run ``scenario`` on ``plant``, or None if it can: the
    plant is not a Co-Simulation FMU in this process, the law has no C kernels, or
    ``$ROBOCOSIM_KERNELS`` asks for the numba reference."""
    from controller.laws import backend
    from cosim.fmu.slave import CoSimPlant

    if type(plant) is not CoSimPlant:
        return (f"the plant is a {type(plant).__name__}, not a Co-Simulation FMU in this "
                "process (CoSimPlant)")
    wrapped = [name for name in ("_get", "_set", "_do")
               if not isinstance(getattr(plant, name, None), ctypes._CFuncPtr)]
    if wrapped:
        verb = "is a Python callable" if len(wrapped) == 1 else "are Python callables"
        return (f"the plant's {', '.join(wrapped)} {verb}, not C functions the block can "
                "call")
    if law_of(scenario.params) is None:
        return f"the law's parameters ({type(scenario.params).__name__}) have no C kernels"
    if backend.chosen() != "native":
        return "ROBOCOSIM_KERNELS asks for the numba kernels"
    return None


def run_constants(scenario: Scenario, setup, plant):
    """(task-error limit, record layout, conv) of a run: what either loop needs before its
    first step, from the plant's initial outputs (``plant.y``, read already)."""
    n = scenario.model.n
    ys, yo = setup.ports.output_scaling()
    inp = setup.ports.input_for(scenario.law.command)
    lim = scenario.data["limits"]
    x0 = (ys * plant.y + yo)[2 * n:2 * n + scenario.model.m_pos]
    task_limit = task_error_limit(scenario, x0)
    cols = layout.layout(sizes_of(scenario.model), scenario.theta0.size)
    conv = layout.conversions(ys, yo, inp.scale, inp.offset, task_limit[0],
                              lim["max_joint_speed_rad_s"], lim["max_abs_command"])
    return task_limit, cols, conv


def fmu_calls(plant) -> FmuCalls:
    """The addresses and buffers of a :class:`~cosim.fmu.slave.CoSimPlant` for the block."""
    address = lambda function: ctypes.cast(function, ctypes.c_void_p).value  # noqa: E731
    flags = (*plant._flags, plant._last) if plant.fmi3 else ()
    return FmuCalls(plant.fmi3, plant._comp, (address(plant._get), address(plant._set),
                                              address(plant._do)),
                    plant._vr_out, plant._vr_in, plant.y, plant.u, flags)


def available(scenario: Scenario) -> bool:
    """Whether the law of ``scenario`` runs in C: it has C kernels, and
    ``$ROBOCOSIM_KERNELS`` does not ask for the numba reference."""
    from controller.laws import backend

    return law_of(scenario.params) is not None and backend.chosen() == "native"


def cycle_function(scenario: Scenario, conv):
    """The master's cycle in C with the numba cycle's signature, for the per-step loop
    (a plant in a worker process), or None when the law has no C kernels or
    ``$ROBOCOSIM_KERNELS`` asks for the numba reference."""
    if not available(scenario):
        return None
    cycle = NativeCycle(scenario.params, conv)
    r, after = cycle._r, slice(cycle._r.stop, cycle.width - 2)

    def step(params, conv_, theta, theta_next, y_raw, u_raw, rec, row, h) -> int:
        if not np.isfinite(rec[row, r]).all():
            # a reference that is no longer finite (a time too large for the trajectory):
            # the law's NONFINITE, as the numba cycle gives it, without calling the C
            u_raw[:] = np.nan
            rec[row, after] = np.nan
            rec[row, cycle.width - 2] = 0                     # projected: no flags
            rec[row, cycle.width - 1] = NONFINITE
            return NONFINITE
        return cycle.cycle(theta, theta_next, y_raw, u_raw, rec, row, h)
    return step


class NativeLoop:
    """The inner loop over blocks of rows, compiled; owns no files (as ``_Loop``).

    Raises
    ------
    ValueError
        :func:`unsupported` gives a reason.
    """

    def __init__(self, scenario: Scenario, setup, plant, recorder: Recorder,
                 metrics: MetricsAccumulator, on_flush=None):
        reason = unsupported(scenario, plant)
        if reason is not None:
            raise ValueError(f"the compiled loop cannot run this: {reason}")
        self.sc, self.plant, self.rec, self.metrics = scenario, plant, recorder, metrics
        self.flush_s = FLUSH_SECONDS
        self.on_flush = on_flush or (lambda rows, t_last: None)
        self.task_limit, self.cols, self.conv = run_constants(scenario, setup, plant)
        self.theta = scenario.theta0.astype(float).copy()
        self.theta_next = np.empty_like(self.theta)
        self.cycle = NativeCycle(scenario.params, self.conv)
        self.runner = self.cycle.block_runner(fmu_calls(plant), self.theta, self.theta_next,
                                              recorder.block)
        self.k = 0                       # rows recorded so far
        self.steps = 0                   # doSteps completed
        self.verdict = (0, None)         # (status code, t)

    def step_fn(self, params, conv, theta, theta_next, y_raw, u_raw, rec, row, h) -> int:
        """One row of the cycle in C, with the signature of ``_Loop.step_fn`` (the numba
        cycle's), for a loop that steps the plant itself one row at a time (a paced run:
        cosim.master.pacing.PacedBlocks); ``params`` and ``conv`` must be this loop's."""
        if params is not self.sc.params or conv is not self.conv:
            raise ValueError("step_fn runs this loop's law and conversions only")
        return self.cycle.cycle(theta, theta_next, y_raw, u_raw, rec, row, h)

    def _prefill(self, rows: int) -> None:
        block, sc = self.rec.block, self.sc
        steps = self.k + np.arange(rows)
        t = sc.start_time + steps * sc.step
        block[:rows, 0] = steps
        block[:rows, 1] = t
        block[:rows, self.cols.r:self.cols.u] = sc.trajectory.sample(t)

    def block(self, last_row: int, on_rows) -> bool:
        """Run one block; return False once the run is over (end, divergence or error).

        Raises
        ------
        robocosim.errors.FmuError
            An FMI call failed (the rows before it are committed first).
        """
        h, t0, k0, plant = self.sc.step, self.sc.start_time, self.k, self.plant
        if plant._fmu is None:   # its binary may be unloaded: the addresses are stale
            raise FmuError("the plant was closed: no further step", fmu=plant.info.name)
        rows = min(self.rec.block.shape[0], last_row + 1 - self.k)
        self._prefill(rows)
        plant.log.follow(self.runner.cursor)
        try:
            self.runner.run(rows, k0, last_row, t0, h, time.monotonic() + self.flush_s)
        finally:
            plant.log.follow(None)
            result = self.runner.result()
            self.steps += result.steps
            if result.steps:
                plant.time = t0 + (k0 + result.steps - 1) * h + h
            if result.status:
                self.verdict = (int(result.status), t0 + (k0 + result.done - 1) * h)
            self._commit(result.done, on_rows)
        if result.failed != CALL_NONE:
            raise self._failure(result, t0 + (k0 + result.row) * h)
        return self.verdict[0] == 0 and self.k <= last_row

    def _failure(self, result, t_step: float) -> FmuError:
        """The FmuError the plant's read, write or step raises for the failed call."""
        plant = self.plant
        mark = plant.log.count_before(result.call)
        prefix = plant.prefix
        if result.failed == CALL_TERMINATE:
            return FmuError("asked to terminate the simulation", fmu=plant.info.name,
                            function="fmi3DoStep", time=t_step)
        name, when = {CALL_GET: ("fmi3GetFloat64" if plant.fmi3 else "fmi2GetReal", plant.time),
                      CALL_SET: ("fmi3SetFloat64" if plant.fmi3 else "fmi2SetReal", plant.time),
                      CALL_DO_STEP: (f"{prefix}DoStep", t_step)}[result.failed]
        return plant.fail(name, result.fmi_status, when, mark=mark)

    def _commit(self, rows: int, on_rows) -> None:
        if rows:
            self.metrics.update(self.rec.block[:rows])
            self.rec.flush(rows)
            self.k += rows
            self.on_flush(self.k, self.rec.block[rows - 1, 1])
            on_rows(rows)


__all__ = ["NativeLoop", "unsupported", "fmu_calls", "FLUSH_SECONDS"]
