"""Each FMI 2.0 instance's messages reach its own log, and nothing of a finished run is left
for a later FMU to call: robocosim routes the variadic logger per instance
(controller/native/c/fmilog.c) instead of fmpy's one logger per process."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from cosim import fmu
from cosim.fmu import slave
from fmus.bundled import ensure_bundled
from robocosim.errors import FmuError

AFTER_A_RUN = """
import tempfile, fmpy
from fmpy.fmi1 import FMICallException
from cosim import api
from fmus.bundled import ensure_bundled
r = api.run(api.load_scenario("controller1", {"duration": 0.1, "error_window": [0, 0.1]}),
            tempfile.mkdtemp() + "/r", report=False)
assert r.status == "ok"
try:
    fmpy.simulate_fmu(str(ensure_bundled("2.0")), stop_time=0.05, step_size=0.005,
                      start_values={"q1_start": float("nan")})
except FMICallException as exc:
    print("refused:", exc)
"""


def test_an_fmu_that_fmpy_loads_after_a_run_logs_without_crashing_the_process():
    """Before, fmpy's process-wide proxy still pointed at the finished run's freed logger,
    and the refused start value below crashed the interpreter (SIGSEGV)."""
    done = subprocess.run([sys.executable, "-c", AFTER_A_RUN], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
    assert "refused: fmi2SetReal failed with status 3" in done.stdout


def test_two_live_instances_keep_their_own_messages():
    info = fmu.read_info(ensure_bundled("2.0"))
    quiet = slave.CoSimPlant(info, ["tau1", "tau2"], ["q1", "q2"])
    try:
        with pytest.raises(FmuError, match="q1_start"):
            slave.CoSimPlant(info, ["tau1", "tau2"], ["q1", "q2"],
                             parameters={"q1_start": math.nan})
        quiet.step(0.0, 0.005)
        assert quiet.log.last_problem() is None
        # the refused instance registered its logger after this one and is gone: this
        # one's message still reaches this one's log (fmpy's proxy sent it to the other's)
        with pytest.raises(FmuError, match="the FMU logged: .*0.0075"):
            quiet.step(0.005, 0.0075)
        assert "0.0075" in quiet.log.last_problem()
    finally:
        quiet.close()
