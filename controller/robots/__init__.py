"""Robot models: the known structure of a manipulator, parameterised by (a_d, a_k).

Every robot enters as a description (:mod:`controller.robots.description`), from which
:mod:`controller.robots.derive` derives its model: tables of numbers
(:class:`~controller.robots.data.RobotData`) that fixed, compiled kernels run on.
``get(name)`` returns a bundled robot (``controller/robots/descriptions/NAME.toml``, derived
on first use and cached), ``load(DIR)`` the robot of a derived folder; both return a
:class:`~controller.robots.base.RobotModel`, whose methods are the kernels
(``model.jacobian(q, a_k)``, ...); the functions below are the same on a model or its data
(``robots.jacobian(model.token, q, a_k)``).
"""

from __future__ import annotations

from controller.robots.backend import kernels_for
from controller.robots.base import RobotModel
from controller.robots.data import RobotData
from controller.robots.loading import bundled, bundled_names, load


def get(name: str) -> RobotModel:
    """The bundled robot model called ``name``; ``KeyError`` naming the known ones otherwise."""
    return bundled(name)


def _kernels(robot):
    return kernels_for(getattr(robot, "data", robot))


def fkine(robot, q, a_k):
    """x = f(q) (m_pos,) of ``robot`` (a RobotModel or its RobotData) for a_k."""
    return _kernels(robot).fkine(q, a_k)


def orientation(robot, q):
    """The tip's rotation matrix in the base frame."""
    return _kernels(robot).orientation(q)


def jacobian(robot, q, a_k):
    """J(q, a_k) (m, n), eq. (2)."""
    return _kernels(robot).jacobian(q, a_k)


def jacobian_dot(robot, q, qd, a_k):
    """dJ/dt along qd at fixed a_k (m, n)."""
    return _kernels(robot).jacobian_dot(q, qd, a_k)


def Y_k(robot, q, xi):
    """J(q, a_k) xi = Y_k(q, xi) a_k in the position rows (m, p_k), eq. (3)."""
    return _kernels(robot).Y_k(q, xi)


def Y_d(robot, q, qd, z, zd):
    """M zd + C(q, qd) z + g = Y_d(q, qd, z, zd) a_d (n, p_d), eq. (4)."""
    return _kernels(robot).Y_d(q, qd, z, zd)


def inertia(robot, q, a_d):
    """M(q) (n, n)."""
    return _kernels(robot).inertia(q, a_d)


def coriolis(robot, q, qd, a_d):
    """C(q, qd) (n, n), the Christoffel choice (Mdot - 2C skew-symmetric)."""
    return _kernels(robot).coriolis(q, qd, a_d)


def gravity(robot, q, a_d):
    """g(q) (n,)."""
    return _kernels(robot).gravity(q, a_d)


__all__ = ["RobotModel", "RobotData", "get", "load", "bundled_names", "fkine", "orientation",
           "jacobian", "jacobian_dot", "Y_k", "Y_d", "inertia", "coriolis", "gravity"]
