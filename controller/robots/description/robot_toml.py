"""Reading a robot TOML: a URDF path with options, or an inline chain (keys: :mod:`.keys`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from controller.robots.description import keys
from controller.robots.description.keys import BASIS, JOINT, LINK, TOP, declared, fail
from controller.robots.description.model import INERTIA_ENTRIES
from controller.robots.description.raw import Options, RawInertial, RawJoint, RawLink
from robocosim.errors import DescriptionError
from robocosim.keys import unknown
from robocosim.tomlio import load_toml


def load(path: Path) -> dict[str, Any]:
    data = load_toml(path, DescriptionError)
    keys.check_keys(str(path), data)
    return data


def _numbers(source: str, where: str, table: Mapping) -> dict[str, float]:
    return {k: keys.number(source, f"{where}.{k}", v) for k, v in table.items()}


def options(source: str, data: Mapping[str, Any]) -> Options:
    """The options a robot TOML sets (each read through its declaration)."""
    f = keys.failer(source)
    top = {k.name: k.read(data, f) for k in TOP}
    basis = top["basis"]
    parts = {k.name: k.read(basis, f, "basis.") for k in BASIS}
    table = _numbers(source, "parameters", top["parameters"])
    inline = "urdf" not in data
    return Options(
        name=top["name"],
        joints=tuple(top["joints"]) if top["joints"] is not None else None,
        lock=_numbers(source, "lock", top["lock"]),
        tip=top["tip"],
        tip_offset=tuple(top["tip_offset"]) if top["tip_offset"] is not None else None,
        task=tuple(top["task"]) if top["task"] is not None else None,
        gravity=tuple(top["gravity"]) if top["gravity"] is not None else None,
        parameters=table if inline else {},
        values={} if inline else table,
        basis_a_k=tuple(parts["a_k"].items()),
        basis_a_d=tuple(parts["a_d"].items()),
    )


def inline_chain(source: str, data: Mapping) -> tuple[list[RawLink], list[RawJoint]]:
    """The raw links and joints of an inline chain."""
    f = keys.failer(source)
    joints = []
    for i, row in enumerate(data.get("joint", [])):
        name = declared(JOINT, "name").read(row, f, f"joint[{i}].")
        v = {k.name: k.read(row, f, f"joint {name}.") for k in JOINT}
        joints.append(RawJoint(name, v["type"], v["parent"], v["child"], tuple(v["origin"]),
                               tuple(v["rpy"]), tuple(v["axis"]),
                               limits=None if v["limits"] is None else tuple(v["limits"])))
    links = []
    for i, row in enumerate(data.get("link", [])):
        name = declared(LINK, "name").read(row, f, f"link[{i}].")
        links.append(RawLink(name, _inertial(source, f"link {name}.", row)))
    return links, joints


def _inertial(source: str, where: str, row: Mapping) -> RawInertial | None:
    f = keys.failer(source)
    v = {k.name: k.read(row, f, where) for k in LINK}
    if v["mass"] is None:
        for key in ("com", "rpy", "inertia"):
            if key in row:
                fail(source, f"{where}{key}", "given without a mass; expected mass too")
        return None
    tensor = v["inertia"]
    unknown(tensor, [], f, f"{where}inertia.", extra=INERTIA_ENTRIES)
    slot = keys.Slot()
    entries = []
    for e in INERTIA_ENTRIES:
        try:
            entries.append(slot.parse(tensor.get(e, 0.0), {}))
        except ValueError as exc:
            fail(source, f"{where}inertia.{e}", str(exc))
    return RawInertial(v["mass"], tuple(v["com"]), tuple(v["rpy"]), tuple(entries))
