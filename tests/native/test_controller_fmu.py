"""The controller FMU, built on robocosim's C laws (controller/native/c) and the robot's
tables, replays robocosim's own runs to the bit: at each recorded step it is given y_k, and
its command, diagnostics, estimates and reference equal the record's; doStep advances its
estimates to the next row's. For the six paper scenarios, a derived arm with an orientation
task (FMI 3.0) and a redundant one with the posture term; plus what its model folder holds.
"""

from __future__ import annotations

import shutil

import numpy as np
import pyarrow.parquet as pq
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from cosim import scenario as scenarios
from cosim.master import layout, loop
from cosim.master.native_loop import NativeLoop
from cosim.ssp.export import controller_spec
from controller.laws.base import sizes_of
from fmus.controller import build_controller, write_model_folder
from fmus.controller import table
from tests.native import derived

PAPER = ("controller1", "controller2", "transpose_jacobian", "estimated_inertia",
         "velocity_controller1", "velocity_controller2")


class Controller:
    """One instance of a controller FMU, driven by value references."""

    def __init__(self, path, folder, start_time: float):
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.outputs = [v.name for v in md.modelVariables if v.causality == "output"]
        self.inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        self.parameters = [v.name for v in md.modelVariables if v.causality == "parameter"]
        self.fmi3 = md.fmiVersion.startswith("3")
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(guid=md.guid, unzipDirectory=extract(str(path), str(folder)),
                       modelIdentifier=md.coSimulation.modelIdentifier, instanceName="c")
        self.fmu.instantiate()
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=start_time)
        else:
            self.fmu.setupExperiment(startTime=start_time)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def set(self, names, values) -> None:
        vrs = [self.vr[n] for n in names]
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(vrs, [float(v) for v in values])

    def get(self, names) -> np.ndarray:
        vrs = [self.vr[n] for n in names]
        return np.array((self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)(vrs))

    def get_int(self, names) -> list[int]:
        vrs = [self.vr[n] for n in names]
        return list((self.fmu.getInt32 if self.fmi3 else self.fmu.getInteger)(vrs))

    def step(self, t: float, h: float) -> None:
        self.fmu.doStep(t, h) if self.fmi3 else self.fmu.doStep(t, h)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


def recorded_run(sc, folder, monkeypatch) -> np.ndarray:
    """The record of ``sc`` run by the compiled loop (rows x columns)."""
    with monkeypatch.context() as patch:
        patch.setattr(loop, "_Loop", NativeLoop)
        result = loop.run(sc, folder, progress=False)
    data = pq.read_table(result.folder / "timeseries")
    return np.column_stack([data[c].to_numpy().astype(float) for c in data.column_names])


def assert_bits(got, expected, what: str) -> None:
    got, expected = np.asarray(got, float), np.asarray(expected, float)
    same = got.view(np.uint64) == expected.view(np.uint64)
    assert same.all(), f"{what}: {got[~same][:3]} in the FMU, {expected[~same][:3]} recorded"


def replay(sc, fmi_version: str, tmp_path, monkeypatch) -> int:
    """Replay the recorded run of ``sc`` through its controller FMU; the rows replayed."""
    rows = recorded_run(sc, tmp_path / "run", monkeypatch)
    path = build_controller(controller_spec(sc), tmp_path / "fmu", fmi_version)
    ctrl = Controller(path, tmp_path / "x", sc.start_time)
    sz = sizes_of(sc.model)
    c = layout.layout(sz, sc.theta0.size)
    y_names = table.measurement_names(sz)
    assert ctrl.inputs == y_names
    command = table.command_names(sz.n, sc.law.command)
    diag = ([f"dx{i}" for i in range(1, sz.m + 1)] + [f"dxd{i}" for i in range(1, sz.m + 1)]
            + [f"s{i}" for i in range(1, sz.n + 1)] + ["det_J_hat"])
    estimates = [o for o in ctrl.outputs if o.startswith("ahat_")]
    reference = table.reference_names(sz)
    replayed = 0
    for k, row in enumerate(rows):
        ctrl.set(y_names, row[c.y:c.r])
        where = f"{sc.name}, row {k}"
        assert_bits(ctrl.get(reference), row[c.r:c.u], f"{where}: r")
        assert_bits(ctrl.get(estimates), row[c.theta:c.diag], f"{where}: theta")
        status = ctrl.get_int(["status", "projected"])
        if row[c.status] in (0, 1, 2):
            assert status[0] == row[c.status], where
        if row[c.status] != 0:      # a verdict: nothing applied, the run ends here
            break
        assert status[1] == row[c.status - 1], where
        assert_bits(ctrl.get(command), row[c.u:c.theta], f"{where}: u")
        assert_bits(ctrl.get(diag), row[c.diag:c.status - 1], f"{where}: diag")
        if k + 1 < len(rows):
            ctrl.step(row[1], sc.step)
        replayed += 1
    ctrl.close()
    return replayed


@pytest.mark.parametrize("name", PAPER)
def test_the_controller_fmu_replays_the_paper_run_to_the_bit(name, tmp_path, monkeypatch):
    sc = scenarios.load(name, {"duration": 2.0, "error_window": [1.0, 2.0]})
    assert replay(sc, "2.0", tmp_path, monkeypatch) == (17 if name == "controller2" else 401)


def test_an_orientation_task_replays_to_the_bit_in_fmi3(tmp_path, tmp_path_factory,
                                                         monkeypatch):
    sc = derived.scenario(tmp_path_factory, "ur5", "controller1", 0.5)
    assert sc.model.orientation and sc.trajectory.orientation is not None
    assert replay(sc, "3.0", tmp_path, monkeypatch) > 50


def test_a_redundant_arm_with_the_posture_term_replays_to_the_bit(tmp_path, tmp_path_factory,
                                                                  monkeypatch):
    sc = derived.scenario(tmp_path_factory, "panda", "velocity_controller1", 0.5)
    assert sc.params.null_space.posture == 1 and sc.model.n == 7
    assert replay(sc, "2.0", tmp_path, monkeypatch) > 50
    rows = table.null_space(sc.params.null_space)
    assert [r["name"] for r in rows][:3] == ["null_space.kind", "null_space.gain",
                                             "null_space.posture[1]"]


def test_the_baseline_on_a_redundant_arm_replays_with_its_null_space_damping(
        tmp_path, tmp_path_factory, monkeypatch):
    """The Panda scenario of the posture test with the baseline's law in place of its own
    (the gains scenario init's design gives: K = kappa (J M^-1 J^T)^-1, K_null = kappa M at
    the start)."""
    import dataclasses

    from controller import laws

    base = derived.scenario(tmp_path_factory, "panda", "velocity_controller1", 0.5)
    model, law = base.model, laws.get("transpose_jacobian")
    a_d, a_k = model.true_parameters()
    M, J, kappa = model.inertia(base.q0, a_d), model.jacobian(base.q0, a_k), 98.0
    params = law.make_params(model, K=kappa * np.linalg.inv(J @ np.linalg.solve(M, J.T)),
                             K_null=kappa * M, alpha=5.0, beta=0.5, Gamma_d=0.1,
                             Gamma_k=0.1, null_space={"kind": "posture", "gain": 1.0,
                                                      "posture": base.q0.tolist()})
    theta0 = np.concatenate([np.zeros(model.n_ad), base.theta0])
    sc = dataclasses.replace(base, law=law, params=params, theta0=theta0)
    n = sc.model.n
    assert replay(sc, "3.0", tmp_path, monkeypatch) > 50
    rows = [r for r in table.gains(sc.law, sc.params) if r["name"].startswith("K_null[")]
    assert len(rows) == n * n and rows[1]["c_field"] == "gains.K_null[1]"
    # a K_null that is neither 0 nor positive definite is refused when initialisation ends
    path = tmp_path / "fmu" / next(p.name for p in (tmp_path / "fmu").glob("*.fmu"))
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path), str(tmp_path / "x3")),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="c")
    messages = []
    fmu.instantiate(loggingOn=True, logMessage=lambda *a: messages.append(a[-1].decode()))
    fmu.enterInitializationMode(startTime=sc.start_time)
    fmu.setFloat64([vr["K_null[1,1]"]], [-5.0])
    with pytest.raises(Exception, match="fmi3ExitInitializationMode"):
        fmu.exitInitializationMode()
    assert any("K_null: expected a positive definite matrix" in m for m in messages), messages
    fmu.freeInstance()


def test_a_square_task_s_controller_fmu_has_no_null_space_damping(tmp_path):
    spec = controller_spec(scenarios.load("transpose_jacobian"))
    config = (write_model_folder(spec, tmp_path / "a") / "config.h").read_text()
    assert "LAW_CHECKS_K_NULL" not in config
    assert not any(r["name"].startswith("K_null") for r in table.gains(spec.law, spec.params))


def test_the_model_folder_holds_the_c_laws_and_the_robot_s_tables(tmp_path):
    from controller.native import build

    spec = controller_spec(scenarios.load("transpose_jacobian"))
    a, b = write_model_folder(spec, tmp_path / "a"), write_model_folder(spec, tmp_path / "b")
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir())
    assert all((a / n).read_bytes() == (b / n).read_bytes() for n in names)
    for law_file in ("laws.h", "laws.c", "reference.c", "redundancy.c", "projection.c",
                     "linalg.c", "kinematics.c", "dynamics.c"):
        assert (a / law_file).read_bytes() == (build.SOURCE_DIR / law_file).read_bytes()
    assert not {"cycle.c", "block.c", "plant.c"} & set(names)    # the master's, the plant's
    config = (a / "config.h").read_text()
    assert "#define LAW_CODE RC_TRANSPOSE_JACOBIAN" in config
    assert "#define LAW_K_SIZE RC_M" in config
    assert "const rc_robot ROBOT = {" in (a / "robot_data.c").read_text()


def test_a_law_without_c_kernels_is_a_build_error(tmp_path):
    import dataclasses

    from robocosim.errors import BuildError

    spec = controller_spec(scenarios.load("controller1"))
    mine = dataclasses.replace(spec.law, name="my_law")
    with pytest.raises(BuildError, match="law 'my_law': no C implementation"):
        write_model_folder(dataclasses.replace(spec, law=mine), tmp_path)
    broken = spec.params._replace(K=np.eye(3))
    with pytest.raises(BuildError, match=r"Controller1.K: expected shape \(2, 2\)"):
        write_model_folder(dataclasses.replace(spec, params=broken), tmp_path / "b")
    shutil.rmtree(tmp_path, ignore_errors=True)
