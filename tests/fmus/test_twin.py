"""The Python twin has the FMU's parameters, defaults and checks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from controller import robots
from fmus.twin import OUTPUTS, Planar2RTwin
from tests.fmus.harness import OUTPUTS as FMU_OUTPUTS
from tests.fmus.harness import Plant

BAD_VALUES = [("m1", 0.0), ("m2", -0.1), ("tool_mass", -1.0), ("solver_step", -1e-3),
              ("damping1", -0.1), ("servo_kv", -5.0), ("servo_ki", -1.0), ("input_mode", 2),
              ("input_mode", -1), ("q1_start", math.nan), ("tool_length", math.inf)]
# lengths may take any sign (an offset the other way); an inertia entry any value that
# keeps its tensor positive definite
GOOD_VALUES = [("damping1", 0.0), ("servo_kv", 0.0), ("input_mode", 1), ("l1", -2.0),
               ("tool_com", 0.0), ("q2_start", -3.0), ("solver_step", 1e-4), ("I1", 0.5)]


def test_twin_defaults_are_the_fmu_start_values_and_the_robot_model_defaults(fmu):
    twin = Planar2RTwin()
    starts = {v.name: (int(v.start) if v.type in ("Integer", "Int32") else float(v.start))
              for v in fmu.description.modelVariables if v.causality == "parameter"}
    assert twin.parameters == starts
    for name, value in robots.get("planar2r").physical_defaults.items():
        assert twin.parameters[name] == value, name


def test_twin_outputs_start_at_the_fmu_outputs(fmu):
    assert OUTPUTS == FMU_OUTPUTS
    np.testing.assert_array_equal(Planar2RTwin().outputs(), Plant(fmu).initialize().outputs())


@pytest.mark.parametrize("name, value", BAD_VALUES)
def test_twin_refuses_what_the_fmu_refuses(built_fmus, name, value):
    with pytest.raises(ValueError, match=f"^{name} = "):
        Planar2RTwin({name: value})
    plant = Plant(built_fmus["3.0"])
    setter = plant.set_integers if name == "input_mode" else plant.set_reals
    with pytest.raises(FMICallException):
        setter({name: value})
    assert f"{name} = " in plant.messages


@pytest.mark.parametrize("name, value", GOOD_VALUES)
def test_twin_accepts_what_the_fmu_accepts(built_fmus, name, value):
    Planar2RTwin({name: value})
    plant = Plant(built_fmus["3.0"])
    (plant.set_integers if name == "input_mode" else plant.set_reals)({name: value})
    assert plant.log == []


def test_twin_rejects_an_unknown_parameter():
    with pytest.raises(KeyError, match="'mass1' is not a parameter"):
        Planar2RTwin({"mass1": 1.0})


def test_twin_refuses_non_finite_inputs():
    with pytest.raises(ValueError, match="tau2 = nan: expected a finite value"):
        Planar2RTwin().set_inputs(tau=[0.0, math.nan])
    with pytest.raises(ValueError, match="expected 2 values"):
        Planar2RTwin().set_inputs(qd_cmd=[1.0, 2.0, 3.0])


def test_twin_refuses_the_steps_the_fmu_refuses():
    twin = Planar2RTwin()
    with pytest.raises(ValueError, match="not a positive integer multiple"):
        twin.do_step(0.0, 0.0025)
    twin.do_step(0.0, 0.005)
    with pytest.raises(ValueError, match="expected 0.005 s"):
        twin.do_step(0.0, 0.005)
    assert twin.time == 5 * 0.001


def test_twin_time_is_start_plus_steps_times_solver_step():
    twin = Planar2RTwin(start_time=2.0)
    for k in range(1000):
        twin.do_step(2.0 + k * 0.005, 0.005)
    assert twin.time == 2.0 + 5000 * 0.001


def test_twin_refuses_an_inertia_that_is_not_positive_definite():
    """Each entry is a valid number; link 1's tensor with izz = I1 < 0 is not (the FMU
    refuses it when initialisation ends, tests/fmus/test_fmu_errors.py)."""
    with pytest.raises(ValueError, match="link link1: the inertia tensor .* not positive "
                                         "definite"):
        Planar2RTwin({"I1": -0.1})
