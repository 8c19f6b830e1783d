"""The test arms: URDFs of tests/controller/robots/urdfs with the options they are derived
with, and what a test needs of each (chain, derived folder, model, true parameters, oracle).
"""

from __future__ import annotations

import importlib.metadata
from pathlib import Path

import pytest

from controller import robots
from controller.robots import description
from controller.robots.derive.cache import derived_folder
from controller.robots.description import Options
from tests.controller.robots.pinocchio_oracle import Oracle

URDFS = Path(__file__).resolve().parent / "urdfs"


def example_robot(relative: str) -> Path | None:
    """A URDF of the installed example-robot-data (the files a ROS or Pinocchio user already
    has), None when it is not installed."""
    try:
        files = importlib.metadata.distribution("example-robot-data").files or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for file in files:
        if file.as_posix().endswith("robots/" + relative):
            return Path(file.locate())
    return None


UR5 = "ur_description/urdf/ur5_robot.urdf"
PANDA = "panda_description/urdf/panda.urdf"
#: name -> (URDF, options): the arms the derivation is checked on; a URDF given as
#: ("example-robot-data", path) comes from that package, as shipped.
CASES = {
    "vertical_2r": ("vertical_2r.urdf", Options(task=("x", "z"))),
    "elbow_3r": ("elbow_3r.urdf", Options()),
    "arm6_wrist_locked": ("arm6.urdf", Options(joints=("j1", "j2", "j3"),
                                               lock={"j4": 0.3, "j5": -0.5, "j6": 0.7},
                                               tip="tool0")),
    "rpy_chain": ("rpy_chain.urdf", Options()),
    "rp_arm": ("rp_arm.urdf", Options(task=("x", "y"), gravity=(0.0, -9.81, 0.0))),
    "ur5_pose": (("example-robot-data", UR5),
                 Options(tip="tool0", task=("x", "y", "z", "rx", "ry", "rz"))),
    "ur5_position": (("example-robot-data", UR5), Options(tip="tool0", task=("x", "y", "z"))),
    "panda": (("example-robot-data", PANDA), Options(tip="panda_hand_tcp", task=("x", "y", "z"))),
}


def urdf_of(name: str) -> Path:
    """The URDF of the test arm ``name`` (the test is skipped if it is not installed)."""
    urdf, _ = CASES[name]
    if isinstance(urdf, tuple):
        path = example_robot(urdf[1])
        if path is None:
            pytest.skip("example-robot-data is not installed (pip install example-robot-data)")
        return path
    return URDFS / urdf


class Derived:
    """A test arm: its chain, derived folder, robot model, true parameters and oracle."""

    def __init__(self, name: str):
        _, options = CASES[name]
        self.name = name
        self.urdf = urdf_of(name)
        self.chain = description.read(self.urdf, options)
        self.folder = derived_folder(self.chain)
        self.model = robots.load(self.folder)
        self.a_d, self.a_k = self.model.true_parameters()
        self.oracle = Oracle(str(self.urdf), self.chain)


_DERIVED: dict[str, Derived] = {}


def derived(name: str) -> Derived:
    """The test arm ``name``, derived once per session."""
    if name not in _DERIVED:
        _DERIVED[name] = Derived(name)
    return _DERIVED[name]
