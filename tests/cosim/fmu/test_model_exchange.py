"""Model Exchange plants: fmpy's CVode behind the same plant interface as Co-Simulation."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cosim import api, fmu
from cosim.fmu.model_exchange import MEPlant
from robocosim.errors import FmuError, ScenarioError

SERIES = ["q1", "q2", "x1", "x2"]
OUTPUTS = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]
SHORT = {"duration": 2.0, "error_window": [1.0, 2.0]}


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_model_exchange_run_of_the_bundled_fmu_tracks_its_co_simulation_run(version, tmp_path):
    runs = {}
    for interface in ("CoSimulation", "ModelExchange"):
        sc = api.load_scenario("controller1", {**SHORT, "plant.fmi_version": version,
                                               "plant.interface": interface})
        runs[interface] = api.run(sc, tmp_path / interface)
    cs, me = runs["CoSimulation"], runs["ModelExchange"]
    assert cs.status == me.status == "ok"
    manifest = json.loads((me.folder / "manifest.json").read_text())
    assert manifest["fmu"]["interface"] == "ModelExchange"
    # two different integrators (CVode at rtol 1e-10, RK4 at 1 ms) of one model: the same
    # trajectory to within a micrometre (and a microradian) over 2 s of closed loop
    gap = np.abs(me.timeseries()[SERIES].to_numpy() - cs.timeseries()[SERIES].to_numpy())
    assert 0 < gap.max() < 1e-6
    assert me.metrics["max_err_m"] == pytest.approx(cs.metrics["max_err_m"], abs=1e-6)


def test_model_exchange_only_fmu_runs_through_model_exchange_by_itself(test_fmus, tmp_path):
    sc = api.load_scenario("transpose_jacobian", {**SHORT,
                                                  "plant.fmu": str(test_fmus["Planar2RME"])})
    result = api.run(sc, tmp_path / "me")
    bundled = api.run(api.load_scenario("transpose_jacobian", SHORT), tmp_path / "cs")
    assert result.status == "ok"
    manifest = json.loads((result.folder / "manifest.json").read_text())
    assert manifest["fmu"]["interface"] == "ModelExchange"
    assert result.metrics["rms_err_m"] == pytest.approx(bundled.metrics["rms_err_m"], rel=1e-5)


def test_asking_co_simulation_of_a_model_exchange_only_fmu_names_the_key(test_fmus):
    sc = api.load_scenario("controller1", {**SHORT, "plant.fmu": str(test_fmus["Planar2RME"]),
                                           "plant.interface": "CoSimulation"})
    with pytest.raises(ScenarioError, match=r"plant.interface: Planar2RME.fmu: has no "
                                            r"CoSimulation interface \(it has ModelExchange\)"):
        api.run(sc, "never-written")


def test_unknown_interface_is_refused_by_the_scenario_check():
    with pytest.raises(ScenarioError, match=r"plant.interface: unknown 'ME'; expected one of "
                                            r'"auto", "CoSimulation", "ModelExchange"'):
        api.load_scenario("controller1", {"plant.interface": "ME"})


def test_model_exchange_plant_refuses_a_step_from_another_time(bundled_fmus):
    info = fmu.read_info(bundled_fmus["2.0"])
    with MEPlant(info, ["tau1", "tau2"], OUTPUTS) as plant:
        plant.step(0.0, 0.005)
        with pytest.raises(FmuError, match=r"unexpected communication point 0.02 s: expected "
                                           r"0.005 s"):
            plant.step(0.02, 0.005)


def test_model_exchange_failure_inside_the_solver_is_raised_naming_the_function(bundled_fmus):
    info = fmu.read_info(bundled_fmus["2.0"])
    with MEPlant(info, ["tau1", "tau2"], OUTPUTS) as plant:
        plant.u[:] = 1e300           # the state overflows; the FMU refuses non-finite states
        plant.write()
        with pytest.raises(FmuError, match=r"Planar2R.fmu: (fmi2SetContinuousStates|CVode)"):
            for k in range(20):
                plant.step(k * 0.005, 0.005)


@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
def test_restart_from_the_same_binary_repeats_the_run_exactly(interface, bundled_fmus):
    info = fmu.read_info(bundled_fmus["3.0"])
    plant = fmu.open_plant(info, ["tau1", "tau2"], OUTPUTS, interface=interface)
    runs = []
    try:
        for _ in range(2):
            plant.read()
            rows = [plant.y.copy()]
            for k in range(50):
                plant.u[:] = (np.sin(0.1 * k), -0.5)
                plant.write()
                plant.step(k * 0.005, 0.005)
                plant.read()
                rows.append(plant.y.copy())
            runs.append(np.array(rows))
            plant.restart(0.0)
    finally:
        plant.close()
    assert np.ptp(runs[0][:, 0]) > 1e-4          # the arm moved
    np.testing.assert_array_equal(runs[0], runs[1])
