"""Faults of the plant during a run: error, discard and fatal statuses, non-finite outputs, a
crash of the FMU's binary; each ends the run with a status and a message, the data kept."""

from __future__ import annotations

import ctypes
import json
import subprocess
import sys

import numpy as np
import pytest

from cosim import api, fmu
from cosim.cli import main
from cosim.fmu import logger, slave
from cosim.master import native_loop
from robocosim.errors import FmuError

SHORT = {"duration": 2.0, "error_window": [1.0, 2.0]}
RECORD = ["t", "q1", "q2", "qd1", "qd2", "x1", "x2", "tau1", "tau2", "ahat_k1"]
OUTPUTS = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """controller1 on the bundled plant for 2 s: what the faulty plants match up to a fault."""
    return api.run(api.load_scenario("controller1", SHORT),
                   tmp_path_factory.mktemp("ref") / "run").timeseries()


def assert_rows_kept(result, reference, rows: int):
    df = result.timeseries()
    assert result.metrics["rows"] == len(df) == rows
    np.testing.assert_array_equal(df[RECORD].to_numpy(), reference[RECORD].to_numpy()[:rows])


@pytest.mark.parametrize("isolate", [False, True], ids=["in-process", "isolated"])
def test_fmu_error_at_1s_ends_the_run_failed_naming_fmu_function_time(isolate, test_fmus,
                                                                     reference, tmp_path):
    sc = api.load_scenario("controller1", {**SHORT, "plant.fmu": str(test_fmus["ErrorAt1s"]),
                                           "plant.isolate": isolate})
    result = api.run(sc, tmp_path / "run")
    assert result.status == "failed"
    assert result.metrics["message"].startswith("ErrorAt1s.fmu: fmi2DoStep: t=1 s: returned "
                                                "ERROR; the FMU logged: ")
    assert "injected fault: the drive reports an overcurrent" in result.metrics["message"]
    assert_rows_kept(result, reference, 201)           # t = 0 .. 1 s, row 200 before the step
    assert "injected fault" in (result.folder / "fmu.log").read_text()


def test_crash_of_an_isolated_fmu_ends_the_run_failed_with_its_data(test_fmus, reference,
                                                                   tmp_path):
    sc = api.load_scenario("controller1", {**SHORT, "plant.fmu": str(test_fmus["CrashAt05s"]),
                                           "plant.isolate": True})
    result = api.run(sc, tmp_path / "run")
    assert result.status == "failed"
    assert result.metrics["message"].startswith(
        "CrashAt05s.fmu: crashed (signal SIGSEGV) during fmi2DoStep at t=0.5 s")
    assert_rows_kept(result, reference, 101)
    manifest = json.loads((result.folder / "manifest.json").read_text())
    assert manifest["fmu"]["isolated"] is True


def test_isolate_flag_turns_a_crash_into_exit_1(test_fmus, tmp_path, capsys):
    code = main(["run", "controller1", "--plant", str(test_fmus["CrashAt05s"]), "--isolate",
                 "--set", "duration=1.0", "--set", "error_window=[0.5, 1.0]",
                 "--out", str(tmp_path / "run")])
    assert code == 1
    assert "crashed (signal SIGSEGV)" in capsys.readouterr().out
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["status"] == "failed" and metrics["rows"] == 101


def test_crash_without_isolation_takes_the_process_down(test_fmus, tmp_path):
    """Why --isolate exists: in-process, the FMU's SIGSEGV is the host's."""
    command = [sys.executable, "-c", "from cosim.cli import entrypoint; entrypoint()", "run",
               "controller1", "--plant", str(test_fmus["CrashAt05s"]), "--set", "duration=1.0",
               "--set", "error_window=[0.5, 1.0]", "--out", str(tmp_path / "run"), "--quiet"]
    code = subprocess.run(command, capture_output=True, timeout=300).returncode
    assert code == -11


def test_isolated_run_is_identical_to_the_in_process_run(tmp_path):
    runs = [api.run(api.load_scenario("estimated_inertia", {**SHORT, "plant.isolate": iso}),
                    tmp_path / str(iso)) for iso in (False, True)]
    assert [r.status for r in runs] == ["ok", "ok"]
    np.testing.assert_array_equal(runs[0].timeseries().to_numpy(),
                                  runs[1].timeseries().to_numpy())


class _Statuses:
    """fmi2DoStep as the real one, except that from ``at`` on it returns ``status``."""

    def __init__(self, real, status: int, at: float, log: logger.MessageLog):
        self.real, self.status, self.at, self.log = real, status, at, log
        self.calls_after = 0

    def __call__(self, comp, t, h, flag):
        if t >= self.at - 1e-12:
            self.calls_after += 1
            self.log.add(self.status, b"test", b"step refused by the test")
            return self.status
        return self.real(comp, t, h, flag)


#: fmi2DoStep(component, t, h, noSetFMUStatePriorToCurrentPoint) and
#: fmi2GetReal(component, vr[], nvr, value[]) as C function types, so that a fault made in
#: Python is called from the compiled loop as the FMU's own function would be
DO_STEP = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double, ctypes.c_double,
                           ctypes.c_int)
GET_REAL = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint),
                            ctypes.c_size_t, ctypes.POINTER(ctypes.c_double))
LOOPS = ["compiled", "python"]


def _choose_loop(loop: str, monkeypatch) -> None:
    """Run on the compiled block (C callbacks) or force the per-step Python loop."""
    if loop == "python":
        monkeypatch.setattr(native_loop, "unsupported", lambda scenario, plant: "the test")


def _faulty_plant(bundled_fmus, status: int, at: float):
    plant = slave.CoSimPlant(fmu.read_info(bundled_fmus["2.0"]), ["tau1", "tau2"], OUTPUTS)
    plant._do = _Statuses(plant._do, status, at, plant.log)
    freed = []
    plant._fmu.freeInstance = lambda: freed.append(True)
    return plant, freed


@pytest.mark.parametrize("status, label, frees", [(2, "DISCARD", True), (3, "ERROR", True),
                                                  (4, "FATAL", False)])
def test_status_worse_than_warning_raises_and_fatal_allows_no_further_call(
        status, label, frees, bundled_fmus):
    plant, freed = _faulty_plant(bundled_fmus, status, at=0.01)
    plant.step(0.0, 0.005)
    plant.step(0.005, 0.005)
    with pytest.raises(FmuError, match=rf"Planar2R.fmu: fmi2DoStep: t=0.01 s: returned {label}; "
                                       rf"the FMU logged: \[{label}\] test: step refused"):
        plant.step(0.01, 0.005)
    plant.close()
    assert bool(freed) is frees            # after FATAL not even fmi2FreeInstance is called


@pytest.mark.parametrize("loop", LOOPS)
@pytest.mark.parametrize("status, label", [(2, "DISCARD"), (4, "FATAL")])
def test_discard_or_fatal_mid_run_ends_the_run_failed_with_the_data_kept(
        status, label, loop, monkeypatch, reference, tmp_path):
    opened = slave.CoSimPlant._open
    _choose_loop(loop, monkeypatch)

    def open_then_fail_from_half_a_second(self):
        opened(self)
        self._do = DO_STEP(_Statuses(self._do, status, 0.5, self.log))
        self._keep = self._do

    monkeypatch.setattr(slave.CoSimPlant, "_open", open_then_fail_from_half_a_second)
    result = api.run(api.load_scenario("controller1", SHORT), tmp_path / "run")
    assert result.status == "failed"
    assert result.metrics["message"].startswith(f"Planar2R.fmu: fmi2DoStep: t=0.5 s: returned "
                                                f"{label}")
    assert_rows_kept(result, reference, 101)


@pytest.mark.parametrize("loop", LOOPS)
def test_non_finite_output_mid_run_ends_the_run_diverged_with_the_data_kept(
        loop, monkeypatch, reference, tmp_path):
    bound = slave.CoSimPlant._bind
    _choose_loop(loop, monkeypatch)

    def bind_then_read_nan_from_half_a_second(self, *ports):
        bound(self, *ports)
        real_do, real_get, reached = self._do, self._get, [0.0]

        def do(comp, t, h, flag):
            reached[0] = t + h
            return real_do(comp, t, h, flag)

        def get(comp, vr, nvr, value):
            status = real_get(comp, vr, nvr, value)
            if reached[0] >= 0.5 - 1e-12:
                value[4] = np.nan           # x1
            return status

        self._do, self._get = DO_STEP(do), GET_REAL(get)
        self._keep = (self._do, self._get)

    monkeypatch.setattr(slave.CoSimPlant, "_bind", bind_then_read_nan_from_half_a_second)
    result = api.run(api.load_scenario("controller1", SHORT), tmp_path / "run")
    assert result.status == "diverged"
    assert result.metrics["message"] == "non-finite plant output"
    assert result.metrics["diverged_at_s"] == pytest.approx(0.5)
    df = result.timeseries()
    assert len(df) == 101 and np.isnan(df["x1"].iloc[-1])
    np.testing.assert_array_equal(df[RECORD].to_numpy()[:100], reference[RECORD].to_numpy()[:100])
