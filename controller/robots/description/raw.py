"""What a URDF or an inline chain says, before any check: the common input of :mod:`.tree`.

A raw slot is a number (a nonzero one becomes a parameter with a systematic name, 0 an exact
zero) or, in an inline chain, the name of a parameter of its ``[parameters]`` table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

RawSlot = float | str


@dataclass(frozen=True)
class RawInertial:
    mass: RawSlot
    com: tuple[RawSlot, RawSlot, RawSlot] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[RawSlot, ...] = (0.0,) * 6


@dataclass(frozen=True)
class RawLink:
    name: str
    inertial: RawInertial | None = None


@dataclass(frozen=True)
class RawJoint:
    name: str
    type: str
    parent: str
    child: str
    origin: tuple[RawSlot, RawSlot, RawSlot] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    mimic: tuple[str, float, float] | None = None   # (leader joint, multiplier, offset)
    limits: tuple[float, float] | None = None       # (lower, upper), rad or m


@dataclass(frozen=True)
class Options:
    """The options of a description (robot TOML keys or ``robot derive`` flags); ``None``
    means the default. ``parameters`` is an inline chain's table of named parameters,
    ``values`` gives new values to parameters (named or systematic) by name."""

    name: str | None = None
    joints: tuple[str, ...] | None = None
    lock: Mapping[str, float] = field(default_factory=dict)
    tip: str | None = None
    tip_offset: tuple[float, float, float] | None = None
    task: tuple[str, ...] | None = None
    gravity: tuple[float, float, float] | None = None
    parameters: Mapping[str, float] = field(default_factory=dict)
    values: Mapping[str, float] = field(default_factory=dict)
    basis_a_k: tuple[tuple[str, str], ...] = ()
    basis_a_d: tuple[tuple[str, str], ...] = ()

    def merged(self, other: "Options") -> "Options":
        """These options with every option ``other`` sets taking its place."""
        values = {}
        for name in self.__dataclass_fields__:
            mine, theirs = getattr(self, name), getattr(other, name)
            if isinstance(mine, Mapping):
                values[name] = {**mine, **theirs}
            else:
                values[name] = theirs if theirs not in (None, ()) else mine
        return Options(**values)
