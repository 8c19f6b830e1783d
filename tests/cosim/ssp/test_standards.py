"""The exported system as strict readers take it: the SSD and both parameter sets validate
against the SSP 1.0 schemas fmpy ships, every unit a parameter set uses is defined in that
file, and the controller's inputs start at the plant's initial outputs."""

from __future__ import annotations

import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.simulation import instantiate_fmu
from lxml import etree

from cosim import api
from cosim.ssp.export import controller_spec, initial_outputs
from cosim.ssp.model import SSC, SSV, Component, Parameter, Unit
from cosim.ssp.write import ssv_xml
from fmus.controller import table
from robocosim.errors import BuildError

SCHEMA = Path(fmpy.__file__).parent / "ssp" / "schema"
Y = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")


def schema(name: str) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMA / name)))


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_ssd_and_ssv_validate_against_the_ssp_1_0_schemas(version, exported):
    ssd, ssv = (schema("SystemStructureDescription.xsd"),
                schema("SystemStructureParameterValues.xsd"))
    with zipfile.ZipFile(exported("controller1", version).system) as archive:
        for name, xsd in (("SystemStructure.ssd", ssd), ("resources/controller.ssv", ssv),
                          ("resources/plant.ssv", ssv)):
            document = etree.fromstring(archive.read(name))
            assert xsd.validate(document), (name, xsd.error_log)


def test_every_unit_of_a_parameter_set_is_defined_in_it(exported):
    with zipfile.ZipFile(exported().system) as archive:
        for name in ("resources/controller.ssv", "resources/plant.ssv"):
            root = etree.fromstring(archive.read(name))
            used = {e.get("unit") for e in root.iter(f"{{{SSV}}}Real") if e.get("unit")}
            units = root.find(f"{{{SSV}}}Units")
            defined = {u.get("name"): u.find(f"{{{SSC}}}BaseUnit").attrib
                       for u in units.iter(f"{{{SSC}}}Unit")}
            assert used and set(defined) == used, name
    assert dict(defined["rad/s"]) == {"s": "-1", "rad": "1"}


def test_a_parameter_set_with_an_undefined_unit_is_refused():
    component = Component("c", "resources/c.fmu", (), (Parameter("k", "Real", 2.0,
                                                                 unit="furlong"),))
    with pytest.raises(ValueError, match=r"no definition of the units \['furlong'\]"):
        ssv_xml(component, {"m": Unit("m", {"m": 1})})
    assert b"Units" not in ssv_xml(Component("c", "c.fmu", (), (Parameter("n", "Integer", 1),)))


def plant_outputs_at_start(fmu: Path) -> list[float]:
    md = read_model_description(str(fmu))
    instance = instantiate_fmu(extract(str(fmu)), md, "CoSimulation")
    if md.fmiVersion == "2.0":
        instance.setupExperiment(startTime=0.0)
        instance.enterInitializationMode()
    else:
        instance.enterInitializationMode(startTime=0.0)
    instance.exitInitializationMode()
    refs = {v.name: v.valueReference for v in md.modelVariables}
    get = instance.getReal if md.fmiVersion == "2.0" else instance.getFloat64
    values = get([refs[n] for n in Y])
    instance.terminate()
    instance.freeInstance()
    return values


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_controllers_inputs_start_at_the_plants_initial_outputs(version, exported):
    e = exported("controller1", version)
    starts = {v.name: float(v.start) for v in
              read_model_description(str(e.controller)).modelVariables
              if v.causality == "input"}
    assert [starts[n] for n in Y] == plant_outputs_at_start(e.plant)     # to the bit
    assert starts["q2"] == pytest.approx(np.pi / 3) and starts["x1"] > 1.0


def test_another_start_state_moves_the_start_values(tmp_path):
    sc = api.load_scenario("controller1", {"initial.q": [0.3, 1.0], "initial.qd": [0.1, -0.2],
                                           "plant.parameters.l1": 2.2})
    e = api.export(sc, tmp_path)
    starts = {v.name: float(v.start) for v in
              read_model_description(str(e.controller)).modelVariables
              if v.causality == "input"}
    assert [starts[n] for n in Y] == plant_outputs_at_start(e.plant)
    assert starts["qd2"] == -0.2 and starts["xd1"] != 0.0


def test_reference_inputs_start_at_the_reference_at_t0():
    sc = api.load_scenario("controller1")
    spec = controller_spec(sc, reference_inputs=True)
    r0 = sc.trajectory.sample(sc.start_time)[0]
    assert [spec.input_starts[n] for n in table.reference_names(2)] == list(r0)
    assert spec.input_starts["x1"] == initial_outputs(sc, sc.model.true_parameters({})[1])["x1"]


@pytest.mark.parametrize("starts, message", [
    ({"q9": 1.0}, r"start values for \['q9'\]: the controller has no such inputs"),
    ({"tau1": 1.0}, r"start values for \['tau1'\]: the controller has no such inputs"),
    ({"q1": float("nan")}, r"q1 = nan: expected a finite number"),
    ({"x1": float("inf")}, r"x1 = inf: expected a finite number"),
    ({"q1": True}, r"q1 = True: expected a finite number"),
    ({"q1": "0.3"}, r"q1 = '0.3': expected a finite number"),
])
def test_bad_input_start_values_are_refused(starts, message):
    with pytest.raises(BuildError, match=message):
        table.inputs(2, False, starts)
