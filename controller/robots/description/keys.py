"""Every key of a robot TOML file, declared once (:mod:`robocosim.keys`): the reader checks
through these declarations, and the reference page of robot-description keys is generated
from them.

A robot TOML either names a URDF (``urdf = "arm.urdf"``) and adds options, or holds the
chain inline (``[[joint]]`` and ``[[link]]`` tables, with a ``[parameters]`` table that
names the physical parameters).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from robocosim import names
from robocosim.errors import DescriptionError
from robocosim.keys import Key, Kind, Numbers, Strings, Table, Text, unknown


@dataclass(frozen=True)
class Slots(Kind):
    """A list of ``count`` entries, each a finite number or a parameter name."""

    count: int = 3

    def describe(self, ctx=None) -> str:
        return f"a list of {self.count} numbers or parameter names"

    def parse(self, value, ctx):
        if not isinstance(value, list) or len(value) != self.count or not all(
                isinstance(v, str) or (isinstance(v, (int, float)) and not isinstance(v, bool)
                                       and math.isfinite(v)) for v in value):
            raise self.expected(value)
        return [v if isinstance(v, str) else float(v) for v in value]


@dataclass(frozen=True)
class Slot(Kind):
    """A finite number or a parameter name."""

    def describe(self, ctx=None) -> str:
        return "a number or a parameter name"

    def parse(self, value, ctx):
        return Slots(1).parse([value], ctx)[0]


@dataclass(frozen=True)
class Rows(Kind):
    """An array of tables ([[joint]]), each with the keys of ``of``."""

    of: str = "keys"

    def describe(self, ctx=None) -> str:
        return f"an array of tables ([[...]]) of {self.of}"

    def parse(self, value, ctx):
        if not isinstance(value, list) or not all(isinstance(r, dict) for r in value):
            raise self.expected(value)
        return value


TASK = Strings()
TOP: tuple[Key, ...] = (
    Key("name", Text(), "the robot's name (a C identifier is made from it for the generated "
        "code)", default=None, default_text="the URDF's robot name, or the file name"),
    Key("urdf", Text(), "a URDF file (relative to this file); without it the chain is inline "
        "([[joint]], [[link]])", default=None, default_text="none"),
    Key("joints", Strings(), "the active joints q, in chain order", default=None,
        default_text="every movable joint from the base to the tip"),
    Key("lock", Table("numbers (rad or m)"), "joints frozen at these values; every other "
        "non-active movable joint is frozen at 0", "rad or m", default={}),
    Key("tip", Text(), "the link whose origin is the task-space point", default=None,
        default_text="the one leaf link"),
    Key("tip_offset", Numbers(3), "a task point off the tip link's origin, in the tip's frame: "
        "a fixed frame TIP_point is added there and is the task point (each nonzero component "
        "a kinematic parameter, as a joint origin's); for an arm whose last link's origin lies "
        "on its last joint's axis", "m", default=None, default_text="none: the tip's origin"),
    Key("task", TASK, "the task space: base-frame position components of the tip (some of x, "
        "y, z), then optionally its orientation (rx, ry, rz, all three: a rotation-vector "
        "error in the base frame); at most as many components as active joints (fewer: a "
        "redundant arm)", default=None,
        default_text="x, y, z up to the number of active joints"),
    Key("gravity", Numbers(3), "gravity in the base frame", "m/s2", default=None,
        default_text="[0, 0, -9.81]"),
    Key("parameters", Table("numbers"), "inline chain: the named physical parameters; with a "
        "URDF: new values for its parameters (by their systematic names)", "SI", default={}),
    Key("joint", Rows("joint keys"), "inline chain: one table per joint", default=None,
        default_text="none"),
    Key("link", Rows("link keys"), "inline chain: one table per link", default=None,
        default_text="none"),
    Key("basis", Table("[basis.a_k] and [basis.a_d]"), "a basis the description names: each "
        "entry name = expression, in order", default={}, default_text="the derived bases"),
)

JOINT: tuple[Key, ...] = (
    Key("name", Text(), "the joint's name, unique"),
    Key("type", Text(("revolute", "continuous", "prismatic", "fixed")), "how the child moves"),
    Key("parent", Text(), "the link the joint is fixed to"),
    Key("child", Text(), "the link the joint moves"),
    Key("origin", Slots(3), "the joint frame's position in the parent link's frame; a nonzero "
        "number or a name is a kinematic parameter, 0 an exact zero", "m",
        default=[0.0, 0.0, 0.0]),
    Key("rpy", Numbers(3), "the joint frame's roll, pitch, yaw in the parent's frame "
        "(structure)", "rad", default=[0.0, 0.0, 0.0]),
    Key("axis", Numbers(3), "the joint axis in the joint frame (structure; normalised)",
        default=[1.0, 0.0, 0.0]),
    Key("limits", Numbers(2), "the range [lower, upper] of a revolute or prismatic joint "
        "(a URDF's <limit lower upper>); scenario init keeps its circle and start inside it",
        "rad or m", default=None, default_text="none: no range"),
)

LINK: tuple[Key, ...] = (
    Key("name", Text(), "the link's name, unique"),
    Key("mass", Slot(), "the link's mass, > 0; without it (or 0 with no inertia) the link is "
        "a massless frame, which must be fixed to a link with mass", "kg",
        default=None, default_text="none"),
    Key("com", Slots(3), "centre of mass in the link frame", "m", default=[0.0, 0.0, 0.0]),
    Key("rpy", Numbers(3), "rotation of the frame the inertia is given in", "rad",
        default=[0.0, 0.0, 0.0]),
    Key("inertia", Table("numbers or names: ixx, ixy, ixz, iyy, iyz, izz"), "inertia about "
        "the centre of mass (positive definite); a missing entry is 0", "kg.m2", default={}),
)

BASIS: tuple[Key, ...] = (
    Key("a_k", Table("name = expression"), "kinematic parameters, in order: expressions in the "
        "physical parameters, each a linear combination of the derived a_k", "m",
        default={}),
    Key("a_d", Table("name = expression"), "dynamic parameters, in order: expressions in the "
        "physical parameters, each a linear combination of the derived a_d", "SI",
        default={}),
)


def fail(source: str, where: str, message: str):
    raise DescriptionError(f"{source}: {where}: {message}")


def name_of(source: str, where: str, name) -> str:
    """``name`` if it is a usable name (:func:`robocosim.names.check_name`), else a
    DescriptionError naming ``where``."""
    try:
        return names.check_name(name, where)
    except names.BadName as exc:
        fail(source, where, str(exc).split(": ", 1)[1])


def failer(source: str):
    return lambda key, message: fail(source, key, message)


def number(source: str, where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
            value):
        fail(source, where, f"expected a finite number, got {value!r}")
    return float(value)


def check_keys(source: str, data: Mapping) -> None:
    """Refuse unknown keys at the top, in each [[joint]], [[link]] and in [basis]."""
    f = failer(source)
    unknown(data, TOP, f)
    for kind, table_keys in (("joint", JOINT), ("link", LINK)):
        rows = data.get(kind, [])
        if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
            fail(source, kind, f"expected an array of tables ([[{kind}]]), got {rows!r}")
        for i, row in enumerate(rows):
            unknown(row, table_keys, f, f"{kind}[{i}] ({row.get('name', '?')}).")
    basis = declared(TOP, "basis").read(data, f)
    unknown(basis, BASIS, f, "basis.")
    for part in basis:
        table = BASIS[0 if part == "a_k" else 1].read(basis, f, "basis.")
        if not all(isinstance(v, str) for v in table.values()):
            fail(source, f"basis.{part}", "expected a table of name = \"expression\"")
    if "urdf" in data and ("joint" in data or "link" in data):
        fail(source, "urdf", "expected either a URDF or an inline chain ([[joint]], "
                             "[[link]]), got both")


def declared(keys: tuple[Key, ...], name: str) -> Key:
    return next(k for k in keys if k.name == name)
