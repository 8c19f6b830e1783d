"""The generated bundled plant (fmus/Planar2R) against the plant written by hand before
(tests/fmus/models/Planar2RHand): the same trajectory under the same held torques, and in
velocity-servo mode, to rounding."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description

from fmus.build import build_fmu
from tests.fmus.harness import BuiltFmu, Plant, run

HAND = Path(__file__).resolve().parent / "models" / "Planar2RHand"
H = 0.005


@pytest.fixture(scope="module")
def hand_fmu(tmp_path_factory) -> BuiltFmu:
    out = tmp_path_factory.mktemp("hand")
    path = build_fmu(HAND, out, "2.0")
    return BuiltFmu("2.0", path, extract(str(path), unzipdir=str(out / "x")),
                    read_model_description(str(path)))


def torque(t: float) -> dict:
    return {"tau1": 6.0 * math.sin(1.7 * t) + 2.0 * math.cos(0.6 * t),
            "tau2": 3.0 * math.cos(2.3 * t) - 1.0}


def test_generated_plant_agrees_with_the_hand_written_one_over_10_s(built_fmus, hand_fmu):
    common = {"damping1": 0.3, "damping2": 0.1}
    ours = run(Plant(built_fmus["2.0"], reals=common).initialize(), torque, H, 2000)
    theirs = run(Plant(hand_fmu, reals=common).initialize(), torque, H, 2000)
    assert np.ptp(ours[:, 1]) > 1.0
    assert np.abs(ours - theirs).max() < 1e-9


def test_velocity_servo_agrees_with_the_hand_written_one(built_fmus, hand_fmu):
    def command(t):
        return {"qd1_cmd": 0.5 * math.sin(t), "qd2_cmd": -0.3}

    mode = {"input_mode": 1}
    ours = run(Plant(built_fmus["2.0"], integers=mode).initialize(), command, H, 600)
    theirs = run(Plant(hand_fmu, integers=mode).initialize(), command, H, 600)
    assert np.abs(ours - theirs).max() < 1e-10
