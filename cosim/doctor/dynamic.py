"""The dynamic half of ``robocosim check``: the FMU's binary, loaded in a worker process.

In order, in one worker (:class:`cosim.fmu.isolated.Worker`): instantiate and initialise;
a few steps with zero input (zero in SI units, converted by the port map); free and
instantiate again from the same loaded binary, and get the same initial outputs; two runs,
one instance after the other, give bit-identical outputs; the cost per step, timed in the worker (in-process cost)
and through the worker (isolated cost); and no non-finite output anywhere. A crash ends the
worker: the checks after it are skipped.
"""

from __future__ import annotations

import time

import numpy as np

from cosim.doctor.rows import FAIL, PASS, SKIP, Options, Row, Target
from cosim.fmu.isolated import IsolatedPlant, Worker
from cosim.fmu.logger import MessageLog
from robocosim.errors import RobocosimError

CHECKS = ("instantiate and initialise", "step with zero input", "free and instantiate again",
          "identical runs", "cost per step", "finite outputs")
ZERO_STEPS = 10
TODO_CRASH = ("the FMU's binary crashed: report it to its vendor with this message; until "
              "then run it with --isolate (plant.isolate = true), so that a crash ends the "
              "run as failed with its data kept")
TODO_ERROR = ("read what the FMU logged (in the message); check its parameters, the step "
              "size and the port map's [parameters]; a run with it ends as failed there")


class _Probe:
    """One worker, the plant open in it, and what the checks have seen."""

    def __init__(self, target: Target):
        self.target, self.h = target, target.step
        self.worker = Worker(target.info.name, MessageLog())
        self.plant, self.y0, self.stopped = None, None, None
        self.steps, self.nonfinite = 0, []
        port = target.ports.input_for(target.command)
        self.zero_u = port.from_si(np.zeros(len(port.variables)))
        self.y_scale, self.y_offset = target.ports.output_scaling()

    def open(self) -> IsolatedPlant:
        self.close_plant()
        t = self.target
        self.plant = IsolatedPlant(t.info, t.inputs, t.outputs, t.parameters, start_time=0.0,
                                   interface=t.interface, worker=self.worker)
        self.plant.read()
        return self.plant

    def close_plant(self) -> None:
        plant, self.plant = self.plant, None
        if plant is not None and self.worker.alive:
            plant.close()

    def run(self, steps: int) -> np.ndarray:
        """``steps`` steps with zero input from the plant's time; the outputs after each."""
        plant, out = self.plant, np.empty((steps, len(self.plant.y)))
        plant.u[:] = self.zero_u
        t0 = plant.time
        for k in range(steps):
            plant.write()
            plant.step(t0 + k * self.h, self.h)
            plant.read()
            out[k] = plant.y
            self.note(plant.y, plant.time)
        return out

    def note(self, y: np.ndarray, t: float) -> None:
        self.steps += 1
        if not np.all(np.isfinite(y)) and len(self.nonfinite) < 3:
            self.nonfinite.append(f"t={t:.6g} s: {y.tolist()}")

    def si(self, y: np.ndarray) -> np.ndarray:
        return self.y_scale * y + self.y_offset

    def close(self) -> None:
        self.close_plant()
        self.worker.close()


def run(target: Target, options: Options) -> list[Row]:
    """The dynamic checks of ``target`` (see the module docstring)."""
    probe, rows = _Probe(target), []
    checks = (_instantiate, _zero_input, _again, lambda p: _identical(p, options.run_steps),
              lambda p: _cost(p, options.cost_steps), _finite)
    try:
        for name, check in zip(CHECKS, checks):
            if probe.stopped:
                rows.append(Row(name, SKIP, f"not run: {probe.stopped}"))
                continue
            try:
                rows.append(check(probe))
            except RobocosimError as exc:
                crashed = not probe.worker.alive
                if crashed:
                    probe.stopped = f"the FMU crashed in {name}"
                elif probe.plant is None:
                    probe.stopped = "no instance to check"
                rows.append(Row(name, FAIL, str(exc), TODO_CRASH if crashed else TODO_ERROR))
    finally:
        probe.close()
    return rows


def _fmt(values) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in values) + "]"


def _instantiate(p: _Probe) -> Row:
    p.open()
    p.y0 = p.plant.y.copy()
    p.note(p.y0, 0.0)
    n = len(p.target.ports.signals["q"].variables)
    y = p.si(p.y0)
    detail = (f"{p.target.interface} instance initialised at t = 0: q = {_fmt(y[:n])} rad, "
              f"x = {_fmt(y[2 * n:3 * n])} m (SI, through the port map)")
    if not np.all(np.isfinite(p.y0)):
        return Row(CHECKS[0], FAIL, f"non-finite outputs after initialisation: {p.y0.tolist()}",
                   TODO_ERROR)
    return Row(CHECKS[0], PASS, detail)


def _zero_input(p: _Probe) -> Row:
    y = p.run(ZERO_STEPS)
    moved = float(np.max(np.abs(p.si(y[-1]) - p.si(p.y0))))
    if not np.all(np.isfinite(y)):
        return Row(CHECKS[1], FAIL, f"non-finite outputs: {p.nonfinite[0]}", TODO_ERROR)
    return Row(CHECKS[1], PASS, f"{ZERO_STEPS} steps of {p.h * 1e3:g} ms with u = 0 (SI): "
                                f"outputs finite, changed by at most {moved:.3g} (SI)")


def _again(p: _Probe) -> Row:
    p.plant.restart()
    p.plant.read()
    same = np.array_equal(p.plant.y, p.y0)
    if not same:
        worst = float(np.max(np.abs(p.plant.y - p.y0)))
        return Row(CHECKS[2], FAIL, f"the new instance starts elsewhere (outputs differ by up "
                                    f"to {worst:.3g}): the FMU keeps state between instances",
                   "report it to the FMU's vendor (robocosim loads a fresh copy of the binary "
                   "for every run, so its own runs are not affected; tools that reuse one "
                   "loaded binary are)")
    return Row(CHECKS[2], PASS, "freed, instantiated and initialised again from the same "
                                "loaded binary: the same initial outputs, bit for bit")


def _identical(p: _Probe, steps: int) -> Row:
    first = p.run(steps)
    p.plant.restart()
    p.plant.read()
    second = p.run(steps)
    if not np.array_equal(first, second, equal_nan=True):
        k = int(np.argmax(np.any(first != second, axis=1)))
        return Row(CHECKS[3], FAIL, f"two runs of {steps} steps from the same start differ "
                                    f"from step {k + 1} on (t = {(k + 1) * p.h:.6g} s)",
                   "the FMU is not deterministic (uninitialised memory, global state or a "
                   "clock): report it to its vendor; results with it cannot be reproduced")
    return Row(CHECKS[3], PASS, f"two runs of {steps} steps ({steps * p.h:g} s) with zero "
                                f"input, one instance after the other: identical outputs, bit "
                                f"for bit")


def _cost(p: _Probe, steps: int) -> Row:
    plant = p.open()
    start = time.perf_counter()
    p.run(steps)
    isolated = (time.perf_counter() - start) / steps
    bench = plant.bench(steps, p.h)
    p.steps += bench["steps"]
    if bench["first_nonfinite_t"] is not None:
        p.nonfinite.append(f"t={bench['first_nonfinite_t']:.6g} s (timed run)")
    inside = bench["seconds"] / bench["steps"]
    return Row(CHECKS[4], PASS, f"{inside * 1e6:.1f} us per step in-process, "
                                f"{isolated * 1e6:.1f} us isolated (worker round trip "
                                f"{(isolated - inside) * 1e6:.1f} us); {steps} steps of "
                                f"{p.h * 1e3:g} ms each way")


def _finite(p: _Probe) -> Row:
    if p.nonfinite:
        return Row(CHECKS[5], FAIL, f"non-finite outputs at {'; '.join(p.nonfinite)}",
                   "a run with this FMU ends as diverged there: check its parameters and "
                   "inputs, or report it to its vendor")
    return Row(CHECKS[5], PASS, f"all outputs finite over {p.steps} communication points")
