"""The validated, immutable description of a serial arm: what a derivation starts from.

A description fixes the *structure* of the arm (joint types and axes, frame rotations, which
joints are active, which are locked and where, the tip, the task components, gravity) and
names its *physical parameters*. The rule that separates the two (paper Sec. II: lengths,
masses and inertias are unknown, the joint axes are not):

- a translation component written as a nonzero number (a joint origin, a centre of mass) is
  a parameter; one that is exactly 0 is structure, an exact zero;
- every mass is a parameter; an inertia entry is a parameter unless it is exactly 0;
- rotations (rpy, joint axes), joint types and lock angles are structure;
- a prismatic joint has a parameter ``<joint>_scale`` (true value 1) that scales its axis,
  so that its travel enters x = f(q) linearly like a length;
- a link with mass 0 and no inertia (or no ``<inertial>``) is a massless frame.

The task is a subset of the tip's position components in the base frame (x, y, z) and,
optionally, its whole orientation (rx, ry, rz: the three together, after the positions).

A slot holds either ``None`` (an exact zero) or the name of a :class:`Parameter`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

#: Joint types that move: revolute and continuous turn about the axis, prismatic slides.
MOVABLE = ("revolute", "continuous", "prismatic")
JOINT_TYPES = (*MOVABLE, "fixed")
#: Task-space position components: the tip's position in the base frame.
TASK_COMPONENTS = ("x", "y", "z")
#: The orientation components of a task: a rotation-vector error in the base frame, whose
#: rates are the tip's angular velocity in the base frame. Always the three together.
ORIENTATION_COMPONENTS = ("rx", "ry", "rz")
#: Order of the six independent entries of an inertia tensor.
INERTIA_ENTRIES = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")

Slot = str | None
Vector3 = tuple[float, float, float]


@dataclass(frozen=True)
class Parameter:
    """A physical parameter: ``name`` (an identifier), ``value`` (SI), ``kind`` (length,
    scale, mass, com, inertia), ``unit`` and ``where`` (e.g. ``joint2.origin.x``)."""

    name: str
    value: float
    kind: str
    unit: str
    where: str


@dataclass(frozen=True)
class Joint:
    """One joint: ``origin`` (xyz slots, m) and ``rpy`` (rad) place its frame in the parent
    link's frame; it moves its child about (or along) the unit ``axis`` of that frame."""

    name: str
    type: str
    parent: str
    child: str
    origin: tuple[Slot, Slot, Slot]
    rpy: Vector3
    axis: Vector3
    scale: Slot = None
    mimic: tuple[str, float, float] | None = None   # (leader joint, multiplier, offset)
    limits: tuple[float, float] | None = None       # (lower, upper) of q, rad or m

    @property
    def movable(self) -> bool:
        return self.type in MOVABLE


@dataclass(frozen=True)
class Inertial:
    """A link's body: ``mass`` (kg), centre of mass ``com`` (m, link frame), inertia about
    the centre of mass in the frame rotated by ``rpy`` (kg.m2, :data:`INERTIA_ENTRIES`)."""

    mass: str
    com: tuple[Slot, Slot, Slot]
    rpy: Vector3
    inertia: tuple[Slot, Slot, Slot, Slot, Slot, Slot]


@dataclass(frozen=True)
class Link:
    name: str
    inertial: Inertial | None


@dataclass(frozen=True)
class Basis:
    """A basis the description names: (name, expression) pairs for a_k and a_d, each an
    expression in the physical parameters (or in the derived entries' names)."""

    a_k: tuple[tuple[str, str], ...] = ()
    a_d: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Chain:
    """A checked description (see the module docstring).

    ``joints`` are in topological order (every joint after the one that moves its parent
    link); ``active`` are the joint names that are the coordinates q, in chain order;
    ``locks`` gives every other movable joint's frozen value (rad or m); ``task`` are
    indices into :data:`TASK_COMPONENTS` (the position rows); ``orientation`` adds the three
    rows of :data:`ORIENTATION_COMPONENTS`; ``gravity`` is in the base frame (m/s2).
    """

    name: str
    base: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    parameters: tuple[Parameter, ...]
    active: tuple[str, ...]
    locks: Mapping[str, float]
    tip: str
    task: tuple[int, ...]
    gravity: Vector3
    basis: Basis = Basis()
    source: str = ""
    orientation: bool = False

    def joint(self, name: str) -> Joint:
        return next(j for j in self.joints if j.name == name)

    def link(self, name: str) -> Link:
        return next(l for l in self.links if l.name == name)

    def parameter(self, name: str) -> Parameter:
        return next(p for p in self.parameters if p.name == name)

    @property
    def values(self) -> dict[str, float]:
        """Physical parameter values by name (SI)."""
        return {p.name: p.value for p in self.parameters}

    def parent_joint(self, link: str) -> Joint | None:
        return next((j for j in self.joints if j.child == link), None)

    def path_to(self, link: str) -> tuple[Joint, ...]:
        """The joints from the base to ``link``, base first."""
        path = []
        joint = self.parent_joint(link)
        while joint is not None:
            path.append(joint)
            joint = self.parent_joint(joint.parent)
        return tuple(reversed(path))

    @property
    def task_names(self) -> tuple[str, ...]:
        """The task components, positions first: e.g. ("x", "y", "z", "rx", "ry", "rz")."""
        return tuple(TASK_COMPONENTS[i] for i in self.task) + (
            ORIENTATION_COMPONENTS if self.orientation else ())

    @property
    def m(self) -> int:
        """The number of task components (position rows, then 3 orientation rows)."""
        return len(self.task) + (3 if self.orientation else 0)
