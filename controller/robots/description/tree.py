"""From raw links and joints and the options to a checked :class:`~.model.Chain`.

Each check raises :class:`~robocosim.errors.DescriptionError` with one line naming the element:
a joint or link named twice, an unknown joint type or a floating base, a closed kinematic
loop, a tip that is not a link (or not below the active joints), an active or locked joint
that is not on the chain, a task larger than the joint space or without a position
component, a coupled (``<mimic>``) joint that would move, a moving link whose whole rigidly
attached group has no mass, a non-positive mass or an inertia that is not positive definite,
and more joints or bodies than the bounds below.

Links joined by fixed (or locked) joints move as one rigid body, as Pinocchio merges them: a
massless link (mass 0 and no inertia, or no ``<inertial>``) is a frame of that body.
"""

from __future__ import annotations

import math
from collections import Counter

from controller.robots.description import params
from controller.robots.description.keys import fail, name_of
from controller.robots.description.model import (
    JOINT_TYPES, ORIENTATION_COMPONENTS, TASK_COMPONENTS, Basis, Chain, Joint, Link,
)
from controller.robots.description.raw import Options, RawJoint, RawLink

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
FLOATING = ("floating", "planar")
#: The most active joints, and the most moving bodies, a chain may have.
MAX_JOINTS = 16
MAX_BODIES = 64
#: The largest magnitude of a lock value (rad or m) and of a gravity component (m/s2).
MAX_LOCK = 1e3
MAX_GRAVITY = 1e3
#: The largest magnitude of a tip offset component (m).
MAX_OFFSET = 1e3


def build(source: str, name: str, links: list[RawLink], joints: list[RawJoint],
          options: Options, inline: bool) -> Chain:
    """Check the tree and the options; name the parameters; return the chain."""
    name = name_of(source, "name", options.name or name)
    for l in links:
        name_of(source, "link name", l.name)
    for j in joints:
        for where, value in (("joint name", j.name), (f"joint {j.name} parent", j.parent),
                             (f"joint {j.name} child", j.child)):
            name_of(source, where, value)
    _unique(source, "joint", [j.name for j in joints])
    _unique(source, "link", [l.name for l in links])
    base = _check_tree(source, links, joints)
    ordered = _topological(base, joints)
    tip = _tip(source, options.tip, links, ordered, base)
    if options.tip_offset is not None:
        links, joints, tip = _offset_tip(source, links, joints, tip, options.tip_offset)
        ordered = _topological(base, joints)
    path = _path(ordered, tip)
    active = _active(source, options.joints, path, ordered, tip)
    if len(active) > MAX_JOINTS:
        fail(source, "joints", f"{len(active)} active joints; expected at most {MAX_JOINTS}")
    locks = _mimic_locks(source, ordered, active,
                         _locks(source, options.lock, ordered, active), options.lock)
    task, orientation = _task(source, options.task, len(active))
    table = params.ParameterTable(source, dict(options.parameters) if inline else {},
                                  dict(options.values))
    typed = tuple(params.joint(table, j) for j in ordered)
    moving = _moving_links(typed, active)
    body = {l.name: l for l in links}
    checked = []
    for link in [base] + [j.child for j in ordered]:
        raw = body[link].inertial
        # a link that never moves contributes nothing: its inertial is not read
        keep = raw is not None and link in moving
        checked.append(Link(link, params.inertial(table, link, raw) if keep else None))
    _check_bodies(source, typed, active, moving, {l.name: l for l in checked})
    mentioned = {v for j in joints for v in j.origin if isinstance(v, str)}
    mentioned |= {v for l in links if l.inertial is not None
                  for v in (l.inertial.mass, *l.inertial.com, *l.inertial.inertia)
                  if isinstance(v, str)}
    # a prismatic joint's axis scale is named by its joint (params.joint), not by a slot
    mentioned |= {params.identifier(f"{j.name}_scale") for j in joints
                  if j.type == "prismatic"}
    unused = sorted(set(table.named) - mentioned) if inline else []
    if unused:
        fail(source, f"parameters.{unused[0]}", "not used by any joint origin, centre of mass, "
             "mass or inertia of the chain; expected each [parameters] entry to be used "
             "(or removed)")
    if table.unused_values():
        fail(source, f"parameters.{table.unused_values()[0]}",
             f"not a parameter of the description; expected one of {sorted(table.params)}")
    gravity = _gravity(source, options.gravity)
    return Chain(name, base, tuple(checked), typed,
                 tuple(table.params.values()), active, locks, tip, task, gravity,
                 Basis(tuple(options.basis_a_k), tuple(options.basis_a_d)), source,
                 orientation)


def _offset_tip(source: str, links, joints, tip: str, offset):
    """The links and joints with the frame TIP_point fixed at ``offset`` (m) in the tip's
    frame, and that frame's name: the new task point."""
    values = tuple(float(v) for v in offset)
    if len(values) != 3 or not all(math.isfinite(v) and abs(v) <= MAX_OFFSET for v in values):
        fail(source, "tip_offset", f"expected 3 finite numbers of magnitude at most "
                                   f"{MAX_OFFSET:g} m, got {list(offset)}")
    if not any(values):
        fail(source, "tip_offset", "expected a nonzero offset (without one the task point is "
                                   "the tip's origin: leave tip_offset out)")
    point, joint = f"{tip}_point", f"{tip}_point_offset"
    for kind, name, names in (("link", point, [l.name for l in links]),
                              ("joint", joint, [j.name for j in joints])):
        if name in names:
            fail(source, "tip_offset", f"the description already has a {kind} {name!r}, the "
                                       f"name of the offset's {kind}; expected a tip whose "
                                       f"{kind} name is free")
        name_of(source, f"tip_offset {kind} name", name)
    return ([*links, RawLink(point)],
            [*joints, RawJoint(joint, "fixed", tip, point, values)], point)


def _gravity(source: str, gravity) -> tuple[float, float, float]:
    if gravity is None:
        return DEFAULT_GRAVITY
    values = tuple(float(g) for g in gravity)
    if len(values) != 3 or not all(math.isfinite(g) and abs(g) <= MAX_GRAVITY
                                   for g in values):
        fail(source, "gravity", f"expected 3 finite numbers of magnitude at most "
                                f"{MAX_GRAVITY:g} m/s2, got {list(gravity)}")
    return values


def _unique(source: str, kind: str, names: list[str]) -> None:
    twice = [n for n, count in Counter(names).items() if count > 1]
    if twice:
        fail(source, f"{kind} {twice[0]}", f"named twice; expected unique {kind} names")


def _check_tree(source: str, links: list[RawLink], joints: list[RawJoint]) -> str:
    names = {l.name for l in links}
    parents: dict[str, str] = {}
    for j in joints:
        if j.type in FLOATING:
            fail(source, f"joint {j.name}", f"type {j.type!r}: a floating base is not a serial "
                                            f"arm; expected one of {list(JOINT_TYPES)}")
        if j.type not in JOINT_TYPES:
            fail(source, f"joint {j.name}", f"type {j.type!r}: expected one of "
                                            f"{list(JOINT_TYPES)}")
        for role, link in (("parent", j.parent), ("child", j.child)):
            if link not in names:
                fail(source, f"joint {j.name}", f"{role} link {link!r} is not a link of the "
                                                "description")
        if j.child in parents:
            fail(source, f"joint {j.name}", f"closed kinematic loop: link {j.child!r} is "
                                            f"also the child of joint {parents[j.child]!r}")
        parents[j.child] = j.name
    roots = sorted(names - set(parents))
    if len(roots) != 1:
        where = "links " + ", ".join(roots) if roots else "every link has a parent"
        fail(source, where, "expected exactly one base link (a tree); "
                            + ("a closed kinematic loop" if not roots else "several roots"))
    reached, frontier = {roots[0]}, [roots[0]]
    while frontier:
        link = frontier.pop()
        for j in joints:
            if j.parent == link and j.child not in reached:
                reached.add(j.child)
                frontier.append(j.child)
    if reached != names:
        fail(source, f"link {sorted(names - reached)[0]}",
             "closed kinematic loop: not reachable from the base link " + repr(roots[0]))
    return roots[0]


def _topological(base: str, joints: list[RawJoint]) -> list[RawJoint]:
    out, frontier = [], [base]
    while frontier:
        link = frontier.pop(0)
        for j in joints:
            if j.parent == link:
                out.append(j)
                frontier.append(j.child)
    return out


def _tip(source: str, tip: str | None, links, joints: list[RawJoint], base: str) -> str:
    names = [l.name for l in links]
    if tip is not None:
        if tip not in names:
            fail(source, f"tip {tip}", f"not a link of the description; expected one of "
                                       f"{sorted(names)}")
        return tip
    leaves = [n for n in names if n != base and not any(j.parent == n for j in joints)]
    if len(leaves) != 1:
        fail(source, "tip", f"the description has {len(leaves)} leaf links {sorted(leaves)}; "
                            "expected tip = one of them")
    return leaves[0]


def _path(joints: list[RawJoint], tip: str) -> list[RawJoint]:
    by_child = {j.child: j for j in joints}
    path, link = [], tip
    while link in by_child:
        path.append(by_child[link])
        link = by_child[link].parent
    return list(reversed(path))


def _active(source: str, given, path, joints, tip: str) -> tuple[str, ...]:
    on_path = [j.name for j in path if j.type != "fixed"]
    if given is None:
        if not on_path:
            fail(source, f"tip {tip}", "no movable joint between the base and the tip")
        return tuple(on_path)
    known = {j.name: j for j in joints}
    _unique(source, "joints: joint", list(given))
    for name in given:
        if name not in known:
            fail(source, f"joints: {name}", f"not a joint; expected some of {on_path}")
        if known[name].type == "fixed":
            fail(source, f"joints: {name}", "a fixed joint cannot be active; expected a "
                                            f"movable joint of {on_path}")
        if name not in on_path:
            fail(source, f"joints: {name}", f"not on the chain from the base to the tip "
                                            f"{tip!r}; expected some of {on_path}")
    if list(given) != [n for n in on_path if n in given]:
        fail(source, "joints", f"expected chain order {[n for n in on_path if n in given]}, "
                               f"got {list(given)}")
    if not given:
        fail(source, "joints", "expected at least one active joint")
    return tuple(given)


def _locks(source: str, lock, joints, active) -> dict[str, float]:
    movable = [j.name for j in joints if j.type != "fixed"]
    for name, value in lock.items():
        if name not in movable:
            fail(source, f"lock: {name}", f"not a movable joint; expected one of {movable}")
        if name in active:
            fail(source, f"lock: {name}", "is an active joint; expected a joint to freeze")
        if not (isinstance(value, (int, float)) and math.isfinite(value)
                and abs(value) <= MAX_LOCK):
            fail(source, f"lock: {name}", f"expected a finite value of magnitude at most "
                                          f"{MAX_LOCK:g} (rad or m), got {value!r}")
    return {n: float(lock.get(n, 0.0)) for n in movable if n not in active}


def _mimic_locks(source: str, joints, active, locks: dict[str, float], given) -> dict:
    """Coupled joints (URDF ``<mimic>``) are never independent: both the joint and its
    leader must be locked, the joint at multiplier * leader + offset."""
    by_name = {j.name: j for j in joints}
    out = dict(locks)
    for j in joints:
        if j.mimic is None:
            continue
        leader, multiplier, offset = j.mimic
        if leader not in by_name:
            fail(source, f"joint {j.name} mimic", f"mimics {leader!r}, which is not a joint")
        if j.name in active or leader in active:
            moving = j.name if j.name in active else leader
            fail(source, f"joint {j.name}", f"mimics joint {leader} (a coupled joint), and "
                                            f"{moving} is active; robocosim does not model "
                                            "coupled joints: expected both locked (leave them "
                                            "off the chain to the tip, or name other joints)")
        value = multiplier * out.get(leader, 0.0) + offset
        if j.name in given and abs(given[j.name] - value) > 1e-12:
            fail(source, f"lock: {j.name}", f"the joint mimics {leader}, which puts it at "
                                            f"{value:g}; expected no lock of its own or that "
                                            "value")
        out[j.name] = value
    return out


def _task(source: str, task, n: int) -> tuple[tuple[int, ...], bool]:
    """(position indices, orientation) of the task: position components of x, y, z, then
    optionally rx, ry, rz together; at most n components in all."""
    if task is None:
        task = TASK_COMPONENTS[:min(n, len(TASK_COMPONENTS))]
    known = TASK_COMPONENTS + ORIENTATION_COMPONENTS
    for c in task:
        if c not in known:
            fail(source, f"task: {c}", f"expected components of {list(known)}")
    _unique(source, "task component", list(task))
    positions = [c for c in task if c in TASK_COMPONENTS]
    rotations = [c for c in task if c in ORIENTATION_COMPONENTS]
    if rotations and list(task[len(positions):]) != list(ORIENTATION_COMPONENTS):
        fail(source, "task", f"{list(task)}: expected the position components first, then "
                             "all three of rx, ry, rz in that order (the orientation is one "
                             "rotation-vector error)")
    if not positions:
        fail(source, "task", f"{list(task)}: expected at least one position component of "
                             f"{list(TASK_COMPONENTS)} (the kinematic parameters are "
                             "lengths, and only positions depend on them)")
    if len(task) > n:
        fail(source, "task", f"{len(task)} components {list(task)} for {n} active joints; "
                             f"expected at most {n}: a task larger than the joint space "
                             "cannot be tracked")
    return tuple(TASK_COMPONENTS.index(c) for c in positions), bool(rotations)


def _moving_links(joints: tuple[Joint, ...], active) -> set[str]:
    moving: set[str] = set()
    for j in joints:  # topological: a parent's verdict comes first
        if j.name in active or j.parent in moving:
            moving.add(j.child)
    return moving


def _check_bodies(source: str, joints, active, moving: set[str], links: dict) -> None:
    """Every moving link belongs to a rigid group (links joined by joints that are not
    active) that has mass; at most MAX_BODIES moving bodies."""
    bodies = [n for n in moving if links[n].inertial is not None]
    if len(bodies) > MAX_BODIES:
        fail(source, "links", f"{len(bodies)} moving links with mass; expected at most "
                              f"{MAX_BODIES}")
    group = {name: name for name in links}

    def root(name):
        while group[name] != name:
            group[name] = group[group[name]]
            name = group[name]
        return name

    for j in joints:
        if j.name not in active:
            group[root(j.child)] = root(j.parent)
    massive = {root(n) for n in bodies}
    for j in joints:  # topological: the first link named is the nearest the base
        if j.child in moving and root(j.child) not in massive:
            members = sorted(n for n in links if root(n) == root(j.child))
            fail(source, f"link {j.child}", f"moves, but it and every link rigidly attached "
                                            f"to it ({', '.join(members)}) have no mass; "
                                            "expected a mass in that group (a massless "
                                            "frame must be fixed to a body)")
