"""The controller FMU: valid for fmpy, its declared direct feedthrough, the step contract,
refused parameters and steps, the generated model folder."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from tests.validation import validate_fmu

from controller import laws
from cosim import scenario as scenarios
from cosim.api import PAPER_SCENARIOS
from robocosim.errors import BuildError
from fmus.controller import write_model_folder
from fmus.controller.table import measurement_names
from tests.fmus.controller_harness import Controller, spec_of

#: The paper's initial state: q0 (pi/12, pi/3) at rest and the tool tip it gives.
Y0 = np.r_[np.pi / 12, np.pi / 3, 0.0, 0.0, 2.0353792651, 3.9949710561, 0.0, 0.0]
#: The arm moving through q0 (qd = (0.4, -0.3) rad/s, xd = J(q0) qd): with qd != 0 and
#: qr_d != qd, every argument of Y_d(q, qd, qr_d, qr_dd) changes the command.
MOVING = np.r_[np.pi / 12, np.pi / 3, 0.4, -0.3, 2.0353792651, 3.9949710561, -0.5547885335,
               0.7830934228]


def law_step(sc, theta, y, t):
    p_d = sc.model.n_ad if sc.law.adapts_dynamics else 0
    return laws.step(sc.params, laws.Estimates(theta[:p_d], theta[p_d:]), y,
                     sc.trajectory.sample(t)[0], sc.step)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_fmpy_validates_the_controller_of_every_law(name, version, controller_builds):
    built = controller_builds.get(name, version)
    assert validate_fmu(str(built.path)) == []
    assert built.description.coSimulation.modelIdentifier == "controller"
    assert built.description.modelExchange is None


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_command_declares_it_depends_on_every_input(version, controller_builds):
    built = controller_builds.get("controller1", version)
    inputs = {v.name for v in built.description.modelVariables if v.causality == "input"}
    assert inputs == set(measurement_names(2))
    deps = {u.variable.name: {d.name for d in u.dependencies}
            for u in built.description.outputs}
    assert deps["tau1"] == deps["tau2"] == deps["s1"] == deps["status"] == inputs
    assert deps["dx1"] == {"x1"} and deps["dxd2"] == {"xd2"} and deps["det_J_hat"] == {
        "q1", "q2"}
    for name in ("ahat_d1", "ahat_k3", "x_d1", "xdd_d2"):
        assert deps[name] == set(), name


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_plants_outputs_depend_on_its_state_and_no_input(version, bundled_fmus):
    md = read_model_description(str(bundled_fmus[version]))
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    deps = {u.variable.name: {d.name for d in u.dependencies} for u in md.outputs}
    assert set(deps) == {"q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"}
    assert all(not d & inputs for d in deps.values())
    assert deps["x1"] == {"q1", "q2"} and deps["xd2"] == {"q1", "q2", "qd1", "qd2"}


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_command_read_after_the_inputs_is_u_k_and_doStep_advances_the_estimates(
        version, controller_builds):
    built = controller_builds.get("controller1", version)
    sc = built.scenario
    ctrl = Controller(built).initialize()
    want = law_step(sc, sc.theta0, MOVING, 0.0)
    assert np.all(want.diagnostics.s != 0.0)  # s = qd - qr_d: qr_d differs from qd
    np.testing.assert_array_equal(ctrl.estimates(), sc.theta0)
    ctrl.set_y(MOVING)
    np.testing.assert_array_equal(ctrl.command(), want.command)
    moved = MOVING + np.r_[0.01, -0.02, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0]
    ctrl.set_y(moved)  # no step in between: the command follows the inputs at once
    np.testing.assert_array_equal(ctrl.command(), law_step(sc, sc.theta0, moved, 0.0).command)
    ctrl.set_y(MOVING)
    np.testing.assert_array_equal(ctrl.estimates(), sc.theta0)  # not advanced by reading
    ctrl.step(0.0, sc.step)
    np.testing.assert_array_equal(ctrl.estimates(), want.state.pack())
    ctrl.free()


def test_a_step_of_two_periods_runs_two_law_steps_with_the_inputs_held(controller_builds):
    built = controller_builds.get("estimated_inertia", "2.0")
    sc = built.scenario
    ctrl = Controller(built, start_time=1.0).initialize()
    ctrl.set_y(MOVING)
    ctrl.step(1.0, 2 * sc.step)
    first = law_step(sc, sc.theta0, MOVING, 1.0)
    assert np.all(first.diagnostics.s != 0.0)  # s = qd - qr_d: qr_d differs from qd
    second = law_step(sc, first.state.pack(), MOVING, 1.0 + sc.step)
    np.testing.assert_array_equal(ctrl.estimates(), second.state.pack())
    np.testing.assert_array_equal(ctrl.command(), law_step(
        sc, second.state.pack(), MOVING, 1.0 + 2 * sc.step).command)
    ctrl.free()


def test_a_step_that_is_not_a_whole_number_of_periods_is_refused(controller_builds):
    ctrl = Controller(controller_builds.get("controller1", "2.0")).initialize()
    ctrl.set_y(Y0)
    with pytest.raises(FMICallException):
        ctrl.step(0.0, 0.0075)
    assert ("communication step size 0.0075 s is not an integer multiple of the solver step "
            "0.005 s") in ctrl.messages
    ctrl.step(0.0, 0.005)  # still usable
    ctrl.free()


def test_a_near_singular_J_hat_gives_status_2_and_doStep_refuses(controller_builds):
    built = controller_builds.get("controller2", "2.0")
    # ahat_k = [1, 1, 0] at q2 = 0: the two columns of J_hat are parallel
    ctrl = Controller(built, reals={"initial.ahat_k[1]": 1.0, "initial.ahat_k[2]": 1.0,
                                    "initial.ahat_k[3]": 0.0}).initialize()
    ctrl.set_y(np.r_[0.3, 0.0, 0.0, 0.0, 2.0, 0.5, 0.0, 0.0])
    assert ctrl.status() == 2 and np.all(np.isnan(ctrl.command()))
    with pytest.raises(FMICallException):
        ctrl.step(0.0, 0.005)
    assert "the law cannot act: J_hat is near-singular (status 2) at t = 0 s" in ctrl.messages
    ctrl.free()


@pytest.mark.parametrize("values, message", [
    ({"K[1,2]": 1.0}, "K: expected a symmetric matrix, got K[1,2] = 1 and K[2,1] = 0"),
    ({"K[1,1]": -30.0}, "K: expected a positive definite matrix, smallest eigenvalue -30"),
    ({"Gamma_k[2,3]": 400.0, "Gamma_k[3,2]": 400.0},
     "Gamma_k: expected a positive semidefinite matrix, smallest eigenvalue -100"),
    ({"projection.lower[2]": 7.0, "projection.upper[2]": 6.0},
     "projection: expected lower <= upper, got projection.lower[2] = 7 > "
     "projection.upper[2] = 6"),
])
def test_gains_the_law_cannot_take_are_refused_when_initialisation_ends(
        values, message, controller_builds):
    ctrl = Controller(controller_builds.get("controller1", "2.0"), reals=values)
    with pytest.raises(FMICallException):
        ctrl.initialize()
    assert message in ctrl.messages
    ctrl.free()


def test_a_gain_out_of_its_range_is_refused_when_set(controller_builds):
    ctrl = Controller(controller_builds.get("controller1", "3.0"))
    with pytest.raises(FMICallException):
        ctrl.set_reals({"beta": 1.5})
    with pytest.raises(FMICallException):
        ctrl.set_reals({"alpha": 0.0})
    assert "beta = 1.5: expected a value <= 1" in ctrl.messages
    assert "alpha = 0: expected a value > 0" in ctrl.messages
    ctrl.free()


def test_the_model_folder_is_generated_the_same_each_time(tmp_path):
    spec = spec_of(scenarios.load("transpose_jacobian"))
    a, b = write_model_folder(spec, tmp_path / "a"), write_model_folder(spec, tmp_path / "b")
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir())
    assert all((a / n).read_bytes() == (b / n).read_bytes() for n in names)
    for generated in ("config.h", "robot_data.h", "robot_data.c", "variables.toml",
                      "readme.md"):
        assert "Generated by robocosim" in (a / generated).read_text().splitlines()[0]
    assert "#define LAW_CODE RC_TRANSPOSE_JACOBIAN" in (a / "config.h").read_text()


def test_a_robot_without_a_c_library_is_a_build_error(tmp_path):
    """Every robot from a description has its tables for the C kernels; a model written by
    hand (tests/controller/robots/oracles) has none."""
    from tests.controller.robots.oracles import planar2r as hand

    spec = spec_of(scenarios.load("controller1"))
    by_hand = dataclasses.replace(spec, model=hand.MODEL)
    with pytest.raises(BuildError, match=r"robot 'planar2r': no derived tables \(RobotData\), "
                                         r"so no C kernels of its kinematics and dynamics"):
        write_model_folder(by_hand, tmp_path)
