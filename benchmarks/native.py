"""python -m benchmarks.native [--quick]: the C kernels' cost per call, 2 joints against 7.

For the paper's planar2r and the Panda (when example-robot-data is installed): Y_d and the
Jacobian called by compiled code through their addresses (benchmarks/native_loop.c, the way
the compiled loop calls them), through NativeRobot from Python (input checks and copies
included), and the numba reference in a compiled loop for comparison; then the
Panda/planar2r ratios, and the library's first build and a later load. Nothing here
asserts: the machine is shared; read the ratios, measured side by side.
"""

from __future__ import annotations

import argparse
import ctypes
import importlib.metadata
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.per_step import median_us

ROOT = Path(__file__).resolve().parents[1]
P = ctypes.c_void_p


def _arms() -> dict:
    """name -> (description path, options) of the arms measured."""
    arms = {"planar2r": (ROOT / "controller/robots/descriptions/planar2r.toml", {})}
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return arms
    for file in dist.files or []:
        if file.as_posix().endswith("robots/panda_description/urdf/panda.urdf"):
            arms["panda"] = (Path(file.locate()), {"tip": "panda_hand_tcp",
                                                   "task": ("x", "y", "z")})
    return arms


def _derive(path: Path, options: dict):
    from controller.robots import description
    from controller.robots.derive.derivation import derive
    from controller.robots.description import Options

    model = derive(description.read(path, Options(**options)))
    return model.data, np.array([e.value for e in model.a_k])


def _loops(folder: Path):
    """The compiled timing loops (native_loop.c), loaded."""
    from controller.native.build import SOURCE_DIR
    from robocosim.compiler import CFLAGS, compile_shared

    out = folder / "native_loop.so"
    compile_shared([Path(__file__).with_name("native_loop.c")], out, include_dirs=(SOURCE_DIR,),
                   flags=CFLAGS, what="the benchmark's timing loops")
    lib = ctypes.CDLL(str(out))
    lib.bench_Y_d.argtypes = (P,) * 8 + (ctypes.c_int64, P)
    lib.bench_jacobian.argtypes = (P,) * 6 + (ctypes.c_int64, P)
    lib.bench_Y_d.restype = lib.bench_jacobian.restype = ctypes.c_double
    return lib


def _compiled_caller(loops, robot, q, a_k, count: int, repeat: int) -> dict[str, float]:
    """us per call of Y_d and jacobian called from C through their addresses."""
    fn = robot.functions
    n = robot.n
    qd, z, zd = np.full(n, 0.3), np.full(n, -0.2), np.full(n, 0.1)
    Y, J = np.empty((n, robot.p_d)), np.empty((robot.m, n))
    work, sink = np.empty(robot.workspace_size), np.empty(1)
    out = {}
    for name, call in (
            ("Y_d", lambda x: loops.bench_Y_d(fn["Y_d"], robot.handle, x.ctypes.data,
                                              qd.ctypes.data, z.ctypes.data, zd.ctypes.data,
                                              Y.ctypes.data, work.ctypes.data, count,
                                              sink.ctypes.data)),
            ("jacobian", lambda x: loops.bench_jacobian(fn["jacobian"], robot.handle,
                                                        x.ctypes.data, a_k.ctypes.data,
                                                        J.ctypes.data, work.ctypes.data,
                                                        count, sink.ctypes.data))):
        out[name] = statistics.median(call(q.copy()) for _ in range(repeat)) * 1e6
    return out


def _python_caller(robot, q, a_k, number: int, repeat: int) -> dict[str, float]:
    """us per call of NativeRobot.Y_d and .jacobian from Python."""
    qd = np.full(robot.n, 0.3)
    return {"Y_d": median_us(lambda: robot.Y_d(q, qd, qd, qd), number, repeat),
            "jacobian": median_us(lambda: robot.jacobian(q, a_k), number, repeat)}


def _numba_reference(data, q, a_k, count: int, repeat: int) -> dict[str, float]:
    """us per call of the numba kernels called from a numba loop."""
    import numba

    from controller.robots import kernels

    @numba.njit
    def loop_Y_d(d, q, count):
        q = q.copy()
        acc = 0.0
        for _ in range(count):
            q[0] += 1e-9
            acc += kernels.Y_d(d, q, q, q, q)[0, 0]
        return acc

    @numba.njit
    def loop_jacobian(d, q, a_k, count):
        q = q.copy()
        acc = 0.0
        for _ in range(count):
            q[0] += 1e-9
            acc += kernels.jacobian(d, q, a_k)[0, 0]
        return acc

    out = {}
    for name, call in (("Y_d", lambda c: loop_Y_d(data, q, c)),
                       ("jacobian", lambda c: loop_jacobian(data, q, a_k, c))):
        call(1)  # compile
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            call(count)
            times.append((time.perf_counter() - start) / count)
        out[name] = statistics.median(times) * 1e6
    return out


def build_times() -> dict[str, float]:
    """The library's first build into an empty cache (s), and loading it again in a new
    process (ms: the cache key, the library's checksum, dlopen)."""
    from controller.native import build

    code = ("import time; from controller.native import library; t = time.perf_counter(); "
            "library.library(); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as tmp:
        previous = os.environ.get("ROBOCOSIM_CACHE_DIR")
        os.environ["ROBOCOSIM_CACHE_DIR"] = tmp
        try:
            start = time.perf_counter()
            build.library_path(sanitize=False)
            first = time.perf_counter() - start
            result = subprocess.run([sys.executable, "-c", code], capture_output=True,
                                    text=True, check=True)
        finally:
            if previous is None:
                del os.environ["ROBOCOSIM_CACHE_DIR"]
            else:
                os.environ["ROBOCOSIM_CACHE_DIR"] = previous
    return {"first_build_s": first, "later_load_ms": float(result.stdout) * 1e3}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.native", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    count, number, repeat = (20000, 2000, 5) if args.quick else (200000, 20000, 9)
    from controller.native import NativeRobot

    fig = {"build": build_times()}
    with tempfile.TemporaryDirectory() as tmp:
        loops = _loops(Path(tmp))
        for name, (path, options) in _arms().items():
            data, a_k = _derive(path, options)
            robot = NativeRobot(data)
            q = np.linspace(-0.9, 0.8, data.n)
            fig[name] = {"C, compiled caller": _compiled_caller(loops, robot, q, a_k, count,
                                                                repeat),
                         "C, NativeRobot from Python": _python_caller(robot, q, a_k, number,
                                                                      repeat),
                         "numba reference, compiled caller": _numba_reference(
                             data, q, a_k, count // 4, repeat),
                         "sizes": f"n={data.n} m={data.m} p_k={data.p_k} p_d={data.p_d}"}
    report(fig)
    return 0


def report(fig: dict) -> None:
    arms = [a for a in ("planar2r", "panda") if a in fig]
    print("per call (median, microseconds)   " + "".join(f"{a:>22s}" for a in arms)
          + ("   panda/planar2r" if len(arms) == 2 else ""))
    for way in ("C, compiled caller", "C, NativeRobot from Python",
                "numba reference, compiled caller"):
        for kernel in ("Y_d", "jacobian"):
            values = [fig[a][way][kernel] for a in arms]
            line = f"  {kernel:9s}{way:33s}" + "".join(f"{v:14.3f}" for v in values)
            if len(values) == 2:
                line += f"{values[1] / values[0]:17.1f}x"
            print(line)
    for a in arms:
        print(f"  {a}: {fig[a]['sizes']}")
    if "panda" not in fig:
        print("  (no Panda: pip install example-robot-data)")
    b = fig["build"]
    print(f"library: first build {b['first_build_s']:.2f} s, "
          f"a later load in a new process {b['later_load_ms']:.1f} ms")


if __name__ == "__main__":
    sys.exit(main())
