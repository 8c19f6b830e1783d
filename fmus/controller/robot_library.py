"""Which C library of a robot's kinematics, regressors and dynamics the controller FMU links.

A robot's library is a header ``<name>.h`` that defines ROBOT_N, ROBOT_NK, ROBOT_ND and
ROBOT_NP and aliases the generic names ``robot_fkine``, ``robot_jacobian``,
``robot_jacobian_dot``, ``robot_Y_k``, ``robot_Y_d``, ``robot_inertia``, ``robot_coriolis``,
``robot_gravity`` and ``robot_parameters`` to its own functions, and the C files that define
them. The laws (``c/``) use the generic names only.

Today the one library is the hand-written stand-in for planar2r in ``robot_standin/``; this
module is the one place to change when the libraries generated from robot descriptions
replace it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from robocosim.errors import BuildError

STANDIN_DIR = Path(__file__).resolve().parent / "robot_standin"


@dataclass(frozen=True)
class RobotLibrary:
    """A robot's C library: its header (``#include``-d as robot.h's target) and sources."""

    name: str
    header: Path
    sources: tuple[Path, ...]

    @property
    def files(self) -> tuple[Path, ...]:
        return (self.header, *self.sources)


def robot_library(robot: str) -> RobotLibrary:
    """The C library of the robot model called ``robot``.

    Raises
    ------
    BuildError
        No C library exists for that robot.
    """
    header = STANDIN_DIR / f"{robot}.h"
    if not header.is_file():
        known = sorted(p.stem for p in STANDIN_DIR.glob("*.h"))
        raise BuildError(f"robot {robot!r}: no C library of its kinematics and dynamics; "
                         f"expected one of {known}")
    return RobotLibrary(robot, header, (STANDIN_DIR / f"{robot}.c",))
