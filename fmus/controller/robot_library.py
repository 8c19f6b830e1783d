"""Which C library of a robot's kinematics, regressors and dynamics the controller FMU links.

A robot's library is a header ``<name>.h`` that defines ROBOT_N, ROBOT_NK, ROBOT_ND and
ROBOT_NP and aliases the generic names ``robot_fkine``, ``robot_jacobian``,
``robot_jacobian_dot``, ``robot_Y_k``, ``robot_Y_d``, ``robot_inertia``, ``robot_coriolis``,
``robot_gravity`` and ``robot_parameters`` to its own functions, and the C files that define
them. The laws (``c/``) use the generic names only.

The library is the one generated from the robot's description (:mod:`fmus.generate`,
cached by content), so the controller FMU computes the operations of the numba kernels
robocosim's own master runs. A hand-written planar2r library is kept as a test oracle of it
(tests/fmus/oracles/planar2r_c).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from robocosim.errors import BuildError

@dataclass(frozen=True)
class RobotLibrary:
    """A robot's C library: its header (``#include``-d as robot.h's target) and sources."""

    name: str
    header: Path
    sources: tuple[Path, ...]

    @property
    def files(self) -> tuple[Path, ...]:
        return (self.header, *self.sources)


def robot_library(model) -> RobotLibrary:
    """The C library of the robot model ``model`` (a :class:`~controller.robots.RobotModel`
    loaded from a derived folder, as every bundled robot is).

    Raises
    ------
    BuildError
        The model has no derived folder to generate a library from.
    """
    from controller.robots import description
    from fmus.generate import identifier, plant_folder

    if getattr(model, "folder", None) is None:
        raise BuildError(f"robot {model.name!r}: no derived folder, so no C library of its "
                         "kinematics and dynamics; expected a robot from a description")
    _, plant = plant_folder(description.read(Path(model.folder) / "description.toml"))
    ident = identifier(model.name)
    return RobotLibrary(ident, plant / "c" / f"{ident}.h", (plant / "c" / f"{ident}.c",))
