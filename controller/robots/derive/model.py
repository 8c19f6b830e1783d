"""The derived model: what a derivation produces, data only.

- ``data``: the :class:`~controller.robots.data.RobotData` the kernels run on;
- ``a_k``, ``a_d``: the base parameters, each an :class:`Entry` (name, how it is made of the
  raw parameters, true value);
- ``raw``: the raw dynamic parameters (monomials), and ``pmap``, the map from physical
  parameters to (a_d, a_k) (:class:`~controller.robots.physical.ParameterMap`).
"""

from __future__ import annotations

from dataclasses import dataclass

from controller.robots.data import RobotData
from controller.robots.derive.identify import RawColumn
from controller.robots.derive.structure import Structure
from controller.robots.description import Chain
from controller.robots.physical import ParameterMap


@dataclass(frozen=True)
class Entry:
    """One entry of a_k or a_d: its name, what it is (text, for people) and its value for
    the description's parameters."""

    name: str
    expression: str
    value: float


@dataclass(frozen=True)
class DerivedModel:
    chain: Chain
    structure: Structure
    data: RobotData
    a_k: tuple[Entry, ...]
    a_d: tuple[Entry, ...]
    raw: tuple[RawColumn, ...]
    pmap: ParameterMap

    @property
    def n(self) -> int:
        return self.structure.n

    @property
    def name(self) -> str:
        return self.chain.name

    @property
    def basis(self) -> str:
        named = self.pmap.T_k is not None or self.pmap.T_d is not None
        return "named" if named else "derived"

    @property
    def raw_counts(self) -> tuple[int, int]:
        return self.structure.L, len(self.raw)
