"""The exported system in libcosim (libcosimpy), and the loop libcosim runs, rebuilt in fmpy.

libcosim's fixed-step master steps every FMU side by side and exchanges values only between
steps: over [t_k, t_k + h] the plant holds the command the controller gave at t_k from the
inputs it had then, y_{k-1}. :func:`side_by_side` runs that loop with fmpy alone, so that a
test can hold libcosim to it; :func:`tracking_errors` measures |x - x_d| over the error
window. ``python -m tests.cosim.ssp.libcosim_run`` prints libcosim's figures for the paper's
Controller I next to robocosim's.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

SIGNALS = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")


def run_libcosim(ssp: Path, steps: int, plant_names=("x1", "x2")) -> np.ndarray:
    """Plant outputs ``plant_names`` at t_1 .. t_N as libcosim gives them (its last-value
    observer has nothing before the first step)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(str(ssp))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index["plant"])}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    wanted = [refs[n] for n in plant_names]
    rows = []
    for k in range(1, steps + 1):
        assert execution.step(1), f"libcosim refused step {k}"
        rows.append(observer.last_real_values(index["plant"], wanted))
    assert execution.status().current_time == round(steps * 0.005 * 1e9)
    return np.array(rows)


def side_by_side(controller_fmu: Path, plant_fmu: Path, steps: int, h: float) -> np.ndarray:
    """The plant's x at t_0 .. t_N when both FMUs step side by side (a Jacobi master)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    def open_(path):
        md = read_model_description(str(path))
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                        modelIdentifier=md.coSimulation.modelIdentifier)
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return fmu, {v.name: v.valueReference for v in md.modelVariables}

    (ctrl, cv), (plant, pv) = open_(controller_fmu), open_(plant_fmu)
    y = plant.getReal([pv[n] for n in SIGNALS])
    ctrl.setReal([cv[n] for n in SIGNALS], y)
    u = ctrl.getReal([cv["tau1"], cv["tau2"]])
    plant.setReal([pv["tau1"], pv["tau2"]], u)
    rows = [y[4:6]]
    for k in range(steps):
        t = k * h
        plant.doStep(t, h)
        ctrl.doStep(t, h)
        y = plant.getReal([pv[n] for n in SIGNALS])
        u = ctrl.getReal([cv["tau1"], cv["tau2"]])      # from y_k, before y_{k+1} is set
        ctrl.setReal([cv[n] for n in SIGNALS], y)
        plant.setReal([pv["tau1"], pv["tau2"]], u)
        rows.append(y[4:6])
    for fmu in (ctrl, plant):
        fmu.terminate()
        fmu.freeInstance()
    return np.array(rows)


def tracking_errors(x: np.ndarray, scenario, first: int = 0) -> tuple[float, float]:
    """max and RMS of |x - x_d(t_k)| over the scenario's error window (m); row i of ``x`` is
    step ``first + i``."""
    t = scenario.start_time + scenario.step * (first + np.arange(len(x)))
    err = np.linalg.norm(x - scenario.trajectory.sample(t)[:, :2], axis=1)
    w0, w1 = scenario.data["error_window"]
    inside = (t >= w0 - 1e-9) & (t <= w1 + 1e-9)
    return float(err[inside].max()), float(np.sqrt(np.mean(err[inside] ** 2)))


def main() -> int:
    from cosim import api

    sc = api.load_scenario("controller1")
    with tempfile.TemporaryDirectory() as tmp:
        exported = api.export(sc, Path(tmp) / "export")
        own = api.run(sc, Path(tmp) / "own", report=False).timeseries()
        ssp = api.run_system(exported.system, Path(tmp) / "ssp", report=False).timeseries()
        lib = run_libcosim(exported.system, sc.steps)
    rows = (("robocosim run controller1", own[["x1", "x2"]].to_numpy(), 0),
            ("robocosim run system.ssp", ssp[["plant.x1", "plant.x2"]].to_numpy(), 0),
            ("libcosim, system.ssp", lib, 1))
    w0, w1 = sc.data["error_window"]
    print(f"|x - x_d| over [{w0:g}, {w1:g}] s     max [mm]   RMS [mm]")
    for label, x, first in rows:
        peak, rms = tracking_errors(x, sc, first)
        print(f"{label:32s} {1e3 * peak:8.3f}   {1e3 * rms:8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
