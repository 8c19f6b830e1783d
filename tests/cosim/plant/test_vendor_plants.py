"""A vendor's plant FMU (other names, degrees and millimetres, FMI 3.0) through its port map."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cosim import api, fmu
from cosim.cli import main
from cosim.plant import portmap
from robocosim.errors import PortMapError
from tests.cosim.conftest import VENDOR_PORTS

METRICS = ("max_err_m", "rms_err_m", "final_err_m", "min_abs_det_Jhat")
SERIES = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]


def vendor(test_fmus, **extra):
    return {"plant.fmu": str(test_fmus["VendorArm"]), "plant.ports": str(VENDOR_PORTS), **extra}


@pytest.mark.parametrize("name, extra", [
    ("controller1", {}),
    ("velocity_controller1", {"plant.parameters": {"drive.kv": 200.0}}),
])
def test_paper_scenario_on_renamed_degree_fmu_gives_the_bundled_metrics(name, extra, test_fmus,
                                                                       tmp_path):
    bundled = api.run(api.load_scenario(name), tmp_path / "bundled")
    other = api.run(api.load_scenario(name, vendor(test_fmus, **extra)), tmp_path / "vendor")
    assert bundled.status == other.status == "ok"
    assert other.metrics["rows"] == bundled.metrics["rows"] == 2001
    for key in METRICS + (("peak_abs_tau_Nm", "rms_tau_Nm") if name == "controller1" else
                          ("rms_qd_cmd_rad_s",)):
        assert other.metrics[key] == pytest.approx(bundled.metrics[key], rel=1e-9), key
    np.testing.assert_allclose(other.timeseries()[SERIES].to_numpy(),
                               bundled.timeseries()[SERIES].to_numpy(), rtol=0, atol=1e-9)
    manifest = json.loads((other.folder / "manifest.json").read_text())
    assert manifest["fmu"]["fmi_version"] == "3.0"
    assert manifest["fmu"]["port_map"] == str(VENDOR_PORTS)
    assert manifest["true_parameters"] is None      # its parameters have other names


def test_run_takes_the_plant_and_its_port_map_from_the_command_line(test_fmus, tmp_path,
                                                                    capsys):
    code = main(["run", "controller1", "--plant", str(test_fmus["VendorArm"]), "--ports",
                 str(VENDOR_PORTS), "--set", "duration=1.0", "--set", "error_window=[0.5, 1.0]",
                 "--out", str(tmp_path / "run"), "--quiet"])
    assert code == 0
    manifest = json.loads((tmp_path / "run" / "manifest.json").read_text())
    assert manifest["fmu"]["name"] == "VendorArm.fmu"
    assert manifest["fmu"]["parameters"]["axis[2].angle0"] == pytest.approx(-30.0)


def test_plant_flag_and_set_plant_fmu_together_are_refused(test_fmus, tmp_path, capsys):
    code = main(["run", "controller1", "--plant", str(test_fmus["VendorArm"]), "--set",
                 "plant.fmu=other.fmu", "--out", str(tmp_path / "run")])
    assert code == 2
    assert "--plant and --set plant.fmu" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_vendor_fmu_without_its_port_map_is_refused_naming_the_variable(test_fmus, tmp_path,
                                                                       capsys):
    code = main(["run", "controller1", "--plant", str(test_fmus["VendorArm"]),
                 "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert code == 2
    assert "maps 'tau1', but VendorArm.fmu has no such variable" in err
    assert "--ports" in err
    assert not (tmp_path / "run").exists()


def _vendor_map(**signal_q) -> portmap.PortMap:
    data = portmap.load(VENDOR_PORTS)
    raw = {"signals": {name: {"variables": list(p.variables), "scale": p.scale.tolist(),
                              "offset": p.offset.tolist(), **({"unit": p.unit} if p.unit else {})}
                       for name, p in data.signals.items()}}
    raw["signals"]["q"].update(signal_q)
    return portmap.parse(raw, "edited.toml")


def test_port_map_scale_must_match_the_unit_the_fmu_declares(test_fmus):
    info = fmu.read_info(test_fmus["VendorArm"])
    portmap.check_against(_vendor_map(), info, "torque")      # the map as shipped fits
    with pytest.raises(PortMapError, match=r"signals.q.scale: 1.0 for 'axis\[1\].angle', but "
                                           r"VendorArm.fmu defines 'deg' as "
                                           r"0.017453292519943295 rad; expected scale"):
        portmap.check_against(_vendor_map(scale=1.0), info, "torque")


def test_port_map_unit_must_be_the_one_the_fmu_declares(test_fmus):
    info = fmu.read_info(test_fmus["VendorArm"])
    with pytest.raises(PortMapError, match=r"expects 'axis\[1\].angle' in 'rad', but "
                                           r"VendorArm.fmu declares 'deg'"):
        portmap.check_against(_vendor_map(unit="rad"), info, "torque")


def test_port_map_signal_on_a_variable_of_another_dimension_is_refused(test_fmus):
    info = fmu.read_info(test_fmus["VendorArm"])
    edited = _vendor_map(variables=["tcp.x", "tcp.y"], unit="mm", scale=0.001)
    with pytest.raises(PortMapError, match=r"'tcp.x' is in 'mm', which VendorArm.fmu defines "
                                           r"as \{'m': 1\}; q needs rad"):
        portmap.check_against(edited, info, "torque")


def test_port_map_start_values_convert_si_to_the_vendor_units():
    ports = portmap.load(VENDOR_PORTS)
    start = ports.start_parameters([np.pi / 12, np.pi / 3], [0.1, -0.2])
    assert start["axis[1].angle0"] == pytest.approx(15.0)
    assert start["axis[2].angle0"] == pytest.approx(-30.0)     # 60 deg from the 90 deg datum
    assert start["axis[2].speed0"] == pytest.approx(np.rad2deg(-0.2))
