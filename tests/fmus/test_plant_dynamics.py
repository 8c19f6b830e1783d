"""The plant FMU's dynamics: against the Python twin, across FMI versions, energy, servo."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmus.twin import Planar2RTwin
from tests.fmus.harness import Plant, run

H = 0.005
DAMPING = {"damping1": 0.4, "damping2": 0.2}


def torque_profile(t: float) -> dict:
    """A torque that swings both joints through large angles over 10 s (N.m)."""
    return {"tau1": 6.0 * math.sin(1.7 * t) + 2.0 * math.cos(0.6 * t),
            "tau2": 3.0 * math.cos(2.3 * t) - 1.0 + 0.5 * math.sin(5.0 * t)}


def twin_run(twin: Planar2RTwin, inputs, n: int) -> np.ndarray:
    rows = [twin.outputs()]
    for k in range(n):
        u = inputs(k * H)
        twin.set_inputs(tau=[u["tau1"], u["tau2"]])
        twin.do_step(k * H, H)
        rows.append(twin.outputs())
    return np.array(rows)


def test_fmu_joint_angles_agree_with_twin_over_10_s(fmu):
    n = round(10.0 / H)
    plant = Plant(fmu, reals=DAMPING).initialize()
    y_fmu = run(plant, torque_profile, H, n)
    y_twin = twin_run(Planar2RTwin(DAMPING), torque_profile, n)
    assert np.ptp(y_fmu[:, 1]) > 1.0  # the profile really moves the arm
    assert np.max(np.abs(y_fmu[:, 0:2] - y_twin[:, 0:2])) < 1e-9
    assert np.max(np.abs(y_fmu - y_twin)) < 1e-8  # velocities and tool tip too


def test_fmi2_and_fmi3_builds_give_the_same_outputs(built_fmus):
    n = round(3.0 / H)
    runs = [run(Plant(built_fmus[v], reals=DAMPING).initialize(), torque_profile, H, n)
            for v in ("2.0", "3.0")]
    assert np.max(np.abs(runs[0] - runs[1])) <= 1e-12


def kinetic_energy(plant: Plant) -> float:
    """1/2 qd^T M(q) qd from the twin's M at the FMU's state."""
    q1, q2, qd1, qd2 = plant.outputs()[:4]
    twin = Planar2RTwin({"q1_start": q1, "q2_start": q2, "qd1_start": qd1, "qd2_start": qd2})
    return twin.kinetic_energy()


def test_zero_torque_and_damping_conserve_kinetic_energy(fmu):
    plant = Plant(fmu, reals={"qd1_start": 1.5, "qd2_start": -2.0}).initialize()
    e0 = kinetic_energy(plant)
    energies = []
    for k in range(round(10.0 / H)):
        plant.step(k * H, H)
        if k % 100 == 99:
            energies.append(kinetic_energy(plant))
    drift = np.max(np.abs(np.array(energies) - e0)) / e0
    assert e0 > 1.0 and drift < 1e-6


def test_damping_dissipates_kinetic_energy(fmu):
    plant = Plant(fmu, reals={"qd1_start": 1.5, "qd2_start": -2.0, **DAMPING}).initialize()
    e0 = kinetic_energy(plant)
    for k in range(200):
        plant.step(k * H, H)
    assert kinetic_energy(plant) < 0.9 * e0


def test_velocity_servo_tracks_a_constant_command_within_0_1_s(fmu):
    command = {"qd1_cmd": 0.8, "qd2_cmd": -0.5}
    plant = Plant(fmu, integers={"input_mode": 1},
                  reals={"tau1": 50.0, "tau2": -50.0}).initialize()  # torques are ignored
    y = run(plant, lambda t: command, H, round(0.1 / H))
    assert np.max(np.abs(y[-1, 2:4] - [0.8, -0.5])) < 1e-3
    assert np.max(np.abs(y[1, 2:4] - [0.8, -0.5])) > 0.1  # it is tracking, not jumping


def test_servo_integral_reduces_the_error_from_damping(fmu):
    command = {"qd1_cmd": 0.8, "qd2_cmd": -0.5}
    errors = {}
    for ki in (0.0, 2000.0):
        plant = Plant(fmu, integers={"input_mode": 1},
                      reals={"servo_kv": 100.0, "servo_ki": ki, "damping1": 5.0,
                             "damping2": 5.0}).initialize()
        y = run(plant, lambda t: command, H, round(1.0 / H))
        errors[ki] = np.max(np.abs(y[-1, 2:4] - [0.8, -0.5]))
    # the disturbance M(q)^-1 D qd varies as the arm moves, so the integral reduces the
    # error by a large factor without removing it
    assert errors[0.0] > 1e-2 and errors[2000.0] < 0.1 * errors[0.0]


def test_servo_mode_agrees_with_twin(fmu):
    parameters = {"servo_kv": 50.0, "servo_ki": 400.0, **DAMPING}
    plant = Plant(fmu, integers={"input_mode": 1}, reals=parameters).initialize()
    twin = Planar2RTwin({"input_mode": 1, **parameters})
    for k in range(400):
        command = [math.sin(2.0 * k * H), 0.5 * math.cos(3.0 * k * H)]
        plant.set_reals({"qd1_cmd": command[0], "qd2_cmd": command[1]})
        twin.set_inputs(qd_cmd=command)
        plant.step(k * H, H)
        twin.do_step(k * H, H)
    assert np.max(np.abs(plant.outputs() - twin.outputs())) < 1e-10


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_model_exchange_run_agrees_with_co_simulation(built_fmus, version):
    fmu = built_fmus[version]
    start = {"tau1": 1.5, "tau2": -0.8, **DAMPING}
    me = simulate_fmu(str(fmu.unzipdir), fmi_type="ModelExchange", stop_time=2.0,
                      output_interval=0.1, relative_tolerance=1e-10, start_values=start,
                      output=["q1", "q2", "x1", "x2"])
    cs = run(Plant(fmu, reals=start).initialize(), lambda t: {}, H, round(2.0 / H))
    assert abs(me["time"][-1] - 2.0) < 1e-12
    assert np.ptp(cs[:, 0]) > 0.5
    for i, name in enumerate(("q1", "q2")):
        assert abs(me[name][-1] - cs[-1, i]) < 1e-6
    assert abs(me["x1"][-1] - cs[-1, 4]) < 1e-6
