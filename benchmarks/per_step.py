"""Per-step costs of one 5 ms co-simulation step, each against raw FMU stepping in the
same process and the same minute.

Every figure is the median over ``repeat`` batches of ``number`` calls (microseconds per
call); the machine is shared, so ratios measured side by side mean more than absolutes.
"""

from __future__ import annotations

import ctypes
import math
import statistics
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

OUTPUTS = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")
H = 0.005


def median_us(fn, number: int, repeat: int) -> float:
    """Median over ``repeat`` batches of the cost of one call of ``fn`` (us)."""
    times = timeit.repeat(fn, number=number, repeat=repeat)
    return statistics.median(times) / number * 1e6


def _stepper(k0=0):
    """A closure keeping the communication-point counter (t_k = k h)."""
    state = {"k": k0}

    def next_t():
        k = state["k"]
        state["k"] = k + 1
        return k * H
    return next_t


def raw_fmpy(fmu_path: Path, number: int, repeat: int) -> float:
    """fmpy's low-level FMI 2.0 calls with buffers allocated once: set 2, doStep, get 8."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = extract(str(fmu_path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="raw")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    vin = (ctypes.c_uint * 2)(vr["tau1"], vr["tau2"])
    vout = (ctypes.c_uint * 8)(*[vr[n] for n in OUTPUTS])
    u, y = (ctypes.c_double * 2)(0.01, -0.01), (ctypes.c_double * 8)()
    comp, next_t = fmu.component, _stepper()

    def one():
        fmu.fmi2SetReal(comp, vin, 2, u)
        fmu.fmi2DoStep(comp, next_t(), H, 1)
        fmu.fmi2GetReal(comp, vout, 8, y)

    try:
        return median_us(one, number, repeat)
    finally:
        fmu.terminate()
        fmu.freeInstance()


def plant_wrapper(fmu_path: Path, number: int, repeat: int) -> float:
    """The same through cosim's plant (CoSimPlant.write, step, read)."""
    from cosim import fmu as fmu_access

    info = fmu_access.read_info(fmu_path)
    plant = fmu_access.open_plant(info, ["tau1", "tau2"], list(OUTPUTS))
    plant.u[:] = (0.01, -0.01)
    next_t = _stepper()

    def one():
        plant.write()
        plant.step(next_t(), H)
        plant.read()

    try:
        return median_us(one, number, repeat)
    finally:
        plant.close()


def law_steps(number: int, repeat: int) -> dict[str, dict[str, float]]:
    """Each bundled law's step alone, at the paper's initial state: the C law through its
    Python binding (``controller.native.laws.law_step``, what the per-step loop of an
    isolated plant calls) and the numba reference kernel (``controller.laws.kernels``)."""
    from controller.laws import kernels
    from controller.native.laws import law_step as native_step
    from cosim import api

    out = {}
    for name in api.PAPER_SCENARIOS:
        sc = api.load_scenario(name)
        y = np.r_[sc.q0, sc.qd0, 2.0353792651, 3.9949710561, 0.0, 0.0]
        r = sc.trajectory.sample(0.0)[0]
        n = sc.model.n
        theta, nxt = sc.theta0.copy(), np.empty_like(sc.theta0)
        u, diag = np.empty(n), np.empty(3 * n + 2)
        args = (sc.params, theta, y, r, H, u, nxt, diag)
        kernels.law_step(*args)                     # compile the reference first
        out[name] = {"c_binding_us": median_us(lambda: native_step(*args), number, repeat),
                     "numba_us": median_us(lambda: kernels.law_step(*args), number, repeat)}
    return out


def closed_loop(number_steps: int, repeat: int) -> float:
    """Marginal cost of one recorded closed-loop step of the paper's Controller I run:
    (wall(long run) - wall(short run)) / (extra steps) of the master (no HTML report), so
    that set-up, compilation and folder writing cancel out."""
    from cosim import api, master

    def wall(duration: float) -> float:
        sc = api.load_scenario("controller1", {"duration": duration,
                                               "error_window": [0.0, duration]})
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            master.run(sc, Path(tmp) / "run", progress=False)
            return time.perf_counter() - t0

    wall(1.0)  # warm: load the compiled kernels
    short, long_ = 1.0, 1.0 + number_steps * H
    marginal = [(wall(long_) - wall(short)) / number_steps * 1e6 for _ in range(repeat)]
    return statistics.median(marginal)


def realtime_factor(step_us: float) -> float:
    return H * 1e6 / step_us if step_us > 0 else math.inf
