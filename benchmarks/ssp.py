"""python -m benchmarks.ssp [--quick]: the controller FMU and SSP runs, as ratios measured in
the same run.

- A controller FMU step (set its 8 inputs, read the 2 torques, doStep) against a plant FMU
  step (set 2 torques, doStep, read 8 outputs), both through fmpy's FMI 2.0 calls on buffers
  allocated once: the controller's C law against the plant's 5 RK4 steps.
- The exported paper loop run by ``robocosim run system.ssp`` against ``robocosim run
  controller1``, per step: the marginal cost (long run minus short run, over the extra
  steps) of each, without the HTML report, so that set-up and folder writing cancel out.

Printed, never asserted: the machine is shared.
"""

from __future__ import annotations

import argparse
import ctypes
import statistics
import tempfile
import time
from pathlib import Path

from benchmarks.per_step import H, OUTPUTS, _stepper, median_us


def _open(path: Path):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def fmu_step_us(path: Path, inputs, outputs, values, number: int, repeat: int) -> float:
    """One step of the FMU at ``path``: set ``inputs`` (to ``values``), read ``outputs`` (for
    the controller, before doStep, as the step contract has it), doStep."""
    fmu, vr = _open(path)
    vin = (ctypes.c_uint * len(inputs))(*[vr[n] for n in inputs])
    vout = (ctypes.c_uint * len(outputs))(*[vr[n] for n in outputs])
    u, y = (ctypes.c_double * len(inputs))(*values), (ctypes.c_double * len(outputs))()
    comp, next_t = fmu.component, _stepper()

    def one():
        fmu.fmi2SetReal(comp, vin, len(inputs), u)
        fmu.fmi2GetReal(comp, vout, len(outputs), y)
        fmu.fmi2DoStep(comp, next_t(), H, 1)

    try:
        return median_us(one, number, repeat)
    finally:
        fmu.terminate()
        fmu.freeInstance()


def run_step_us(exported, steps: int, repeat: int) -> tuple[float, float]:
    """Marginal per-step cost (us) of robocosim's own run and of the SSP run."""
    from cosim import api, ssp

    def own(duration, out):
        sc = api.load_scenario("controller1", {"duration": duration,
                                               "error_window": [0.0, duration]})
        api.run(sc, out, report=False)

    def system(duration, out):
        bound = ssp.open_system(exported.system)
        try:
            tm = ssp.timing(bound, stop_time=duration)
            tm = ssp.Timing(tm.start, tm.step, tm.steps, (0.0, duration))
            ssp.run_system(bound, out, tm)
        finally:
            bound.archive.close()

    def marginal(fn) -> float:
        with tempfile.TemporaryDirectory() as tmp:
            fn(1.0, Path(tmp) / "warm")
            out = []
            for i in range(repeat):
                walls = []
                for duration in (1.0, 1.0 + steps * H):
                    t0 = time.perf_counter()
                    fn(duration, Path(tmp) / f"r{i}-{duration}")
                    walls.append(time.perf_counter() - t0)
                out.append((walls[1] - walls[0]) / steps * 1e6)
            return statistics.median(out)

    return marginal(own), marginal(system)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.ssp", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions, shorter runs")
    args = parser.parse_args(argv)
    number, repeat = (2000, 5) if args.quick else (20000, 15)
    steps = 2000 if args.quick else 20000

    from cosim import api

    with tempfile.TemporaryDirectory() as tmp:
        exported = api.export(api.load_scenario("controller1"), Path(tmp) / "export")
        y0 = [0.2618, 1.0472, 0.0, 0.0, 2.0354, 3.9950, 0.0, 0.0]
        plant = fmu_step_us(exported.plant, ["tau1", "tau2"], list(OUTPUTS), [0.01, -0.01],
                            number, repeat)
        ctrl = fmu_step_us(exported.controller, list(OUTPUTS), ["tau1", "tau2"], y0,
                           number, repeat)
        plant_after = fmu_step_us(exported.plant, ["tau1", "tau2"], list(OUTPUTS),
                                  [0.01, -0.01], number, repeat)
        own, system = run_step_us(exported, steps, 3)
    plant_us = 0.5 * (plant + plant_after)
    print("per 5 ms step (median, microseconds)")
    print(f"  plant FMU step (set 2, doStep, get 8)          {plant:8.2f}"
          f"   (again at the end: {plant_after:.2f})")
    print(f"  controller FMU step (set 8, get 2, doStep)     {ctrl:8.2f}"
          f"   {ctrl / plant_us:5.2f}x the plant's (target <= 2x)")
    print(f"  robocosim run controller1, marginal            {own:8.2f}")
    print(f"  robocosim run system.ssp, marginal             {system:8.2f}"
          f"   {system / own:5.2f}x (target <= 1.5x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
