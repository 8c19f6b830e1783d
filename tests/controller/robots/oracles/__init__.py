"""Robot models written by hand, before the derivation existed: oracles of the derived ones.

Each module's ``MODEL`` is a :class:`HandModel`: plain Python kernels (fkine, jacobian,
jacobian_dot, Y_k, Y_d, inertia, coriolis, gravity, called as ``model.jacobian(q, a_k)``),
the names of q, x, a_k, a_d, and the map from physical parameters to (a_d, a_k).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

KERNELS = ("fkine", "jacobian", "jacobian_dot", "Y_k", "Y_d", "inertia", "coriolis",
           "gravity")


@dataclass(frozen=True)
class HandModel:
    name: str
    kernels: tuple[Callable, ...]
    joint_names: tuple[str, ...]
    task_names: tuple[str, ...]
    ak_names: tuple[str, ...]
    ad_names: tuple[str, ...]
    physical_defaults: Mapping[str, float]
    parameter_map: Callable

    def __getattr__(self, name):
        if name in KERNELS:
            return self.kernels[KERNELS.index(name)]
        raise AttributeError(name)

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def n_ak(self) -> int:
        return len(self.ak_names)

    @property
    def n_ad(self) -> int:
        return len(self.ad_names)

    def true_parameters(self, physical=None):
        return self.parameter_map({**self.physical_defaults, **(physical or {})})
