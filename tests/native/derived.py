"""Arms derived with the CLI (``robocosim robot derive``) and their scenarios (``scenario
init``), each made once per session: the UR5 with an orientation task and the Panda, from
example-robot-data (skipped when it is not installed)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.native.conftest import _example_robot

#: name -> (the URDF in example-robot-data, the options of robot derive)
ROBOTS = {"ur5": ("ur_description/urdf/ur5_robot.urdf",
                  ["--tip", "tool0", "--task", "x,y,z,rx,ry,rz"]),
          "panda": ("panda_description/urdf/panda.urdf",
                    ["--tip", "panda_hand_tcp", "--task", "x,y,z"])}
_MADE: dict = {}


def scenario(factory, robot: str, law: str, duration: float):
    """The scenario ``scenario init`` writes for ``law`` on the derived ``robot``."""
    from cosim import scenario as scenarios
    from cosim.cli import main

    key = (robot, law, duration)
    if key not in _MADE:
        if robot not in _MADE:
            urdf = _example_robot(ROBOTS[robot][0])
            if urdf is None:
                pytest.skip("example-robot-data is not installed "
                            "(pip install example-robot-data)")
            folder = factory.mktemp(robot) / robot
            assert main(["robot", "derive", str(urdf), *ROBOTS[robot][1], "--out",
                         str(folder)]) == 0
            _MADE[robot] = folder
        folder: Path = _MADE[robot]
        toml = folder.parent / f"{law}-{duration:g}.toml"
        assert main(["scenario", "init", str(folder), "--law", law, "--duration",
                     f"{duration:g}", "--out", str(toml)]) == 0
        _MADE[key] = toml
    return scenarios.load(_MADE[key])
