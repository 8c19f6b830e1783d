"""The keys of a robot TOML file, as one table that the reader checks against.

A robot TOML either names a URDF (``urdf = "arm.urdf"``) and adds options, or holds the
chain inline (``[[joint]]`` and ``[[link]]`` tables, with a ``[parameters]`` table that
names the physical parameters). :data:`KEYS` lists every key with its type, unit, default and
meaning; :func:`check_keys` refuses unknown keys and values of the wrong type, naming them.
The reference docs are generated from this table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from cosim.errors import DescriptionError


@dataclass(frozen=True)
class Key:
    """One key: ``name`` (dotted below a table), ``type``, ``unit``, ``default``, ``meaning``."""

    name: str
    type: str
    unit: str
    default: str
    meaning: str


KEYS: tuple[Key, ...] = (
    Key("name", "string", "", "the file name", "the robot's name (a C identifier is made "
        "from it for the generated code)"),
    Key("urdf", "path", "", "none", "a URDF file (relative to this file); without it the "
        "chain is inline ([[joint]], [[link]])"),
    Key("joints", "list of strings", "", "every movable joint from the base to the tip",
        "the active joints q, in chain order"),
    Key("lock", "table of numbers", "rad or m", "{}", "joints frozen at these values; other "
        "non-active movable joints are frozen at 0"),
    Key("tip", "string", "", "the one leaf link", "the link whose origin is the task-space "
        "point"),
    Key("task", "list of strings", "", "x, y, z up to the number of active joints",
        "base-frame position components of the tip that make the task space (as many as "
        "active joints)"),
    Key("gravity", "list of 3 numbers", "m/s2", "[0, 0, -9.81]", "gravity in the base frame"),
    Key("parameters", "table of numbers", "SI", "{}", "inline chain: the named physical "
        "parameters; URDF: new values for its parameters (by their systematic names)"),
    Key("joint", "array of tables", "", "none", "inline chain: one table per joint "
        "(name, type, parent, child, origin, rpy, axis)"),
    Key("joint.name", "string", "", "required", "the joint's name, unique"),
    Key("joint.type", "string", "", "required", "revolute, continuous, prismatic or fixed"),
    Key("joint.parent", "string", "", "required", "the link the joint is fixed to"),
    Key("joint.child", "string", "", "required", "the link the joint moves"),
    Key("joint.origin", "list of 3 numbers or names", "m", "[0, 0, 0]", "the joint frame's "
        "position in the parent link's frame; a nonzero number or a name is a parameter"),
    Key("joint.rpy", "list of 3 numbers", "rad", "[0, 0, 0]", "the joint frame's roll, "
        "pitch, yaw in the parent's frame (structure)"),
    Key("joint.axis", "list of 3 numbers", "", "[1, 0, 0]", "the joint axis in the joint "
        "frame (structure; normalised)"),
    Key("link", "array of tables", "", "none", "inline chain: one table per link (name, mass, "
        "com, rpy, inertia)"),
    Key("link.name", "string", "", "required", "the link's name, unique"),
    Key("link.mass", "number or name", "kg", "none (a massless frame)", "the link's mass, "
        "> 0"),
    Key("link.com", "list of 3 numbers or names", "m", "[0, 0, 0]", "centre of mass in the "
        "link frame"),
    Key("link.rpy", "list of 3 numbers", "rad", "[0, 0, 0]", "rotation of the frame the "
        "inertia is given in"),
    Key("link.inertia", "table of numbers or names", "kg.m2", "{} (zeros)", "inertia about "
        "the centre of mass: ixx, ixy, ixz, iyy, iyz, izz (positive definite)"),
    Key("basis", "table", "", "the derived bases", "a named basis: [basis.a_k] and "
        "[basis.a_d], each name = expression"),
    Key("basis.a_k", "table of strings", "m", "the derived a_k", "kinematic parameters, in "
        "order: each an expression in the physical parameters, linear in the derived a_k"),
    Key("basis.a_d", "table of strings", "SI", "the derived a_d", "dynamic parameters, in "
        "order: each an expression in the physical parameters, linear in the derived a_d"),
)

TOP = {k.name for k in KEYS if "." not in k.name}
JOINT = {k.name.split(".", 1)[1] for k in KEYS if k.name.startswith("joint.")}
LINK = {k.name.split(".", 1)[1] for k in KEYS if k.name.startswith("link.")}
BASIS = {k.name.split(".", 1)[1] for k in KEYS if k.name.startswith("basis.")}


def fail(source: str, where: str, message: str):
    raise DescriptionError(f"{source}: {where}: {message}")


def unknown_keys(source: str, where: str, table: Mapping, allowed: set[str]) -> None:
    extra = sorted(set(table) - allowed)
    if extra:
        fail(source, f"{where}{extra[0]}", f"unknown key; expected one of {sorted(allowed)}")


def number(source: str, where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(source, where, f"expected a number, got {value!r}")
    if not math.isfinite(value):
        fail(source, where, f"expected a finite number, got {value}")
    return float(value)


def strings(source: str, where: str, value: Any) -> tuple[str, ...]:
    if isinstance(value, str):
        value = [v.strip() for v in value.split(",") if v.strip()]
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
        fail(source, where, f"expected a list of names, got {value!r}")
    return tuple(value)


def vector3(source: str, where: str, value: Any) -> tuple[float, float, float]:
    if isinstance(value, str):
        value = value.replace(",", " ").split()
        try:
            value = [float(v) for v in value]
        except ValueError:
            fail(source, where, f"expected 3 numbers, got {value!r}")
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        fail(source, where, f"expected 3 numbers, got {value!r}")
    return tuple(number(source, f"{where}[{i}]", v) for i, v in enumerate(value))


def numbers_table(source: str, where: str, value: Any) -> dict[str, float]:
    if isinstance(value, str):
        pairs = [item.partition("=") for item in value.split(",") if item.strip()]
        if any(not sep for _, sep, _ in pairs):
            fail(source, where, f"expected name=value,..., got {value!r}")
        try:
            value = {k.strip(): float(v) for k, _, v in pairs}
        except ValueError:
            fail(source, where, f"expected name=value with numbers, got {value!r}")
    if not isinstance(value, dict):
        fail(source, where, f"expected a table of numbers, got {value!r}")
    return {k: number(source, f"{where}.{k}", v) for k, v in value.items()}


def check_keys(source: str, data: Mapping) -> None:
    """Refuse unknown keys at the top, in each [[joint]], [[link]] and in [basis]."""
    unknown_keys(source, "", data, TOP)
    for kind, allowed in (("joint", JOINT), ("link", LINK)):
        rows = data.get(kind, [])
        if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
            fail(source, kind, f"expected an array of tables ([[{kind}]]), got {rows!r}")
        for i, row in enumerate(rows):
            unknown_keys(source, f"{kind}[{i}] ({row.get('name', '?')}).", row, allowed)
    basis = data.get("basis", {})
    if not isinstance(basis, dict):
        fail(source, "basis", f"expected a table, got {basis!r}")
    unknown_keys(source, "basis.", basis, BASIS)
    for part, table in basis.items():
        if not isinstance(table, dict) or not all(isinstance(v, str) for v in table.values()):
            fail(source, f"basis.{part}", "expected a table of name = \"expression\"")
    if "urdf" in data and ("joint" in data or "link" in data):
        fail(source, "urdf", "expected either a URDF or an inline chain ([[joint]], "
                             "[[link]]), got both")
