"""Physical parameters from raw slots, by the rule of :mod:`.model`, and the body checks.

A nonzero number in a translation, mass or inertia slot becomes a parameter with a
systematic name (``<joint>_x``, ``<link>_mass``, ``<link>_com_x``, ``<link>_ixx``) made by
:func:`robocosim.names.identifier` (two names that give one identifier are refused); a name
refers to the description's ``[parameters]`` table; 0 is an exact zero. A prismatic joint
gets ``<joint>_scale`` (true value 1). A link of mass 0 with no inertia is a massless frame
(no inertial). Values are bounded (:data:`LIMITS`), so that nothing downstream overflows.
"""

from __future__ import annotations

import numpy as np

from controller.robots.description.keys import fail
from controller.robots.description.model import INERTIA_ENTRIES, Inertial, Joint, Parameter
from controller.robots.description.raw import RawInertial, RawJoint
from robocosim import names

UNITS = {"length": "m", "com": "m", "mass": "kg", "inertia": "kg.m2", "scale": "1"}
#: The largest magnitude of a value of each kind (SI).
LIMITS = {"length": 1e3, "com": 1e3, "mass": 1e6, "inertia": 1e6, "scale": 1e3}
AXES = ("x", "y", "z")


def identifier(name: str) -> str:
    """``name`` in the identifier alphabet (:func:`robocosim.names.identifier`)."""
    return names.identifier(name)


class ParameterTable:
    """Collects parameters in the order the description mentions them.

    ``named`` is an inline chain's [parameters] table; ``values`` gives new values to
    parameters (named or systematic) by name."""

    def __init__(self, source: str, named: dict[str, float], values: dict[str, float]):
        self.source, self.named, self.values = source, dict(named), dict(values)
        self.params: dict[str, Parameter] = {}
        self.idents = names.Identifiers()
        for name in named:
            if identifier(name) != name:
                fail(source, f"parameters.{name[:names.MAX_NAME]!r}",
                     "expected an identifier (ASCII letters, digits, _)")

    def slot(self, raw, systematic: str, kind: str, where: str) -> str | None:
        """The parameter name of a raw slot, or None for an exact zero."""
        if isinstance(raw, str):
            if raw not in self.named:
                fail(self.source, where, f"parameter {raw!r} is not in [parameters]; expected "
                                         f"one of {sorted(self.named)} or a number")
            return self._add(raw, self.named[raw], kind, where, shared=True)
        if raw == 0.0:
            return None
        try:
            name = self.idents.add(systematic, "the systematic parameter name")
        except names.BadName as exc:
            fail(self.source, where, str(exc))
        if name in self.named:
            fail(self.source, where, f"the number {raw} would be parameter {name!r}, which "
                                     "[parameters] also names; use the name or rename it")
        return self._add(name, raw, kind, where, shared=False)

    def _add(self, name: str, value: float, kind: str, where: str, shared: bool) -> str:
        old = self.params.get(name)
        if old is None:
            value = self.values.get(name, value)
            if not abs(value) <= LIMITS[kind]:
                fail(self.source, where, f"{value:g} {UNITS[kind]}: expected a magnitude of "
                                         f"at most {LIMITS[kind]:g} {UNITS[kind]}")
            self.params[name] = Parameter(name, float(value), kind, UNITS[kind], where)
        elif old.kind != kind and {old.kind, kind} != {"length", "com"}:
            fail(self.source, where, f"parameter {name!r} is a {old.kind} at {old.where}; "
                                     f"expected a {kind} here")
        elif not shared:
            fail(self.source, where, f"parameter name {name!r} is also made at {old.where}; "
                                     "expected unique joint and link names")
        return name

    def unused_values(self) -> list[str]:
        return sorted(set(self.values) - set(self.params))


def joint(table: ParameterTable, raw: RawJoint) -> Joint:
    origin = tuple(table.slot(v, f"{raw.name}_{a}", "length", f"joint {raw.name} origin {a}")
                   for v, a in zip(raw.origin, AXES))
    axis = np.asarray(raw.axis, float)
    norm = float(np.linalg.norm(axis))
    if raw.type != "fixed" and not norm > 0:
        fail(table.source, f"joint {raw.name} axis", f"expected a nonzero vector, got {raw.axis}")
    unit = tuple(float(v) for v in axis / norm) if norm > 0 else (1.0, 0.0, 0.0)
    if norm > 0 and abs(norm - 1.0) < 1e-12:
        unit = tuple(float(v) for v in axis)
    scale = None
    if raw.type == "prismatic":
        named = identifier(f"{raw.name}_scale")
        scale = table.slot(named if named in table.named else 1.0, named, "scale",
                           f"joint {raw.name} axis scale")
    limits = None
    if raw.limits is not None and raw.type in ("revolute", "prismatic"):
        lower, upper = (float(v) for v in raw.limits)
        if not (lower <= upper and max(abs(lower), abs(upper)) <= LIMITS["length"]):
            fail(table.source, f"joint {raw.name} limits", f"expected lower <= upper, each "
                 f"within +-{LIMITS['length']:g}, got [{lower!r}, {upper!r}]")
        limits = (lower, upper)
    return Joint(raw.name, raw.type, raw.parent, raw.child, origin, tuple(raw.rpy), unit,
                 scale, limits=limits)


def massless(raw: RawInertial) -> bool:
    """Mass 0 and no inertia: a frame, not a body (the com does not matter then)."""
    return raw.mass == 0.0 and all(v == 0.0 for v in raw.inertia)


def inertial(table: ParameterTable, link: str, raw: RawInertial) -> Inertial | None:
    """The link's body, or None for a massless frame (:func:`massless`)."""
    if massless(raw):
        return None
    if raw.mass == 0.0:
        fail(table.source, f"link {link} inertia", "mass 0 with a nonzero inertia; expected "
                                                   "a mass > 0, or no inertia for a "
                                                   "massless frame")
    mass = table.slot(raw.mass, f"{link}_mass", "mass", f"link {link} mass")
    value = table.params[mass].value if mass else 0.0
    if not value > 0:
        fail(table.source, f"link {link} mass", f"expected a mass > 0 kg (or 0 with no "
                                                f"inertia: a massless frame), got {value:g}")
    com = tuple(table.slot(v, f"{link}_com_{a}", "com", f"link {link} com {a}")
                for v, a in zip(raw.com, AXES))
    inertia = tuple(table.slot(v, f"{link}_{e}", "inertia", f"link {link} inertia {e}")
                    for v, e in zip(raw.inertia, INERTIA_ENTRIES))
    _check_positive_definite(table, link, inertia)
    return Inertial(mass, com, tuple(raw.rpy), inertia)


def _check_positive_definite(table: ParameterTable, link: str, inertia) -> None:
    """A body's inertia about its centre of mass is positive definite, or exactly zero (a
    point mass)."""
    if all(s is None for s in inertia):
        return
    v = [table.params[s].value if s else 0.0 for s in inertia]
    tensor = np.array([[v[0], v[1], v[2]], [v[1], v[3], v[4]], [v[2], v[4], v[5]]])
    eig = np.linalg.eigvalsh(tensor)
    if not eig.min() > 0:
        fail(table.source, f"link {link} inertia",
             f"expected a positive definite tensor (or none: a point mass), got ixx={v[0]:g} ixy={v[1]:g} "
             f"ixz={v[2]:g} iyy={v[3]:g} iyz={v[4]:g} izz={v[5]:g} (smallest eigenvalue "
             f"{eig.min():.3g} kg.m2)")
