"""Reading a robot TOML: a URDF path with options, or an inline chain (keys: :mod:`.keys`)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Mapping

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from controller.robots.description import keys
from controller.robots.description.keys import fail
from controller.robots.description.model import INERTIA_ENTRIES
from controller.robots.description.raw import (
    Options, RawInertial, RawJoint, RawLink,
)


def load(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        fail(str(path), "file", f"cannot read it ({exc}); expected a robot TOML file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        fail(str(path), "TOML", f"not valid TOML ({exc})")
    keys.check_keys(str(path), data)
    return data


def options(source: str, data: Mapping[str, Any]) -> Options:
    """The options a robot TOML sets (each checked for its type)."""
    get = data.get
    basis = get("basis", {})
    name = get("name")
    if name is not None and (not isinstance(name, str) or not name.strip()):
        fail(source, "name", f"expected a non-empty string, got {name!r}")
    table = keys.numbers_table(source, "parameters", get("parameters", {}))
    tip = get("tip")
    if tip is not None and not isinstance(tip, str):
        fail(source, "tip", f"expected a link name, got {tip!r}")
    return Options(
        name=name,
        joints=keys.strings(source, "joints", get("joints")) if "joints" in data else None,
        lock=keys.numbers_table(source, "lock", get("lock", {})),
        tip=tip,
        task=keys.strings(source, "task", get("task")) if "task" in data else None,
        gravity=keys.vector3(source, "gravity", get("gravity")) if "gravity" in data else None,
        parameters={} if "urdf" in data else table,
        values=table if "urdf" in data else {},
        basis_a_k=tuple(basis.get("a_k", {}).items()),
        basis_a_d=tuple(basis.get("a_d", {}).items()),
    )


def _slot(source: str, where: str, value: Any):
    if isinstance(value, str):
        return value
    return keys.number(source, where, value)


def _slots(source: str, where: str, value: Any, count: int = 3):
    if not isinstance(value, list) or len(value) != count:
        fail(source, where, f"expected a list of {count} numbers or parameter names, "
                            f"got {value!r}")
    return tuple(_slot(source, f"{where}[{i}]", v) for i, v in enumerate(value))


def _string(source: str, where: str, row: Mapping, key: str) -> str:
    value = row.get(key)
    if not isinstance(value, str) or not value:
        fail(source, f"{where}.{key}", f"expected a non-empty string, got {value!r}")
    return value


def inline_chain(source: str, data: Mapping) -> tuple[list[RawLink], list[RawJoint]]:
    """The raw links and joints of an inline chain."""
    joints = []
    for i, row in enumerate(data.get("joint", [])):
        where = f"joint[{i}]"
        name = _string(source, where, row, "name")
        where = f"joint {name}"
        joints.append(RawJoint(
            name, _string(source, where, row, "type"), _string(source, where, row, "parent"),
            _string(source, where, row, "child"),
            _slots(source, f"{where}.origin", row.get("origin", [0.0, 0.0, 0.0])),
            keys.vector3(source, f"{where}.rpy", row.get("rpy", [0.0, 0.0, 0.0])),
            keys.vector3(source, f"{where}.axis", row.get("axis", [1.0, 0.0, 0.0]))))
    links = []
    for i, row in enumerate(data.get("link", [])):
        name = _string(source, f"link[{i}]", row, "name")
        links.append(RawLink(name, _inertial(source, f"link {name}", row)))
    return links, joints


def _inertial(source: str, where: str, row: Mapping) -> RawInertial | None:
    if "mass" not in row:
        for key in ("com", "rpy", "inertia"):
            if key in row:
                fail(source, f"{where}.{key}", "given without a mass; expected mass too")
        return None
    tensor = row.get("inertia", {})
    if not isinstance(tensor, dict):
        fail(source, f"{where}.inertia", f"expected a table (ixx = ..., izz = ...), got "
                                         f"{tensor!r}")
    keys.unknown_keys(source, f"{where}.inertia.", tensor, set(INERTIA_ENTRIES))
    return RawInertial(
        _slot(source, f"{where}.mass", row["mass"]),
        _slots(source, f"{where}.com", row.get("com", [0.0, 0.0, 0.0])),
        keys.vector3(source, f"{where}.rpy", row.get("rpy", [0.0, 0.0, 0.0])),
        tuple(_slot(source, f"{where}.inertia.{e}", tensor.get(e, 0.0))
              for e in INERTIA_ENTRIES))
