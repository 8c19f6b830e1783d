"""Which compiled kernels a :class:`~controller.robots.base.RobotModel` runs.

The C kernels (:mod:`controller.native`): compiled once per installation, no JIT in the
process. The numba reference (:mod:`controller.robots.kernels`) is what they are held equal
to; ``ROBOCOSIM_KERNELS=numba`` selects it (for tests of the reference path).
"""

from __future__ import annotations

import os

import numpy as np

_CACHE: dict[int, object] = {}


class Reference:
    """The numba kernels bound to one robot's data."""

    def __init__(self, data):
        from controller.robots import kernels

        self._k, self.data = kernels, data

    def fkine(self, q, a_k):
        return self._k.fkine(self.data, _vec(q), _vec(a_k))

    def orientation(self, q):
        return self._k.orientation(self.data, _vec(q))

    def jacobian(self, q, a_k):
        return self._k.jacobian(self.data, _vec(q), _vec(a_k))

    def jacobian_dot(self, q, qd, a_k):
        return self._k.jacobian_dot(self.data, _vec(q), _vec(qd), _vec(a_k))

    def Y_k(self, q, xi):
        return self._k.Y_k(self.data, _vec(q), _vec(xi))

    def Y_d(self, q, qd, z, zd):
        return self._k.Y_d(self.data, _vec(q), _vec(qd), _vec(z), _vec(zd))

    def inertia(self, q, a_d):
        return self._k.inertia(self.data, _vec(q), _vec(a_d))

    def coriolis(self, q, qd, a_d):
        return self._k.coriolis(self.data, _vec(q), _vec(qd), _vec(a_d))

    def gravity(self, q, a_d):
        return self._k.gravity(self.data, _vec(q), _vec(a_d))


def _vec(x):
    return np.ascontiguousarray(x, dtype=float)


def kernels_for(data):
    """The kernels of ``data`` (one object per data, reused); TypeError for anything but a
    :class:`~controller.robots.data.RobotData`."""
    from controller.robots.data import RobotData

    if not isinstance(data, RobotData):
        raise TypeError(f"expected a robot model or its RobotData, got {type(data).__name__}")
    key = id(data)
    entry = _CACHE.get(key)
    if entry is None or entry[0] is not data:
        if os.environ.get("ROBOCOSIM_KERNELS") == "numba":
            kernels = Reference(data)
        else:
            try:
                from controller.native.robot import NativeRobot
            except ImportError:
                kernels = Reference(data)
            else:
                kernels = NativeRobot(data)
        entry = (data, kernels)
        _CACHE[key] = entry
    return entry[1]
