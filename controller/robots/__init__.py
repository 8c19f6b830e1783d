"""Robot models: the known structure of a manipulator, parameterised by (a_d, a_k).

``get(name)`` returns a :class:`~controller.robots.base.RobotModel`; the generic kernels
(``jacobian(model.token, q, a_k)``, ...) are re-exported here.
"""

from __future__ import annotations

from controller.robots import elbow3r, planar2r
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

MODELS: dict[str, RobotModel] = {m.name: m for m in (planar2r.MODEL, elbow3r.MODEL)}


def get(name: str) -> RobotModel:
    """The robot model called ``name``; ``KeyError`` naming the known ones otherwise."""
    try:
        return MODELS[name]
    except KeyError:
        raise KeyError(f"unknown robot model {name!r}; expected one of {sorted(MODELS)}") from None


__all__ = [
    "Kernels", "RobotModel", "register", "get", "MODELS",
    "fkine", "jacobian", "jacobian_dot", "Y_k", "Y_d", "inertia", "coriolis", "gravity",
]
