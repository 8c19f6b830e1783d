"""Measure the bundled plant FMU: twin agreement, energy drift, cost of one step.

Run ``python -m tests.fmus.measure_plant [--out DIR]``: builds the FMUs into a temporary
folder (or DIR), then prints

- the largest joint-angle difference between the FMU and :class:`fmus.twin.Planar2RTwin`
  over 10 s of a torque profile at 5 ms steps (FMI 2.0 and 3.0);
- the relative kinetic-energy drift over 10 s with zero torque and damping;
- the median cost (microseconds) of one 5 ms step from Python: set 2 inputs, doStep, get 8
  outputs, through fmpy's low-level functions (``fmi2SetReal``, ... on FMU2Slave/FMU3Slave)
  and through the raw ctypes function pointers, with buffers allocated once.

It drives fmpy directly, like the tests (not collected by pytest: no ``test_`` prefix).
"""

from __future__ import annotations

import argparse
import ctypes
import math
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

H = 0.005
OUTPUTS = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")
INPUTS = ("tau1", "tau2")


def _open(path: Path, version: str, unzipdir: Path, reals: dict | None = None):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cls = FMU2Slave if version == "2.0" else FMU3Slave
    slave = cls(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(unzipdir)),
                modelIdentifier="Planar2R")
    slave.instantiate()
    if reals:
        (slave.setReal if version == "2.0" else slave.setFloat64)(
            [vr[k] for k in reals], list(reals.values()))
    if version == "2.0":
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
    else:
        slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    return slave, vr


def torque(t: float) -> tuple[float, float]:
    return (6.0 * math.sin(1.7 * t) + 2.0 * math.cos(0.6 * t),
            3.0 * math.cos(2.3 * t) - 1.0 + 0.5 * math.sin(5.0 * t))


def twin_error(path: Path, version: str, unzipdir: Path) -> float:
    """Max |q_fmu - q_twin| (rad) over 10 s of :func:`torque`, damping 0.4 and 0.2."""
    from fmus.twin import Planar2RTwin

    damping = {"damping1": 0.4, "damping2": 0.2}
    slave, vr = _open(path, version, unzipdir, damping)
    get = slave.getReal if version == "2.0" else slave.getFloat64
    put = slave.setReal if version == "2.0" else slave.setFloat64
    twin, worst = Planar2RTwin(damping), 0.0
    for k in range(round(10.0 / H)):
        tau = torque(k * H)
        put([vr["tau1"], vr["tau2"]], list(tau))
        twin.set_inputs(tau=tau)
        slave.doStep(k * H, H)
        twin.do_step(k * H, H)
        q = np.array(get([vr["q1"], vr["q2"]]))
        worst = max(worst, float(np.max(np.abs(q - twin.outputs()[:2]))))
    slave.terminate()
    slave.freeInstance()
    return worst


def energy_drift(path: Path, version: str, unzipdir: Path) -> float:
    """max |E(t) - E(0)| / E(0) over 10 s, zero torque and damping, qd(0) = (1.5, -2)."""
    from fmus.twin import Planar2RTwin

    slave, vr = _open(path, version, unzipdir, {"qd1_start": 1.5, "qd2_start": -2.0})
    get = slave.getReal if version == "2.0" else slave.getFloat64

    def energy():
        q1, q2, w1, w2 = get([vr[n] for n in OUTPUTS[:4]])
        return Planar2RTwin({"q1_start": q1, "q2_start": q2, "qd1_start": w1,
                             "qd2_start": w2}).kinetic_energy()

    e0, worst = energy(), 0.0
    for k in range(round(10.0 / H)):
        slave.doStep(k * H, H)
        worst = max(worst, abs(energy() - e0) / e0)
    slave.freeInstance()
    return worst


def step_cost(path: Path, version: str, unzipdir: Path, n: int = 20000) -> dict[str, float]:
    """Median microseconds of set 2 inputs + doStep + get 8 outputs, and of doStep alone."""
    slave, vr = _open(path, version, unzipdir)
    c = slave.component
    vr_in = (ctypes.c_uint32 * 2)(*[vr[n] for n in INPUTS])
    vr_out = (ctypes.c_uint32 * 8)(*[vr[n] for n in OUTPUTS])
    u, y = (ctypes.c_double * 2)(1.0, -0.5), (ctypes.c_double * 8)()
    if version == "2.0":
        names = ("fmi2SetReal", "fmi2DoStep", "fmi2GetReal")
        args = ((c, vr_in, 2, u), lambda t: (c, t, H, 1), (c, vr_out, 8, y))
    else:
        flag, last = ctypes.c_bool(), ctypes.c_double()
        ref = (ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(last))
        names = ("fmi3SetFloat64", "fmi3DoStep", "fmi3GetFloat64")
        args = ((c, vr_in, 2, u, 2), lambda t: (c, t, H, True, *ref), (c, vr_out, 8, y, 8))
    # fmpy's methods (status checked, optional call logging) and the ctypes functions under them
    wrapped = [getattr(slave, name) for name in names]
    raw = [slave._functions[name] for name in names]
    make = lambda fs: (lambda: fs[0](*args[0]), lambda t: fs[1](*args[1](t)),  # noqa: E731
                       lambda: fs[2](*args[2]))
    wrapped, raw = make(wrapped), make(raw)
    k = 0
    result = {}
    for label, (put, step, get) in (("fmpy fmi*", wrapped), ("raw ctypes", raw)):
        samples, alone = [], []
        for _ in range(n):
            t0 = time.perf_counter_ns()
            put()
            step(k * H)
            get()
            samples.append(time.perf_counter_ns() - t0)
            k += 1
        for _ in range(n):
            t0 = time.perf_counter_ns()
            step(k * H)
            alone.append(time.perf_counter_ns() - t0)
            k += 1
        result[f"{label}: set 2 + doStep + get 8"] = statistics.median(samples) / 1000
        result[f"{label}: doStep alone"] = statistics.median(alone) / 1000
    slave.freeInstance()
    return result


def main(argv: list[str] | None = None) -> int:
    from fmus.bundled import build_bundled

    parser = argparse.ArgumentParser(prog="python -m tests.fmus.measure_plant",
                                     description=__doc__)
    parser.add_argument("--out", type=Path, default=None, help="build directory")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        for path in build_bundled(out_dir=out, force=True):
            version = "2.0" if path.parent.name == "fmi2" else "3.0"
            unzipdir = Path(tmp) / f"unzipped-{version}"
            print(f"FMI {version}: {path}")
            error = twin_error(path, version, unzipdir)
            drift = energy_drift(path, version, unzipdir)
            print(f"  twin vs FMU, max |q| error over 10 s: {error:.3e} rad")
            print(f"  kinetic energy drift over 10 s:       {drift:.3e} (relative)")
            for label, us in step_cost(path, version, unzipdir).items():
                print(f"  {label:<36} {us:8.2f} us (median)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
