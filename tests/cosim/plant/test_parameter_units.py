"""plant.parameters values are SI, and are checked against the units the FMU declares, as
signals are: a value for a variable declared in other units is converted only when the port
map says how ([parameter_units.NAME], its scale checked against the FMU's factor), and is
refused otherwise, with the reason. An affine unit (an offset) reaches the FMU converted,
read back from the FMU itself, whether the FMU defines the unit or not. The port map's own
[parameters] and [modes] are the FMU's units, as its author wrote them for that FMU."""

from __future__ import annotations

import zipfile

import pytest

from cosim import api, fmu
from cosim.plant import setup
from robocosim.errors import PortMapError, ScenarioError
from tests.cosim.conftest import VENDOR_PORTS, _rewrite

SHORT = {"duration": 0.05, "error_window": [0.0, 0.05]}


def _setup(test_fmus, ports, **parameters):  # names with dots: **{...}
    return _setup_of(test_fmus["VendorArm"], ports, **parameters)


def _setup_of(plant, ports, **parameters):
    sc = api.load_scenario("controller1", {
        **SHORT, "plant.fmu": str(plant), "plant.ports": str(ports),
        "plant.parameters": parameters})
    return setup.prepare(sc)


def _map_with(tmp_path, extra: str):
    path = tmp_path / "ports.toml"
    path.write_text(VENDOR_PORTS.read_text() + "\n" + extra)
    return path


def test_an_si_value_for_a_millimetre_parameter_is_refused_with_the_reason(test_fmus):
    with pytest.raises(ScenarioError, match=(
            r'--set plant.parameters=\{"payload.length" = 1.6\}: plant.parameters.'
            r"payload.length: 1.6 "
            r"is SI \(m\), but VendorArm.fmu declares payload.length in 'mm' = 0.001 m; say in "
            r"the port map how to convert it \(\[parameter_units.\"payload.length\"\] scale = "
            r"0.001\), or give the FMU's own parameters in the port map's \[parameters\]")):
        _setup(test_fmus, VENDOR_PORTS, **{"payload.length": 1.6})


def test_the_port_maps_say_converts_it(test_fmus, tmp_path):
    ports = _map_with(tmp_path, '[parameter_units."payload.length"]\nunit = "mm"\n'
                                'scale = 0.001\n')
    done = _setup(test_fmus, ports, **{"payload.length": 1.6})
    assert done.parameters["payload.length"] == pytest.approx(1600.0, rel=1e-12)


def test_a_scale_other_than_the_fmus_factor_is_refused(test_fmus, tmp_path):
    ports = _map_with(tmp_path, '[parameter_units."payload.length"]\nscale = 0.01\n')
    with pytest.raises(PortMapError, match=r"parameter_units.payload.length.scale: 0.01 for "
                                           r"'payload.length', but VendorArm.fmu defines 'mm' "
                                           r"as 0.001; expected scale = 0.001"):
        _setup(test_fmus, ports, **{"payload.length": 1.6})


def test_parameters_in_si_units_pass_unchanged(test_fmus):
    done = _setup(test_fmus, VENDOR_PORTS, **{"payload.mass": 2.5, "drive.kv": 150.0})
    assert done.parameters["payload.mass"] == 2.5 and done.parameters["drive.kv"] == 150.0


def test_the_map_s_own_parameters_are_the_fmus_units(test_fmus, tmp_path):
    ports = _map_with(tmp_path, "")
    text = ports.read_text().replace('[modes.torque]', '[parameters]\n"payload.length" = '
                                                      '1600.0\n\n[modes.torque]')
    ports.write_text(text)
    assert _setup(test_fmus, ports).parameters["payload.length"] == 1600.0


def test_start_parameters_are_unit_checked_like_their_signal(test_fmus, tmp_path):
    text = VENDOR_PORTS.read_text().replace('qd = ["axis[1].speed0", "axis[2].speed0"]',
                                            'qd = ["payload.length", "axis[2].speed0"]')
    ports = tmp_path / "ports.toml"
    ports.write_text(text)
    with pytest.raises(PortMapError, match=r"start.qd expects 'payload.length' in 'deg/s', "
                                           r"but VendorArm.fmu declares 'mm'"):
        _setup(test_fmus, ports)
    ports.write_text(text.replace('unit = "deg/s"\nscale = 0.017453292519943295\n\n[signals.x]',
                                  'scale = 0.017453292519943295\n\n[signals.x]'))
    with pytest.raises(PortMapError, match=r"start.qd: 'payload.length' is in 'mm', which "
                                           r"VendorArm.fmu defines as \{'m': 1\}; qd needs "
                                           r"rad/s"):
        _setup(test_fmus, ports)


@pytest.mark.parametrize("value, expected", [
    (1.5, "'drive.mode' is Int32: expected an integer, got 1.5"),
    ("one", "expected a finite number or a boolean, got 'one'"),
    (True, "'drive.mode' is Int32: expected an integer, got True"),
])
def test_a_value_of_another_type_than_the_variable_is_refused(value, expected, test_fmus):
    with pytest.raises(ScenarioError, match=rf"plant.parameters.drive.mode: {expected}"):
        _setup(test_fmus, VENDOR_PORTS, **{"drive.mode": value})


#: A vendor's length counted from a flange 100 mm out: SI (m) = 0.001 * value + 0.1.
FLANGE = ('<Unit name="mm.flange">\n      <BaseUnit m="1" factor="0.001" offset="0.1" />\n'
          '    </Unit>')
FLANGE_SAY = ('[parameter_units."payload.length"]\nunit = "mm.flange"\nscale = 0.001\n'
              'offset = {offset}\n')


@pytest.fixture(scope="module")
def flange_fmus(test_fmus, tmp_path_factory):
    """VendorArm with payload.length declared in "mm.flange": ``defined`` (its
    modelDescription.xml defines the unit, offset included) and ``undefined`` (it does not)."""
    source, out = test_fmus["VendorArm"], tmp_path_factory.mktemp("flange-fmus")
    with zipfile.ZipFile(source) as archive:
        xml = archive.read("modelDescription.xml").decode()
    declared = xml.replace('start="1600.0" min="0.0" unit="mm"',
                           'start="1600.0" min="0.0" unit="mm.flange"')
    defined = declared.replace("  </UnitDefinitions>", f"    {FLANGE}\n  </UnitDefinitions>")
    assert xml != declared != defined
    fmus = {}
    for name, text in (("defined", defined), ("undefined", declared)):
        (out / name).mkdir()
        fmus[name] = _rewrite(source, out / name / "VendorArm.fmu",
                              {"modelDescription.xml": text.encode()})
    return fmus


def _received(done, name: str) -> float:
    """The value of ``name`` in the FMU once it is initialised with the run's parameters."""
    plant = fmu.open_plant(done.info, done.inputs, [name], done.parameters,
                           interface=done.interface)
    try:
        plant.read()
        return float(plant.y[0])
    finally:
        plant.close()


@pytest.mark.parametrize("kind", ["defined", "undefined"])
def test_a_parameter_unit_with_an_offset_reaches_the_fmu_converted_and_converts_back(
        kind, flange_fmus, tmp_path):
    ports = _map_with(tmp_path, FLANGE_SAY.format(offset=0.1))
    done = _setup_of(flange_fmus[kind], ports, **{"payload.length": 1.6})
    unit = done.info.units.get("mm.flange")
    assert (unit is None) == (kind == "undefined")
    assert done.parameters["payload.length"] == pytest.approx(1500.0, rel=1e-12)
    received = _received(done, "payload.length")
    assert received == pytest.approx(1500.0, rel=1e-12)
    # back to SI by the FMU's own definition, or by the map's when the FMU has none
    say = done.ports.parameter_units["payload.length"]
    scale, offset = (unit.factor, unit.offset) if unit else (say.scale, say.offset)
    assert scale * received + offset == pytest.approx(1.6, rel=1e-12)


def test_an_offset_other_than_the_fmus_is_refused(flange_fmus, tmp_path):
    ports = _map_with(tmp_path, FLANGE_SAY.format(offset=0.0))
    with pytest.raises(PortMapError, match=r"parameter_units.payload.length.offset: 0.0 for "
                                           r"'payload.length', but VendorArm.fmu defines "
                                           r"'mm.flange' with offset 0.1; expected "
                                           r"offset = 0.1"):
        _setup_of(flange_fmus["defined"], ports, **{"payload.length": 1.6})
