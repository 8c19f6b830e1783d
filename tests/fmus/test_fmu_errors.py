"""Refused values and calls: an error status and a logged message, never a crash."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from tests.fmus.harness import Plant

H = 0.005


def refused(plant: Plant, call, *args) -> str:
    """Run ``call``, expect an FMI error status, return what was logged."""
    with pytest.raises(FMICallException, match="status 3"):
        call(*args)
    return plant.messages


def assert_still_usable(plant: Plant) -> None:
    plant.initialize()
    plant.set_reals({"tau1": 1.0})
    plant.step(0.0, H)
    assert np.all(np.isfinite(plant.outputs()))


def test_non_positive_mass_is_refused(fmu):
    plant = Plant(fmu)
    log = refused(plant, plant.set_reals, {"m1": -1.0})
    assert "m1 = -1: expected a value > 0" in log
    assert_still_usable(plant)
    assert plant.get_reals(["m1"])[0] == 1.0  # the refused value was not stored


def test_non_positive_solver_step_is_refused(fmu):
    plant = Plant(fmu)
    log = refused(plant, plant.set_reals, {"solver_step": 0.0})
    assert "solver_step = 0: expected a value > 0" in log
    assert_still_usable(plant)


def test_inertia_that_is_not_positive_definite_is_refused_when_initialisation_ends(fmu):
    """Each value is fine alone; together link 1's tensor (ixx 0.001, iyy 1/3, izz = I1)
    is not positive definite with I1 < 0: exitInitializationMode says so and stays usable."""
    plant = Plant(fmu, reals={"I1": -0.1})
    assert plant.log == []
    if fmu.version == "2.0":
        plant.slave.setupExperiment(startTime=0.0)
        plant.slave.enterInitializationMode()
    else:
        plant.slave.enterInitializationMode(startTime=0.0)
    log = refused(plant, plant.slave.exitInitializationMode)
    assert "link link1: the inertia tensor" in log and "-0.1" in log
    assert "not positive definite" in log
    plant.set_reals({"I1": 1.0 / 3.0})
    plant.slave.exitInitializationMode()
    plant.step(0.0, H)
    assert np.all(np.isfinite(plant.outputs()))


def test_negative_damping_or_servo_gain_is_refused(fmu):
    plant = Plant(fmu)
    assert "damping2 = -0.5: expected a value >= 0" in refused(
        plant, plant.set_reals, {"damping2": -0.5})
    assert "servo_kv = -1: expected a value >= 0" in refused(
        plant, plant.set_reals, {"servo_kv": -1.0})


def test_input_mode_other_than_0_or_1_is_refused(fmu):
    plant = Plant(fmu)
    assert "input_mode = 2: expected a value <= 1" in refused(
        plant, plant.set_integers, {"input_mode": 2})


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_non_finite_input_is_refused(fmu, value):
    plant = Plant(fmu).initialize()
    log = refused(plant, plant.set_reals, {"tau1": value})
    assert f"tau1 = {'nan' if math.isnan(value) else 'inf'}: expected a finite value" in log
    plant.step(0.0, H)
    assert np.all(np.isfinite(plant.outputs()))


def test_step_size_not_a_multiple_of_solver_step_is_refused(fmu):
    plant = Plant(fmu).initialize()
    log = refused(plant, plant.step, 0.0, 0.0025)
    assert ("communication step size 0.0025 s is not an integer multiple of the solver "
            "step 0.001 s") in log
    plant.step(0.0, H)  # a good step still works


def test_unexpected_communication_point_is_refused(fmu):
    plant = Plant(fmu).initialize()
    plant.step(0.0, H)
    log = refused(plant, plant.step, 0.0, H)
    assert "unexpected communication point 0 s: expected 0.005 s" in log
    plant.step(H, H)


def test_communication_points_follow_start_time_plus_n_steps(fmu):
    plant = Plant(fmu, start_time=100.0).initialize()
    for k in range(1000):
        plant.step(100.0 + k * H, H)  # the importer's t0 + k h matches start + n dt
    assert len(plant.log) == 0


def test_setting_a_parameter_after_initialization_is_refused(fmu):
    plant = Plant(fmu).initialize()
    log = refused(plant, plant.set_reals, {"m2": 2.0})
    assert "(m2): not allowed in StepMode, only in Instantiated, InitializationMode" in log


def test_setting_an_output_is_refused(fmu):
    plant = Plant(fmu).initialize()
    assert "q1 is an output and cannot be set" in refused(plant, plant.set_reals, {"q1": 0.0})


def test_do_step_before_initialization_is_refused(fmu):
    plant = Plant(fmu)
    assert "not allowed in Instantiated, only in StepMode" in refused(plant, plant.step, 0.0, H)


def test_diverging_state_ends_do_step_with_an_error(fmu):
    plant = Plant(fmu, reals={"tau1": 1e300}).initialize()
    log = refused(plant, plant.step, 0.0, H)
    assert "the state is no longer finite at t = 0.001 s (diverged)" in log


@pytest.mark.parametrize("t", [math.nan, math.inf])
def test_a_communication_point_that_is_not_finite_is_refused(fmu, t):
    plant = Plant(fmu).initialize()
    log = refused(plant, plant.step, t, H)
    assert "unexpected communication point" in log
    plant.step(0.0, H)


def test_an_empty_instance_name_is_refused_at_instantiation(fmu):
    log = []
    with pytest.raises(Exception, match="[Ff]ailed to instantiate|instantiate"):
        Plant(fmu, instance_name="", log=log)
    assert any("the instance name is empty" in m for _, m in log)
