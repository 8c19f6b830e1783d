"""The compiled loop (cosim.master.native_loop.NativeLoop in place of loop._Loop) gives the run
folder of the per-step numba path, to the bit: the six paper scenarios on the bundled plant
(FMI 2.0 and 3.0), a vendor's FMI 3.0 plant with other units (scales and offsets), a derived
redundant arm, a divergence, an FMU error and a crash of the FMU's binary ending the run at
the same row with the same message; and a process running it never imports numba."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from cosim import api
from cosim.master import loop
from cosim.master.native_loop import NativeLoop, unsupported
from fmus.build import build_fmu
from fmus.bundled import bundled_model_dir
from fmus.generate import KERNEL_FILES
from tests.native import derived
from tests.native.conftest import ROOT

MODELS = ROOT / "tests" / "cosim" / "models"
PAPER = ("controller1", "controller2", "transpose_jacobian", "estimated_inertia",
         "velocity_controller1", "velocity_controller2")


@pytest.fixture(scope="module")
def test_fmus(tmp_path_factory) -> dict[str, Path]:
    """The test models this module runs, built once (FMI 2.0, VendorArm 3.0) as
    tests/cosim/conftest.py builds them: beside the bundled plant's generated model folder,
    with the arm's tables and kernels."""
    from tests.cosim.conftest import _arm_indices

    sources, out = tmp_path_factory.mktemp("models"), tmp_path_factory.mktemp("fmus")
    bundled = bundled_model_dir("Planar2R")
    shutil.copytree(bundled, sources / "Planar2R")
    built = {}
    for name, version in (("ErrorAt1s", "2.0"), ("CrashAt05s", "2.0"), ("VendorArm", "3.0")):
        folder = sources / name
        shutil.copytree(MODELS / name, folder)
        if not (folder / "variables.toml").exists():
            shutil.copy(bundled / "variables.toml", folder)
        for part in ("robot_data.c", "robot_data.h", *KERNEL_FILES):
            shutil.copy(bundled / part, folder)
        if name == "VendorArm":
            (folder / "arm_indices.h").write_text(_arm_indices(bundled))
        built[name] = build_fmu(folder, out, version)
    return built


def run_both(scenario, tmp_path: Path, monkeypatch) -> tuple[loop.RunResult, loop.RunResult]:
    """(the run with the compiled loop, the run with the numba per-step loop)."""
    reference = loop.run(scenario, tmp_path / "numba", progress=False)
    with monkeypatch.context() as patch:
        patch.setattr(loop, "_Loop", NativeLoop)
        compiled = loop.run(scenario, tmp_path / "native", progress=False)
    return compiled, reference


def _json(path: Path, drop: tuple[str, ...]) -> dict:
    data = json.loads(path.read_text())
    return {k: v for k, v in data.items() if k not in drop}


def assert_same_run_folder(a: Path, b: Path) -> None:
    """The same time series (schema, units and every bit), metrics (but the wall time),
    manifest (but its creation time), scenario and FMU log."""
    ta, tb = pq.read_table(a / "timeseries"), pq.read_table(b / "timeseries")
    assert ta.schema.equals(tb.schema, check_metadata=True)
    assert ta.num_rows == tb.num_rows
    for name in ta.column_names:
        x, y = ta[name].to_numpy(), tb[name].to_numpy()
        same = (x.view(np.uint64) == y.view(np.uint64)) if x.dtype.kind == "f" else x == y
        assert same.all(), f"column {name} differs at rows {np.flatnonzero(~same)[:5]}"
    assert _json(a / "metrics.json", ("wall_s",)) == _json(b / "metrics.json", ("wall_s",))
    assert _json(a / "manifest.json", ("created_utc",)) == \
        _json(b / "manifest.json", ("created_utc",))
    for name in ("scenario.toml", "fmu.log"):
        assert (a / name).read_text() == (b / name).read_text(), name


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenario_gives_the_numba_path_s_run_folder(name, tmp_path, monkeypatch):
    compiled, reference = run_both(api.load_scenario(name), tmp_path, monkeypatch)
    assert_same_run_folder(compiled.folder, reference.folder)
    expected = ("diverged", 18) if name == "controller2" else ("ok", 2001)
    assert (compiled.status, compiled.metrics["rows"]) == expected


def test_fmi3_bundled_plant_gives_the_same_run_folder(tmp_path, monkeypatch):
    sc = api.load_scenario("controller1", {"plant.fmi_version": "3.0", "duration": 2.0,
                                           "error_window": [1.0, 2.0]})
    compiled, reference = run_both(sc, tmp_path, monkeypatch)
    assert_same_run_folder(compiled.folder, reference.folder)
    assert json.loads((compiled.folder / "manifest.json").read_text())["fmu"][
        "fmi_version"] == "3.0"


@pytest.mark.parametrize("name, extra", [
    ("controller1", {}),
    ("velocity_controller1", {"plant.parameters": {"drive.kv": 200.0}}),
])
def test_vendor_plant_with_other_units_gives_the_same_run_folder(name, extra, test_fmus,
                                                                 tmp_path, monkeypatch):
    sc = api.load_scenario(name, {"plant.fmu": str(test_fmus["VendorArm"]),
                                  "plant.ports": str(MODELS / "VendorArm" / "ports.toml"),
                                  "plant.isolate": False, "duration": 2.0,
                                  "error_window": [1.0, 2.0], **extra})
    compiled, reference = run_both(sc, tmp_path, monkeypatch)
    assert_same_run_folder(compiled.folder, reference.folder)
    assert compiled.status == "ok"


def test_a_command_limit_ends_both_at_the_same_row(tmp_path, monkeypatch):
    sc = api.load_scenario("controller1", {"limits.max_abs_command": 60.0})
    compiled, reference = run_both(sc, tmp_path, monkeypatch)
    assert_same_run_folder(compiled.folder, reference.folder)
    assert compiled.status == "diverged" and 1 < compiled.metrics["rows"] < 2001
    assert compiled.metrics["message"] == "a command beyond limits.max_abs_command"


def test_an_fmu_error_ends_both_at_the_same_row_with_the_same_message(test_fmus, tmp_path,
                                                                      monkeypatch):
    sc = api.load_scenario("controller1", {"duration": 2.0, "error_window": [1.0, 2.0],
                                           "plant.fmu": str(test_fmus["ErrorAt1s"]),
                                           "plant.isolate": False})
    compiled, reference = run_both(sc, tmp_path, monkeypatch)
    assert_same_run_folder(compiled.folder, reference.folder)
    assert compiled.status == "failed" and compiled.metrics["rows"] == 201
    assert compiled.metrics["message"].startswith(
        "ErrorAt1s.fmu: fmi2DoStep: t=1 s: returned ERROR; the FMU logged: [ERROR] ")
    assert "injected fault: the drive reports an overcurrent" in compiled.metrics["message"]


def test_a_derived_redundant_arm_gives_the_same_run_folder(tmp_path, tmp_path_factory,
                                                           monkeypatch):
    for law in ("controller1", "velocity_controller2"):
        sc = derived.scenario(tmp_path_factory, "panda", law, 1.0)
        compiled, reference = run_both(sc, tmp_path / law, monkeypatch)
        assert_same_run_folder(compiled.folder, reference.folder)
        assert compiled.metrics["rows"] > 100


CRASH = """
import sys
from cosim import api
from cosim.master import loop
if sys.argv[1] == "native":
    from cosim.master.native_loop import NativeLoop
    loop._Loop = NativeLoop
sc = api.load_scenario("controller1", {"duration": 1.0, "error_window": [0.5, 1.0],
                                       "plant.fmu": sys.argv[2], "plant.isolate": False})
loop.run(sc, sys.argv[3], progress=False)
"""


def test_a_crash_of_the_fmu_leaves_what_the_numba_path_leaves(test_fmus, tmp_path):
    """In-process, the FMU's SIGSEGV ends the process; the watcher records the run as
    incomplete with the rows flushed before it, the same way for both loops."""
    folders = {}
    for mode in ("native", "numba"):
        folders[mode] = tmp_path / mode
        done = subprocess.run([sys.executable, "-c", CRASH, mode, str(test_fmus["CrashAt05s"]),
                               str(folders[mode])], capture_output=True, text=True,
                              timeout=300, cwd=ROOT)
        assert done.returncode == -11, done.stderr
        assert "died of SIGSEGV" in done.stderr
    metrics = [_json(folders[m] / "metrics.json", ()) for m in ("native", "numba")]
    for m, mode in zip(metrics, ("native", "numba")):
        m["message"] = re.sub(r"\(pid \d+\)", "(pid)", m["message"]).replace(
            str(folders[mode]), "FOLDER")
    assert metrics[0] == metrics[1] and metrics[0]["status"] == "incomplete"
    assert _json(folders["native"] / "manifest.json", ("created_utc",)) == \
        _json(folders["numba"] / "manifest.json", ("created_utc",))


NO_NUMBA = """
import sys
from pathlib import Path
import numpy as np
from cosim import fmu, scenario
from cosim.master import layout
from cosim.master.metrics import MetricsAccumulator
from cosim.master.native_loop import NativeLoop
from cosim.master.recorder import Recorder
from cosim.plant import setup as plant_setup
from controller.laws.base import sizes_of

sc = scenario.load("controller1")
setup = plant_setup.prepare(sc)
plant = fmu.open_plant(setup.info, setup.inputs, setup.outputs, setup.parameters,
                       start_time=sc.start_time, interface=setup.interface)
plant.read()
cols = {f"c{i}": "1" for i in range(layout.layout(sizes_of(sc.model), sc.theta0.size).width)}
recorder = Recorder(Path(sys.argv[1]), cols, 8192)
acc = MetricsAccumulator(layout.layout(sizes_of(sc.model), sc.theta0.size),
                         sc.data["error_window"], True)
native = NativeLoop(sc, setup, plant, recorder, acc)
while native.block(sc.steps, lambda rows: None):
    pass
plant.close()
np.save(sys.argv[2], native.theta)
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("numba", "llvmlite"))
assert not loaded, loaded
print("ok", native.k)
"""


def test_the_compiled_loop_runs_without_numba(tmp_path, monkeypatch):
    done = subprocess.run([sys.executable, "-c", NO_NUMBA, str(tmp_path / "ts"),
                           str(tmp_path / "theta.npy")], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert done.returncode == 0 and done.stdout.split() == ["ok", "2001"], done.stderr
    reference = loop.run(api.load_scenario("controller1"), tmp_path / "numba", progress=False)
    final = np.load(tmp_path / "theta.npy")
    expected = reference.metrics["final_ahat_d"] + reference.metrics["final_ahat_k"]
    assert final.tolist() == expected


def test_plants_the_compiled_loop_cannot_run_are_named(test_fmus):
    from cosim.fmu.isolated import IsolatedPlant
    from cosim.fmu.model_exchange import MEPlant

    sc = api.load_scenario("controller1")
    for kind in (IsolatedPlant, MEPlant):
        plant = kind.__new__(kind)
        assert unsupported(sc, plant).startswith(f"the plant is a {kind.__name__}")
    with pytest.raises(ValueError, match="the compiled loop cannot run this"):
        NativeLoop(sc, None, IsolatedPlant.__new__(IsolatedPlant), None, None)


def test_the_numba_kernels_asked_for_keep_the_per_step_loop(monkeypatch):
    from cosim.fmu.slave import CoSimPlant

    from cosim import fmu
    from fmus.bundled import ensure_bundled

    sc = api.load_scenario("controller1")
    plant = CoSimPlant(fmu.read_info(ensure_bundled("2.0")), ["tau1", "tau2"], ["q1", "q2"])
    try:
        assert unsupported(sc, plant) is None
        monkeypatch.setenv("ROBOCOSIM_KERNELS", "numba")
        assert unsupported(sc, plant) == "ROBOCOSIM_KERNELS asks for the numba kernels"
        monkeypatch.delenv("ROBOCOSIM_KERNELS")
        plant._do = lambda *args: 0                 # a call wrapped in Python
        assert unsupported(sc, plant) == ("the plant's _do is a Python callable, not C "
                                          "functions the block can call")
    finally:
        plant.close()


@pytest.mark.parametrize("fmi3", [False, True], ids=["fmi2", "fmi3"])
def test_a_failed_call_is_named_as_the_plant_names_it(fmi3):
    """Each call the block reports becomes the FmuError the plant's own method raises: its
    function, the plant's time (after its last step) for get and set, the step's time for
    doStep, and the lines the FMU logged during that call only."""
    from types import SimpleNamespace

    from controller.native.cycle import BlockResult
    from cosim.fmu.instance import PlantInstance
    from cosim.fmu.logger import MessageLog

    log, cursor = MessageLog(), np.zeros(1, dtype=np.int64)
    log.follow(cursor)
    for call, text in ((30, "before"), (31, "during the set"), (32, "during the step")):
        cursor[0] = call
        log.add(3, b"logError", text.encode())
    log.follow(None)
    plant = SimpleNamespace(fmi3=fmi3, prefix="fmi3" if fmi3 else "fmi2", time=0.05,
                            info=SimpleNamespace(name="P.fmu"), log=log, _mark=0,
                            _fatal=False, _error=False)
    plant.fail = lambda *a, **k: PlantInstance.fail(plant, *a, **k)
    native = NativeLoop.__new__(NativeLoop)
    native.plant = plant
    v = "3" if fmi3 else "2"
    for failed, call, function, t, logged in (
            (1, 30, f"fmi{v}GetReal" if not fmi3 else "fmi3GetFloat64", "0.05", "before"),
            (2, 31, f"fmi{v}SetReal" if not fmi3 else "fmi3SetFloat64", "0.05",
             "during the set"),
            (3, 32, f"fmi{v}DoStep", "0.075", "during the step")):
        error = native._failure(BlockResult(1, 1, 0, failed, 3, 0, call), 0.075)
        assert str(error) == (f"P.fmu: {function}: t={t} s: returned ERROR; the FMU logged: "
                              + " | ".join(f"[ERROR] logError: {x}" for x in
                                           ("before", "during the set", "during the step")
                                           [call - 30:]))
        assert logged in str(error)
    if fmi3:
        error = native._failure(BlockResult(1, 1, 0, 4, 0, 0, 32), 0.075)
        assert str(error) == "P.fmu: fmi3DoStep: t=0.075 s: asked to terminate the simulation"


def test_a_paced_run_on_the_compiled_loop_gives_the_same_rows(tmp_path, monkeypatch):
    """PacedBlocks steps the plant row by row with the loop's step_fn: NativeLoop's is the
    cycle in C; every column but the measured timing ones is the numba path's."""
    sc = api.load_scenario("controller1", {"duration": 0.5, "error_window": [0.0, 0.5],
                                           "realtime.factor": 20.0})
    compiled, reference = run_both(sc, tmp_path, monkeypatch)
    ta, tb = (pq.read_table(r.folder / "timeseries") for r in (compiled, reference))
    assert ta.column_names == tb.column_names and "lateness" in ta.column_names
    for name in ta.column_names:
        if name not in ("lateness", "compute"):
            x, y = ta[name].to_numpy(), tb[name].to_numpy()
            assert np.array_equal(x.view(np.uint64) if x.dtype.kind == "f" else x,
                                  y.view(np.uint64) if y.dtype.kind == "f" else y), name
    assert compiled.metrics["rows"] == reference.metrics["rows"] == 101
