"""The exported system and controller in other FMI tools: what each gives, or the error it
stops with. ``python -m tests.cosim.ssp.other_masters`` prints the figures of docs/ssp.md and
docs/controller-fmu.md ("using the controller FMU in another tool"); the tests of
test_other_masters.py hold each of them.

- :func:`fmpy_ssp`: fmpy.ssp.simulate_ssp on system.ssp, with the stop time and step given
  (it reads neither from the SSD), and what it set on the controller's inputs first (in a
  process of its own);
- :func:`libcosim_fmi3`: libcosim on the FMI 3.0 system;
- :func:`open_loop`: fmpy.simulate_fmu on the controller alone (inputs held at their starts).
"""

from __future__ import annotations

import importlib.util
import io
import json
import os
import subprocess
import sys
import tempfile
from contextlib import redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tests.cosim.ssp.libcosim_run import run_libcosim, tracking_errors

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "docs" / "examples"


@dataclass
class Outcome:
    """How a tool's run ended: the error it raised (None: it ran to the end), what it
    printed, and the first value it set on the controller's q1 and x1."""

    error: str | None
    printed: str
    first_inputs: dict


def _fmpy_ssp_here(ssp: str, stop_time: float, step: float) -> dict:
    """fmpy.ssp on ``ssp`` in this process: the error, what was printed, the first values
    set on controller.q1 and x1."""
    from fmpy.ssp import simulation

    first, original = {}, simulation.set_value

    def set_value(component, name, value):
        if component.name == "controller" and name in ("q1", "x1"):
            first.setdefault(name, value)
        original(component, name, value)

    simulation.set_value, out, error = set_value, io.StringIO(), None
    try:
        with redirect_stdout(out):
            simulation.simulate_ssp(ssp, stop_time=stop_time, step_size=step)
    except Exception as exc:                       # noqa: BLE001 - the tool's own error
        error = f"{type(exc).__name__}: {exc}"
    return {"error": error, "printed": out.getvalue(), "first_inputs": first}


def fmpy_ssp(ssp: Path, stop_time: float, step: float, scratch: Path) -> Outcome:
    """Run ``ssp`` with fmpy.ssp in a fresh Python process, its temporary folders (which it
    leaves behind on an error) under ``scratch``. A fresh process: in one where robocosim
    ran an FMU in-process before, fmpy's FMI 2.0 logger proxy crashes the process when an
    FMU loaded afterwards logs (robocosim's own callback, freed, is called)."""
    env = {**os.environ, "TMPDIR": str(scratch)}
    result = subprocess.run([sys.executable, "-m", "tests.cosim.ssp.other_masters", "fmpy-ssp",
                             str(ssp), repr(stop_time), repr(step)], capture_output=True,
                            text=True, timeout=600, env=env, cwd=ROOT, check=True)
    found = json.loads(result.stdout.strip().splitlines()[-1])
    return Outcome(found["error"], found["printed"], found["first_inputs"])


def libcosim_fmi3(ssp: Path) -> Outcome:
    """Create a libcosim execution of the FMI 3.0 ``ssp``."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    try:
        CosimExecution.from_ssp_file(str(ssp))
    except Exception as exc:                       # noqa: BLE001
        return Outcome(f"{type(exc).__name__}: {exc}", "", {})
    return Outcome(None, "", {})


def open_loop(controller: Path, times=(0.1, 1.0, 10.0)) -> dict[float, tuple]:
    """fmpy.simulate_fmu on the controller alone, its defaults: time -> (tau1, tau2, status,
    ahat_d1) at the recorded point nearest to it."""
    from fmpy import simulate_fmu

    r = simulate_fmu(str(controller), output=["tau1", "tau2", "status", "ahat_d1"])
    out = {}
    for t in times:
        i = int(np.argmin(np.abs(r["time"] - t)))
        out[t] = (float(r["tau1"][i]), float(r["tau2"][i]), int(r["status"][i]),
                  float(r["ahat_d1"][i]))
    return out


def example(name: str):
    """A script of docs/examples as a module."""
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main() -> int:
    from cosim import api

    sc = api.load_scenario("controller1")
    w0, w1 = sc.data["error_window"]
    with tempfile.TemporaryDirectory() as tmp:
        e2 = api.export(sc, Path(tmp) / "fmi2")
        e3 = api.export(sc, Path(tmp) / "fmi3", fmi_version="3.0")
        own = api.run(sc, Path(tmp) / "own", report=False).timeseries()
        x_own = own[["x1", "x2"]].to_numpy()
        print(f"|x - x_d| over [{w0:g}, {w1:g}] s            max [mm]   RMS [mm]")
        rows = [("robocosim run controller1", x_own, 0),
                ("libcosim, FMI 2.0 system.ssp", run_libcosim(e2.system, sc.steps), 1)]
        for version, e in (("2.0", e2), ("3.0", e3)):
            loop = np.array(example("fmpy_simulate").run(str(e.controller.parent))[0])
            rows.append((f"fmpy.simulate_fmu, FMI {version}", loop[:, 5:7], 0))
            same = np.array_equal(loop, own[["t", "q1", "q2", "qd1", "qd2", "x1", "x2", "xd1",
                                             "xd2", "tau1", "tau2"]].to_numpy())
            print(f"  (fmpy.simulate_fmu, FMI {version}: the same bits as robocosim: {same})")
        for label, x, first in rows:
            peak, rms = tracking_errors(x, sc, first)
            print(f"{label:38s} {1e3 * peak:8.3f}   {1e3 * rms:8.3f}")
        for label, outcome in (("fmpy.ssp, FMI 2.0", fmpy_ssp(e2.system, 10.0, sc.step, tmp)),
                               ("fmpy.ssp, FMI 3.0", fmpy_ssp(e3.system, 10.0, sc.step, tmp)),
                               ("libcosim, FMI 3.0", libcosim_fmi3(e3.system))):
            print(f"{label}: {outcome.error or 'ran to the end'}")
            if outcome.printed.strip():
                print(f"    printed: {outcome.printed.strip()}")
            if outcome.first_inputs:
                print(f"    first values set on the controller: {outcome.first_inputs}")
        for t, (tau1, tau2, status, ahat) in open_loop(e2.controller).items():
            print(f"open loop, t = {t:g} s: tau = ({tau1:.3g}, {tau2:.3g}) N.m, "
                  f"status {status}, ahat_d1 = {ahat:.3g}")
    return 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["fmpy-ssp"]:
        print(json.dumps(_fmpy_ssp_here(sys.argv[2], float(sys.argv[3]), float(sys.argv[4]))))
        sys.exit(0)
    sys.exit(main())
