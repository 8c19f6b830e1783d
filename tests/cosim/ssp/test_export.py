"""``robocosim export``: the two FMUs and the SSP system, their start values, determinism."""

from __future__ import annotations

import zipfile

import pytest
from fmpy import read_model_description
from tests.validation import validate_fmu

from cosim import api
from cosim.cli import main
from cosim.ssp.read import open_ssp


def starts(fmu) -> dict:
    return {v.name: v.start for v in read_model_description(str(fmu)).modelVariables}


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_export_writes_two_valid_fmus_and_the_system(version, exported):
    e = exported("controller1", version)
    assert [p.name for p in (e.controller, e.plant, e.system)] == [
        "controller.fmu", "plant.fmu", "system.ssp"]
    for fmu in (e.controller, e.plant):
        assert validate_fmu(str(fmu)) == []
        assert read_model_description(str(fmu)).fmiVersion == version
    with zipfile.ZipFile(e.system) as archive:
        assert sorted(archive.namelist()) == [
            "SystemStructure.ssd", "resources/controller.fmu", "resources/controller.ssv",
            "resources/plant.fmu", "resources/plant.ssv"]
        assert archive.read("resources/controller.fmu") == e.controller.read_bytes()


def test_the_ssd_wires_the_paper_loop_with_units_and_the_default_experiment(exported):
    with open_ssp(exported().system) as archive:
        system = archive.system
    assert [c.name for c in system.components] == ["plant", "controller"]
    ctrl, plant = system.component("controller"), system.component("plant")
    assert (ctrl.connector("q1").kind, ctrl.connector("q1").unit) == ("input", "rad")
    assert (ctrl.connector("tau2").kind, ctrl.connector("tau2").unit) == ("output", "N.m")
    assert ctrl.connector("status").type == "Integer"
    assert plant.connector("xd1").unit == "m/s"
    links = {c.label() for c in system.connections}
    assert {f"plant.{s}{i} -> controller.{s}{i}" for s in ("q", "qd", "x", "xd")
            for i in (1, 2)} | {"controller.tau1 -> plant.tau1",
                                "controller.tau2 -> plant.tau2"} == links
    assert not any(c.transformed for c in system.connections)
    assert (system.start_time, system.stop_time, system.step_size) == (0.0, 10.0, 0.005)
    assert (system.scenario, system.law, system.error_window) == ("controller1",
                                                                  "controller1", (6.0, 10.0))
    assert system.units["N.m"].exponents == {"kg": 1, "m": 2, "s": -2}


def test_parameter_sets_and_the_fmus_start_values_are_the_scenarios(tmp_path):
    sc = api.load_scenario("controller1", {"law.K": 50.0, "initial.q": [0.3, 1.0],
                                           "plant.parameters.tool_mass": 1.5,
                                           "initial.ahat_k": [3.0, 4.0, 1.0]})
    e = api.export(sc, tmp_path)
    with open_ssp(e.system) as archive:
        ctrl = {p.name: p for p in archive.system.component("controller").parameters}
        plant = {p.name: p for p in archive.system.component("plant").parameters}
    assert (float(ctrl["K[1,1]"].value), float(ctrl["K[1,2]"].value)) == (50.0, 0.0)
    assert ctrl["K[1,1]"].unit == "N.m.s/rad" and ctrl["projection.enabled"].type == "Integer"
    assert float(ctrl["initial.ahat_k[1]"].value) == 3.0
    assert float(ctrl["trajectory.radius"].value) == 0.3
    assert float(plant["tool_mass"].value) == 1.5 and float(plant["q1_start"].value) == 0.3
    c, p = starts(e.controller), starts(e.plant)
    assert float(c["K[1,1]"]) == 50.0 and float(c["initial.ahat_k[2]"]) == 4.0
    assert float(p["tool_mass"]) == 1.5 and float(p["q2_start"]) == 1.0


def test_a_velocity_law_drives_the_plants_servo(exported):
    e = exported("velocity_controller2")
    assert int(starts(e.plant)["input_mode"]) == 1
    with open_ssp(e.system) as archive:
        links = {c.label() for c in archive.system.connections}
    assert "controller.qd1_cmd -> plant.qd1_cmd" in links
    assert not any("tau" in link for link in links)


def test_the_same_scenario_gives_the_same_bytes(exported, tmp_path):
    again = api.export(api.load_scenario("controller1"), tmp_path)
    first = exported("controller1")
    for a, b in ((first.controller, again.controller), (first.plant, again.plant),
                 (first.system, again.system)):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_cli_export_prints_the_three_files(tmp_path, capsys):
    assert main(["export", "transpose_jacobian", "--out", str(tmp_path), "--fmi", "3.0"]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(tmp_path / n) for n in ("controller.fmu", "plant.fmu", "system.ssp")]
    assert read_model_description(printed[0]).fmiVersion == "3.0"


def test_cli_export_of_a_bad_scenario_is_one_error_line(tmp_path, capsys):
    assert main(["export", "controller1", "--out", str(tmp_path), "--set", "law.K=-1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "law.K" in err and err.count("\n") == 1
    assert not (tmp_path / "system.ssp").exists()
