"""python -m benchmarks.compiled_loop [--quick]: the compiled closed loop against the FMU's
own doStep, and a law step on 7 joints against 2, as ratios measured in one run.

Targets (issue 21): the compiled closed loop of the paper's Controller I, recorded, at most
1.5x the bare fmi2DoStep of the same FMU in the same run; the Controller I law step on the
Panda (7 joints, redundant) at most 10x the one on the paper's 2-joint arm.

- bare fmi2DoStep: the bundled plant's doStep called from C through its address
  (benchmarks/native_loop.c), inputs held, t_k = k h;
- compiled block alone: NativeLoop's rows of get, cycle, set and doStep, nothing recorded;
- compiled closed loop, recorded: the marginal cost of a step of ``robocosim run``'s master
  with the compiled loop (cosim.master.native_loop.NativeLoop in place of loop._Loop),
  (wall(long run) - wall(short run)) / extra steps, so that set-up and the folder cancel
  out: get, law, limits, set, doStep and the record row, its Parquet file and metrics;
- the same with the per-step numba loop (loop._Loop), and raw fmpy set/doStep/get, for
  comparison;
- Controller I's law step: rc_controller1 called from C through its address, from Python
  (controller.native.laws.law_step), and the numba kernel called from Python.

Nothing here asserts: the machine is shared; read the ratios, measured side by side.
"""

from __future__ import annotations

import argparse
import ctypes
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.per_step import H, median_us, raw_fmpy

P = ctypes.c_void_p


def _loops(folder: Path):
    from benchmarks import native

    lib = native._loops(folder)
    lib.bench_do_step.argtypes = (P, P, ctypes.c_double, ctypes.c_double, ctypes.c_int64,
                                  ctypes.c_int64, P)
    lib.bench_do_step.restype = ctypes.c_double
    lib.bench_law.argtypes = (P,) * 6 + (ctypes.c_double,) + (P,) * 4 + (ctypes.c_int64, P)
    lib.bench_law.restype = ctypes.c_double
    return lib


def bare_do_step(loops, fmu_path: Path, count: int, repeat: int) -> float:
    """us per fmi2DoStep of the plant, called from C, inputs held."""
    from cosim import fmu as fmu_access

    info = fmu_access.read_info(fmu_path)
    plant = fmu_access.open_plant(info, ["tau1", "tau2"], ["q1", "q2"])
    plant.u[:] = (0.01, -0.01)
    plant.write()
    address = ctypes.cast(plant._do, P).value
    status, k, times = np.zeros(1, dtype=np.int64), 0, []
    try:
        for _ in range(repeat):
            times.append(loops.bench_do_step(address, plant._comp, 0.0, H, k, count,
                                             status.ctypes.data))
            k += count
            if status[0]:
                raise RuntimeError(f"fmi2DoStep returned {status[0]}")
    finally:
        plant.close()
    return statistics.median(times) * 1e6


def _wall(duration: float, compiled: bool) -> float:
    from cosim import api
    from cosim.master import loop
    from cosim.master.native_loop import NativeLoop

    sc = api.load_scenario("controller1", {"duration": duration,
                                           "error_window": [0.0, duration]})
    saved = loop._Loop
    loop._Loop = NativeLoop if compiled else saved
    try:
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            loop.run(sc, Path(tmp) / "run", progress=False)
            return time.perf_counter() - start
    finally:
        loop._Loop = saved


def closed_loop(steps: int, repeat: int, compiled: bool) -> float:
    """us per recorded step of the master's Controller I run (marginal)."""
    _wall(1.0, compiled)  # load what it loads
    short, long_ = 1.0, 1.0 + steps * H
    return statistics.median((_wall(long_, compiled) - _wall(short, compiled)) / steps * 1e6
                             for _ in range(repeat))


def block_alone(rows: int, repeat: int) -> float:
    """us per row of the compiled block alone (get, cycle, set, doStep; nothing recorded):
    NativeLoop's runner on the bundled plant, its rows prefilled once."""
    from cosim import fmu as fmu_access
    from cosim import scenario as scenarios
    from cosim.master import layout
    from cosim.master.metrics import MetricsAccumulator
    from cosim.master.native_loop import NativeLoop
    from cosim.master.recorder import Recorder
    from cosim.plant import setup as plant_setup
    from controller.laws.base import sizes_of

    sc = scenarios.load("controller1", {"duration": 3600.0})
    setup = plant_setup.prepare(sc)
    plant = fmu_access.open_plant(setup.info, setup.inputs, setup.outputs, setup.parameters,
                                  start_time=sc.start_time, interface=setup.interface)
    cols = layout.layout(sizes_of(sc.model), sc.theta0.size)
    try:
        plant.read()
        with tempfile.TemporaryDirectory() as tmp:
            names = {f"c{i}": "1" for i in range(cols.width)}
            loop = NativeLoop(sc, setup, plant, Recorder(Path(tmp), names, rows),
                              MetricsAccumulator(cols, sc.data["error_window"], True))
            times, k = [], 0
            for _ in range(repeat):
                loop.k = k
                loop._prefill(rows)
                start = time.perf_counter()
                result = loop.runner.run(rows, k, sc.steps, sc.start_time, sc.step, math.inf)
                times.append((time.perf_counter() - start) / result.done)
                k += result.done
    finally:
        plant.close()
    return statistics.median(times) * 1e6


def _panda_params():
    """Controller I's parameters on the Panda (damping null space) and its a_k, a_d."""
    from benchmarks.native import _arms
    from controller import laws
    from controller.robots import description
    from controller.robots.derive.derivation import derive
    from controller.robots.description import Options

    arms = _arms()
    if "panda" not in arms:
        return None
    path, options = arms["panda"]
    model = derive(description.read(path, Options(**options)))
    d = model.data
    shim = type("Model", (), {"n": d.n, "m": d.m_pos + 3 * d.orient, "n_ad": len(model.a_d),
                              "n_ak": len(model.a_k), "data": d})
    params = laws.get("controller1").make_params(shim, K=20.0, alpha=5.0, beta=0.5,
                                                 Gamma_d=1.0, Gamma_k=1.0,
                                                 null_space={"kind": "damping"})
    return params, np.array([e.value for e in model.a_k]), np.array([e.value for e in
                                                                    model.a_d])


def _state(params, a_k, a_d):
    """theta, y and r at a configuration away from singularities (x from the kernels)."""
    from controller.native import NativeRobot

    d = params.robot
    robot = NativeRobot(d)
    q = np.linspace(-0.9, 0.8, d.n) if d.n > 2 else np.array([np.pi / 12, np.pi / 3])
    qd = np.full(d.n, 0.1)
    x = robot.fkine(q, a_k)
    xd = robot.jacobian(q, a_k) @ qd
    m = d.m_pos
    r = np.concatenate([x + 0.01, np.zeros(m), np.zeros(m)])
    return np.concatenate([a_d, a_k * 1.1]), np.concatenate([q, qd, x, xd]), r


def law_step(loops, params, a_k, a_d, count: int, number: int, repeat: int) -> dict:
    """us per Controller I step: compiled caller, the Python binding, numba from Python."""
    from controller.laws import kernels
    from controller.native.library import library
    from controller.native.laws import NativeLaw

    law = NativeLaw(params)
    theta, y, r = _state(params, a_k, a_d)
    u, nxt, diag = np.empty(law.n), np.empty(law.n_theta), np.empty(law.ndiag)
    work, sink = np.empty(law.workspace_size), np.empty(1)
    address = ctypes.cast(library().rc_controller1, P).value
    status = law.step(theta, y, r, H, u, nxt, diag)
    compiled = statistics.median(
        loops.bench_law(address, law.robot_handle, law.law_handle, theta.ctypes.data,
                        y.copy().ctypes.data, r.ctypes.data, H, u.ctypes.data,
                        nxt.ctypes.data, diag.ctypes.data, work.ctypes.data, count,
                        sink.ctypes.data) for _ in range(repeat)) * 1e6
    kernels.law_step(params, theta, y, r, H, u, nxt, diag)   # compile
    return {"status": status, "C, compiled caller": compiled,
            "C, law_step from Python": median_us(
                lambda: law.step(theta, y, r, H, u, nxt, diag), number, repeat),
            "numba, law_step from Python": median_us(
                lambda: kernels.law_step(params, theta, y, r, H, u, nxt, diag), number // 4,
                repeat),
            "sizes": f"n={law.n} m={law.m} p_k={law.p_k} p_d={law.p_d}"}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.compiled_loop",
                                     description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    count, number, repeat = (20000, 2000, 5) if args.quick else (200000, 20000, 9)
    steps = 4000 if args.quick else 40000
    from cosim import scenario as scenarios
    from fmus.bundled import ensure_bundled

    fmu = ensure_bundled("2.0")
    fig = {"load": os.getloadavg()}
    with tempfile.TemporaryDirectory() as tmp:
        loops = _loops(Path(tmp))
        fig["bare_do_step_us"] = bare_do_step(loops, fmu, count // 10, repeat)
        fig["block_us"] = block_alone(4096, repeat)
        fig["compiled_us"] = closed_loop(steps, 3, compiled=True)
        fig["numba_us"] = closed_loop(steps, 3, compiled=False)
        fig["raw_fmpy_us"] = raw_fmpy(fmu, number, repeat)
        fig["compiled_us_again"] = closed_loop(steps, 3, compiled=True)
        fig["bare_do_step_us_again"] = bare_do_step(loops, fmu, count // 10, repeat)
        sc = scenarios.load("controller1")
        paper = (sc.params, sc.model.true_parameters({})[1], sc.model.true_parameters({})[0])
        fig["law planar2r"] = law_step(loops, *paper, count, number, repeat)
        panda = _panda_params()
        if panda is not None:
            fig["law panda"] = law_step(loops, *panda, count // 10, number // 10, repeat)
    fig["load_after"] = os.getloadavg()
    report(fig)
    return 0


def report(fig: dict) -> None:
    bare = 0.5 * (fig["bare_do_step_us"] + fig["bare_do_step_us_again"])
    compiled = 0.5 * (fig["compiled_us"] + fig["compiled_us_again"])
    print(f"per 5 ms step of controller1 on the bundled plant (median, us); load average "
          f"{fig['load'][0]:.2f} before, {fig['load_after'][0]:.2f} after")
    print(f"  bare fmi2DoStep, from C              {fig['bare_do_step_us']:8.2f}   "
          f"(again at the end: {fig['bare_do_step_us_again']:.2f})")
    print(f"  compiled closed loop, recorded       {fig['compiled_us']:8.2f}   (again: "
          f"{fig['compiled_us_again']:.2f})   {compiled / bare:5.2f}x bare doStep "
          f"(target <= 1.5x)")
    print(f"  compiled block alone, not recorded   {fig['block_us']:8.2f}   "
          f"{fig['block_us'] / bare:5.2f}x bare doStep (get, cycle, set, doStep)")
    print(f"  numba per-step loop, recorded        {fig['numba_us']:8.2f}   "
          f"{fig['numba_us'] / bare:5.2f}x bare doStep")
    print(f"  raw fmpy set / doStep / get          {fig['raw_fmpy_us']:8.2f}   "
          f"{fig['raw_fmpy_us'] / bare:5.2f}x bare doStep")
    arms = [a for a in ("planar2r", "panda") if f"law {a}" in fig]
    print("Controller I law step (median, us)    " + "".join(f"{a:>12s}" for a in arms)
          + ("   panda/planar2r" if len(arms) == 2 else ""))
    for way in ("C, compiled caller", "C, law_step from Python", "numba, law_step from Python"):
        values = [fig[f"law {a}"][way] for a in arms]
        line = f"  {way:36s}" + "".join(f"{v:12.3f}" for v in values)
        if len(values) == 2:
            line += f"{values[1] / values[0]:15.1f}x" + ("  (target <= 10x)"
                                                         if way.endswith("caller") else "")
        print(line)
    for a in arms:
        print(f"  {a}: {fig[f'law {a}']['sizes']}, status {fig[f'law {a}']['status']}")
    if "law panda" not in fig:
        print("  (no Panda: pip install example-robot-data)")


if __name__ == "__main__":
    sys.exit(main())
