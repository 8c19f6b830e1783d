"""Reading a URDF into raw links and joints.

The file is untrusted. It is read through :func:`robocosim.bounded.read_file` (a regular
file of at most :data:`MAX_BYTES`) and parsed by :func:`robocosim.bounded.parse_xml`
(defusedxml: no DTD, no entity, nothing fetched; at most :data:`MAX_ELEMENTS` elements
nested at most :data:`MAX_DEPTH` deep). Only what the dynamics needs is read: ``<link>``
with its ``<inertial>`` (origin xyz and rpy, mass, inertia), ``<joint>`` with its type,
parent, child, origin, axis, ``<mimic>`` and the ``lower`` and ``upper`` of ``<limit>``
(a revolute or prismatic joint's range; both 0, or missing, is no range). Visual, collision,
dynamics and transmission elements, and a limit's effort and velocity, are ignored.
"""

from __future__ import annotations

from pathlib import Path

from controller.robots.description.keys import fail, name_of
from controller.robots.description.model import INERTIA_ENTRIES
from controller.robots.description.raw import RawInertial, RawJoint, RawLink
from robocosim import bounded
from robocosim.errors import DescriptionError

#: A larger file is refused before it is parsed.
MAX_BYTES = 16 * 1024 * 1024
#: Bounds of the parse (a URDF of a real arm has a few hundred elements).
MAX_ELEMENTS = 200_000
MAX_DEPTH = 32
#: The most links a URDF may have (and so joints).
MAX_LINKS = 1000


def read(path: Path | str) -> tuple[str, list[RawLink], list[RawJoint]]:
    """(robot name, links, joints) of the URDF at ``path``."""
    path = Path(path)
    data = bounded.read_file(path, MAX_BYTES, DescriptionError, "URDF file")
    return parse(data, str(path))


def parse(data: bytes | str, source: str) -> tuple[str, list[RawLink], list[RawJoint]]:
    if isinstance(data, str):
        data = data.encode("utf-8")
    root = bounded.parse_xml(data, source, DescriptionError, max_elements=MAX_ELEMENTS,
                             max_depth=MAX_DEPTH)
    if root.tag != "robot":
        fail(source, f"<{root.tag}>", "expected the root element <robot>")
    name = root.get("name") or Path(source).stem
    name = name_of(source, "robot name", name)
    link_elements, joint_elements = root.findall("link"), root.findall("joint")
    if len(link_elements) > MAX_LINKS or len(joint_elements) > MAX_LINKS:
        fail(source, "<robot>", f"{len(link_elements)} links and {len(joint_elements)} "
                                f"joints; expected at most {MAX_LINKS} of each")
    links = [_link(source, e) for e in link_elements]
    joints = [_joint(source, e) for e in joint_elements]
    return name, links, joints


def _name(source: str, element, kind: str) -> str:
    name = element.get("name")
    if not name:
        fail(source, f"<{kind}>", "expected a name attribute")
    return name_of(source, f"<{kind}> name", name)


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
        fail(source, where, f"expected {count} finite numbers, got {text[:80]!r}")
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
    entries = (0.0,) * 6 if tensor is None else tuple(
        _floats(source, f"{where} inertia {e}", tensor.get(e, "0"), 1)[0]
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
    mimic = None
    mimic_element = element.find("mimic")
    if mimic_element is not None:
        leader = mimic_element.get("joint")
        if not leader:
            fail(source, f"{where} mimic", "expected a joint attribute")
        (multiplier,) = _floats(source, f"{where} mimic multiplier",
                                mimic_element.get("multiplier"), 1, 1.0)
        (offset,) = _floats(source, f"{where} mimic offset", mimic_element.get("offset"), 1)
        mimic = (name_of(source, f"{where} mimic joint", leader), multiplier, offset)
    limits = None
    limit_element = element.find("limit")
    if limit_element is not None and element.get("type") in ("revolute", "prismatic"):
        (lower,) = _floats(source, f"{where} limit lower", limit_element.get("lower"), 1)
        (upper,) = _floats(source, f"{where} limit upper", limit_element.get("upper"), 1)
        if (lower, upper) != (0.0, 0.0):
            limits = (lower, upper)
    return RawJoint(name, element.get("type", ""),
                    name_of(source, f"{where} parent", parent.get("link")),
                    name_of(source, f"{where} child", child.get("link")),
                    xyz, rpy, axis, mimic, limits)
