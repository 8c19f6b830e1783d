"""The arms the C kernels are checked on, each derived once per session, and a private cache
folder for the C library (built once per session).

The UR5 and the Panda come from the example-robot-data package when it is installed
(``pip install example-robot-data``); their tests are skipped without it.
"""

from __future__ import annotations

import importlib.metadata
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from robocosim.cachedir import CACHE_VARIABLE

ROOT = Path(__file__).resolve().parents[2]
URDFS = ROOT / "tests" / "controller" / "robots" / "urdfs"
DESCRIPTIONS = ROOT / "controller" / "robots" / "descriptions"


def _options(**kwargs):
    from controller.robots.description import Options

    return Options(**kwargs)


#: name -> (where the description is, the options it is derived with).
ARMS = {
    "planar2r": (lambda: DESCRIPTIONS / "planar2r.toml", {}),
    "elbow3r": (lambda: DESCRIPTIONS / "elbow3r.toml", {}),
    "vertical_2r": (lambda: URDFS / "vertical_2r.urdf", {"task": ("x", "z")}),
    "elbow_3r": (lambda: URDFS / "elbow_3r.urdf", {}),
    "arm6_wrist_locked": (lambda: URDFS / "arm6.urdf",
                          {"joints": ("j1", "j2", "j3"), "tip": "tool0",
                           "lock": {"j4": 0.3, "j5": -0.5, "j6": 0.7}}),
    "rpy_chain": (lambda: URDFS / "rpy_chain.urdf", {}),
    "rp_arm": (lambda: URDFS / "rp_arm.urdf",
               {"task": ("x", "y"), "gravity": (0.0, -9.81, 0.0)}),
    "ur5": (lambda: _example_robot("ur_description/urdf/ur5_robot.urdf"),
            {"tip": "tool0", "task": ("x", "y", "z", "rx", "ry", "rz")}),
    "panda": (lambda: _example_robot("panda_description/urdf/panda.urdf"),
              {"tip": "panda_hand_tcp", "task": ("x", "y", "z")}),
}


def _example_robot(relative: str) -> Path | None:
    """The path of a file of the installed example-robot-data, None if it is not installed."""
    try:
        files = importlib.metadata.distribution("example-robot-data").files or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for file in files:
        if file.as_posix().endswith("robots/" + relative):
            return Path(file.locate())
    return None


@dataclass(frozen=True)
class Arm:
    """A derived arm: its RobotData, true parameters (a_k, a_d, physical) and C kernels."""

    name: str
    data: object
    a_k: np.ndarray
    a_d: np.ndarray
    physical: np.ndarray
    native: object


_ARMS: dict[str, Arm] = {}


def derived_arm(name: str) -> Arm:
    """The arm ``name``, derived once per session (skipped if its description is absent)."""
    if name not in _ARMS:
        from controller.native import NativeRobot
        from controller.robots import description
        from controller.robots.derive.derivation import derive

        where, options = ARMS[name]
        path = where()
        if path is None:
            pytest.skip("example-robot-data is not installed (pip install example-robot-data)")
        model = derive(description.read(path, _options(**options)))
        physical = np.array([model.chain.parameter(p).value for p in model.structure.physical])
        _ARMS[name] = Arm(name, model.data, np.array([e.value for e in model.a_k]),
                          np.array([e.value for e in model.a_d]), physical,
                          NativeRobot(model.data))
    return _ARMS[name]


@pytest.fixture(scope="session")
def native_cache() -> Path:
    """The tests' cache (tests/conftest.py), which holds the C library; the tests of its
    build (test_build.py) use folders of their own."""
    return Path(os.environ[CACHE_VARIABLE])


@pytest.fixture(params=sorted(ARMS), scope="session")
def arm(request, native_cache) -> Arm:
    return derived_arm(request.param)
