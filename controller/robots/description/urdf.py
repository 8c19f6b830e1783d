"""Reading a URDF into raw links and joints.

The file is untrusted: it is parsed with defusedxml, which refuses entity expansion and
external references. Only what the dynamics needs is read: ``<link>`` with its
``<inertial>`` (origin xyz and rpy, mass, inertia), ``<joint>`` with its type, parent,
child, origin and axis. Visual, collision, limit, dynamics and transmission elements are
ignored; so are URDF joint limits (a derivation has no use for them).
"""

from __future__ import annotations

from pathlib import Path

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from controller.robots.description.keys import fail
from controller.robots.description.model import INERTIA_ENTRIES
from controller.robots.description.raw import RawInertial, RawJoint, RawLink

#: A larger file is refused before it is parsed.
MAX_BYTES = 16 * 1024 * 1024


def read(path: Path | str) -> tuple[str, list[RawLink], list[RawJoint]]:
    """(robot name, links, joints) of the URDF at ``path``."""
    path = Path(path)
    source = str(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        fail(source, "file", f"cannot read it ({exc.strerror}); expected a URDF file")
    if len(data) > MAX_BYTES:
        fail(source, "file", f"{len(data)} bytes; expected at most {MAX_BYTES}")
    return parse(data, source)


def parse(data: bytes | str, source: str) -> tuple[str, list[RawLink], list[RawJoint]]:
    try:
        root = SafeET.fromstring(data)
    except DefusedXmlException as exc:
        fail(source, "XML", f"refused ({type(exc).__name__}): expected plain URDF without "
                            "entities or external references")
    except SafeET.ParseError as exc:
        fail(source, "XML", f"not well-formed ({exc})")
    if root.tag != "robot":
        fail(source, f"<{root.tag}>", "expected the root element <robot>")
    name = root.get("name") or Path(source).stem
    links = [_link(source, e) for e in root.findall("link")]
    joints = [_joint(source, e) for e in root.findall("joint")]
    return name, links, joints


def _name(source: str, element, kind: str) -> str:
    name = element.get("name")
    if not name:
        fail(source, f"<{kind}>", "expected a name attribute")
    return name


def _floats(source: str, where: str, text: str | None, count: int, default: float = 0.0):
    if text is None:
        return (default,) * count
    parts = text.split()
    try:
        values = tuple(float(v) for v in parts)
    except ValueError:
        values = ()
    if len(values) != count or any(v != v or v in (float("inf"), float("-inf"))
                                   for v in values):
        fail(source, where, f"expected {count} finite numbers, got {text!r}")
    return values


def _origin(source: str, where: str, element):
    origin = element.find("origin")
    if origin is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return (_floats(source, f"{where} origin xyz", origin.get("xyz"), 3),
            _floats(source, f"{where} origin rpy", origin.get("rpy"), 3))


def _link(source: str, element) -> RawLink:
    name = _name(source, element, "link")
    inertial = element.find("inertial")
    if inertial is None:
        return RawLink(name)
    where = f"link {name} inertial"
    mass = inertial.find("mass")
    if mass is None:
        fail(source, where, "expected a <mass value=...> element")
    (m,) = _floats(source, f"{where} mass", mass.get("value"), 1)
    xyz, rpy = _origin(source, where, inertial)
    tensor = inertial.find("inertia")
    if tensor is None:
        fail(source, where, "expected an <inertia ixx=... izz=...> element")
    entries = tuple(_floats(source, f"{where} inertia {e}", tensor.get(e, "0"), 1)[0]
                    for e in INERTIA_ENTRIES)
    return RawLink(name, RawInertial(m, xyz, rpy, entries))


def _joint(source: str, element) -> RawJoint:
    name = _name(source, element, "joint")
    where = f"joint {name}"
    parent, child = element.find("parent"), element.find("child")
    if parent is None or child is None or not parent.get("link") or not child.get("link"):
        fail(source, where, "expected <parent link=...> and <child link=...>")
    xyz, rpy = _origin(source, where, element)
    axis_element = element.find("axis")
    axis = _floats(source, f"{where} axis", None if axis_element is None
                   else axis_element.get("xyz"), 3)
    if axis_element is None:
        axis = (1.0, 0.0, 0.0)  # the URDF default
    return RawJoint(name, element.get("type", ""), parent.get("link"), child.get("link"),
                    xyz, rpy, axis)
