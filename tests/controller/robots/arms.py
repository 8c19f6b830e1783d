"""The test arms: URDFs of tests/controller/robots/urdfs with the options they are derived
with, and what a test needs of each (chain, derived folder, model, true parameters, oracle).
"""

from __future__ import annotations

from pathlib import Path

from controller import robots
from controller.robots import description
from controller.robots.derive.cache import derived_folder
from controller.robots.description import Options
from tests.controller.robots.pinocchio_oracle import Oracle

URDFS = Path(__file__).resolve().parent / "urdfs"

#: name -> (URDF, options): the arms the derivation is checked on.
CASES = {
    "vertical_2r": ("vertical_2r.urdf", Options(task=("x", "z"))),
    "elbow_3r": ("elbow_3r.urdf", Options()),
    "arm6_wrist_locked": ("arm6.urdf", Options(joints=("j1", "j2", "j3"),
                                               lock={"j4": 0.3, "j5": -0.5, "j6": 0.7},
                                               tip="tool0")),
    "rpy_chain": ("rpy_chain.urdf", Options()),
    "rp_arm": ("rp_arm.urdf", Options(task=("x", "y"), gravity=(0.0, -9.81, 0.0))),
}


class Derived:
    """A test arm: its chain, derived folder, robot model, true parameters and oracle."""

    def __init__(self, name: str):
        urdf, options = CASES[name]
        self.name = name
        self.urdf = URDFS / urdf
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
