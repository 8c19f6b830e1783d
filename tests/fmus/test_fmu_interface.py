"""The bundled plant FMU's interface: the generated plant's table (docs/plant.md's interface
with the description's physical parameters), valid XML, XML and binary agree."""

from __future__ import annotations

import ctypes
import math
import re

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from tests.validation import validate_fmu

from fmus.build import fmi_headers
from tests.fmus.harness import Plant

# The plant FMU's interface (docs/plant.md), with the physical parameters of
# controller/robots/descriptions/planar2r.toml (the tool angle pi/6 is structure, not a
# parameter): name -> (causality, unit, start).
PLANT_TABLE = {
    "tau1": ("input", "N.m", 0.0), "tau2": ("input", "N.m", 0.0),
    "qd1_cmd": ("input", "rad/s", 0.0), "qd2_cmd": ("input", "rad/s", 0.0),
    "q1": ("output", "rad", None), "q2": ("output", "rad", None),
    "qd1": ("output", "rad/s", None), "qd2": ("output", "rad/s", None),
    "x1": ("output", "m", None), "x2": ("output", "m", None),
    "xd1": ("output", "m/s", None), "xd2": ("output", "m/s", None),
    "l1": ("parameter", "m", 2.0), "l2": ("parameter", "m", 2.0),
    "tool_length": ("parameter", "m", 1.6),
    "m1": ("parameter", "kg", 1.0), "m2": ("parameter", "kg", 0.75),
    "lc1": ("parameter", "m", 1.0), "lc2": ("parameter", "m", 1.0),
    "I1": ("parameter", "kg.m2", 1.0 * 2.0**2 / 12),
    "I2": ("parameter", "kg.m2", 0.75 * 2.0**2 / 12),
    "link1_ixx": ("parameter", "kg.m2", 0.001), "link1_iyy": ("parameter", "kg.m2", 1 / 3),
    "link2_ixx": ("parameter", "kg.m2", 0.001), "link2_iyy": ("parameter", "kg.m2", 0.25),
    "tool_mass": ("parameter", "kg", 1.2), "tool_com": ("parameter", "m", 0.8),
    "tool_inertia": ("parameter", "kg.m2", 1.2 * 1.6**2 / 12),
    "tool_ixx": ("parameter", "kg.m2", 0.001),
    "tool_iyy": ("parameter", "kg.m2", 1.2 * 1.6**2 / 12),
    "damping1": ("parameter", "N.m.s/rad", 0.0), "damping2": ("parameter", "N.m.s/rad", 0.0),
    "q1_start": ("parameter", "rad", math.pi / 12), "q2_start": ("parameter", "rad", math.pi / 3),
    "qd1_start": ("parameter", "rad/s", 0.0), "qd2_start": ("parameter", "rad/s", 0.0),
    "input_mode": ("parameter", None, 0),
    "servo_kv": ("parameter", "1/s", 200.0), "servo_ki": ("parameter", "1/s2", 0.0),
    "solver_step": ("parameter", "s", 0.001),
}
# Model Exchange needs every continuous state and derivative as a variable.
ME_LOCALS = {"der(qd1)", "der(qd2)", "servo_integral1", "servo_integral2",
             "der(servo_integral1)", "der(servo_integral2)"}


def test_validate_fmu_finds_no_problem(fmu):
    assert validate_fmu(str(fmu.path)) == []


def test_variables_are_exactly_plant_md_table(fmu):
    variables = {v.name: v for v in fmu.description.modelVariables}
    interface = {n: v for n, v in variables.items()
                 if v.causality in ("input", "output", "parameter")}
    assert sorted(interface) == sorted(PLANT_TABLE)
    for name, (causality, unit, start) in PLANT_TABLE.items():
        v = interface[name]
        assert (name, v.causality, v.unit) == (name, causality, unit)
        if start is None:
            assert v.start is None, name
        else:
            assert float(v.start) == start, name
    assert variables["input_mode"].type == ("Integer" if fmu.version == "2.0" else "Int32")
    others = {n: v.causality for n, v in variables.items() if n not in interface}
    expected = {n: "local" for n in ME_LOCALS}
    if fmu.version == "3.0":
        expected["time"] = "independent"
    assert others == expected


def test_every_unit_used_is_declared(fmu):
    declared = {u.name for u in fmu.description.unitDefinitions}
    used = {v.unit for v in fmu.description.modelVariables if v.unit}
    assert used <= declared and "N.m.s/rad" in declared


def test_start_values_read_back_through_the_xml_value_references(fmu):
    """If the binary's value references differed from the XML's, these would not match."""
    plant = Plant(fmu).initialize()
    for v in fmu.description.modelVariables:
        if v.start is None or v.causality == "independent":
            continue
        if v.type in ("Integer", "Int32"):
            getter = plant.slave.getInteger if fmu.version == "2.0" else plant.slave.getInt32
            assert getter([v.valueReference]) == [int(v.start)], v.name
        else:
            assert plant.get_reals([v.name])[0] == float(v.start), v.name
    q = plant.get_reals(["q1", "q2", "qd1", "qd2"])
    assert list(q) == [math.pi / 12, math.pi / 3, 0.0, 0.0]


def test_model_exchange_states_are_the_joint_state_and_the_servo_integral(fmu):
    states = [d.variable.derivative.name for d in fmu.description.derivatives]
    assert states == ["q1", "q2", "qd1", "qd2", "servo_integral1", "servo_integral2"]


def test_every_function_of_the_fmi_header_is_exported(fmu):
    header = "fmi2Functions.h" if fmu.version == "2.0" else "fmi3Functions.h"
    names = re.findall(r"^\s*FMI[23]_Export\s+\w+TYPE\s+(\w+);",
                       (fmi_headers() / header).read_text(), flags=re.M)
    folder = "linux64" if fmu.version == "2.0" else "x86_64-linux"
    library = ctypes.CDLL(str(fmu.unzipdir / "binaries" / folder / "Planar2R.so"))
    missing = [n for n in names if not hasattr(library, n)]
    assert len(names) > 40 and missing == []


def test_a_wrong_guid_is_refused_with_a_message_naming_it_a_guid(built_fmus):
    fmu = built_fmus["2.0"]
    plant = Plant(fmu)
    slave = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}",
                      unzipDirectory=str(fmu.unzipdir), modelIdentifier="Planar2R")
    with pytest.raises(Exception, match="instantiate"):
        slave.instantiate(callbacks=plant._callbacks)
    assert (f"fmi2Instantiate: GUID {{00000000-0000-0000-0000-000000000000}} does not match "
            f"the FMU's {fmu.description.guid}") in plant.messages
    assert "instantiation token" not in plant.messages        # FMI 2.0 says GUID
    plant.free()


def test_a_wrong_instantiation_token_is_refused_with_a_message_naming_it(built_fmus):
    fmu = built_fmus["3.0"]
    log = []
    slave = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}",
                      unzipDirectory=str(fmu.unzipdir), modelIdentifier="Planar2R")
    with pytest.raises(Exception, match="instantiate"):
        slave.instantiate(logMessage=lambda env, status, category, message:
                          log.append(message.decode()))
    assert any(m.startswith("fmi3InstantiateCoSimulation: instantiation token {00000000-")
               and m.endswith(f"does not match the FMU's {fmu.description.guid}") for m in log)


def test_unsupported_function_returns_an_error_with_a_message(built_fmus):
    plant = Plant(built_fmus["3.0"]).initialize()
    with pytest.raises(FMICallException):
        plant.slave.getFMUState()
    assert "fmi3GetFMUState: not supported" in plant.messages


def test_outputs_in_initialization_mode_follow_the_start_parameters(fmu):
    plant = Plant(fmu)
    if fmu.version == "2.0":
        plant.slave.setupExperiment(startTime=0.0)
        plant.slave.enterInitializationMode()
    else:
        plant.slave.enterInitializationMode(startTime=0.0)
    plant.set_reals({"q1_start": 0.0, "q2_start": 0.0, "tool_length": 2.0})
    x1, x2 = plant.get_reals(["x1", "x2"])
    # arm stretched along x, the tool turned by pi/6 from it
    assert (x1, x2) == pytest.approx((2.0 + 2.0 + 2.0 * math.sqrt(3) / 2, 1.0), abs=1e-15)
    plant.slave.exitInitializationMode()
    assert plant.get_reals(["q1"])[0] == 0.0
