"""Robot models: the known structure of a manipulator, parameterised by (a_d, a_k).

Every robot enters as a description (:mod:`controller.robots.description`), from which
:mod:`controller.robots.derive` derives its model and prints its kernels. ``get(name)``
returns a bundled robot (``controller/robots/descriptions/NAME.toml``, derived on first use
and cached), ``load(DIR)`` the robot of a derived folder; both return a
:class:`~controller.robots.base.RobotModel`. The generic kernels (``jacobian(model.token,
q, a_k)``, ...) are re-exported here.
"""

from __future__ import annotations

from controller.robots.base import (
    Kernels,
    RobotModel,
    Y_d,
    Y_k,
    coriolis,
    fkine,
    gravity,
    inertia,
    jacobian,
    jacobian_dot,
    register,
)
from controller.robots.loading import bundled, bundled_names, load


def get(name: str) -> RobotModel:
    """The bundled robot model called ``name``; ``KeyError`` naming the known ones otherwise."""
    return bundled(name)


__all__ = [
    "Kernels", "RobotModel", "register", "get", "load", "bundled_names",
    "fkine", "jacobian", "jacobian_dot", "Y_k", "Y_d", "inertia", "coriolis", "gravity",
]
