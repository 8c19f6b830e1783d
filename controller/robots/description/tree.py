"""From raw links and joints and the options to a checked :class:`~.model.Chain`.

Each check raises :class:`~robocosim.errors.DescriptionError` with one line naming the element:
a joint or link named twice, an unknown joint type or a floating base, a closed kinematic
loop, a tip that is not a link (or not below the active joints), an active or locked joint
that is not on the chain, a task size that differs from the number of active joints, a
moving link without an inertial (unless it is a massless frame), a non-positive mass or an
inertia that is not positive definite.
"""

from __future__ import annotations

from collections import Counter

from controller.robots.description import params
from controller.robots.description.keys import fail
from controller.robots.description.model import (
    JOINT_TYPES, TASK_COMPONENTS, Basis, Chain, Joint, Link,
)
from controller.robots.description.raw import Options, RawJoint, RawLink

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
FLOATING = ("floating", "planar")


def build(source: str, name: str, links: list[RawLink], joints: list[RawJoint],
          options: Options, inline: bool) -> Chain:
    """Check the tree and the options; name the parameters; return the chain."""
    _unique(source, "joint", [j.name for j in joints])
    _unique(source, "link", [l.name for l in links])
    base = _check_tree(source, links, joints)
    ordered = _topological(base, joints)
    tip = _tip(source, options.tip, links, ordered, base)
    path = _path(ordered, tip)
    active = _active(source, options.joints, path, ordered, tip)
    locks = _locks(source, options.lock, ordered, active)
    task = _task(source, options.task, len(active))
    table = params.ParameterTable(source, dict(options.parameters) if inline else {},
                                  dict(options.values))
    typed = tuple(params.joint(table, j) for j in ordered)
    moving = _moving_links(typed, active)
    body = {l.name: l for l in links}
    checked = []
    for link in [base] + [j.child for j in ordered]:
        raw = body[link].inertial
        if raw is None and link in moving and not _massless_frame(link, typed, body, active):
            fail(source, f"link {link}", "a moving link has no inertial; expected one (mass, "
                                         "com, inertia) unless it is a massless leaf frame")
        # a link that never moves contributes nothing: its inertial is not read
        keep = raw is not None and link in moving
        checked.append(Link(link, params.inertial(table, link, raw) if keep else None))
    if table.unused_values():
        fail(source, f"parameters.{table.unused_values()[0]}",
             f"not a parameter of the description; expected one of {sorted(table.params)}")
    gravity = options.gravity if options.gravity is not None else DEFAULT_GRAVITY
    return Chain(options.name or name, base, tuple(checked), typed,
                 tuple(table.params.values()), active, locks, tip, task, tuple(gravity),
                 Basis(tuple(options.basis_a_k), tuple(options.basis_a_d)), source)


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
    for name in lock:
        if name not in movable:
            fail(source, f"lock: {name}", f"not a movable joint; expected one of {movable}")
        if name in active:
            fail(source, f"lock: {name}", "is an active joint; expected a joint to freeze")
    return {n: float(lock.get(n, 0.0)) for n in movable if n not in active}


def _task(source: str, task, n: int) -> tuple[int, ...]:
    if task is None:
        if n > len(TASK_COMPONENTS):
            fail(source, "task", f"{n} active joints but only 3 position components; "
                                 "expected fewer active joints")
        task = TASK_COMPONENTS[:n]
    for c in task:
        if c not in TASK_COMPONENTS:
            fail(source, f"task: {c}", f"expected components of {list(TASK_COMPONENTS)}")
    _unique(source, "task component", list(task))
    if len(task) != n:
        fail(source, "task", f"{len(task)} components {list(task)} for {n} active joints; "
                             f"expected {n} (the task space is as large as the joint space)")
    return tuple(TASK_COMPONENTS.index(c) for c in task)


def _moving_links(joints: tuple[Joint, ...], active) -> set[str]:
    moving: set[str] = set()
    for j in joints:  # topological: a parent's verdict comes first
        if j.name in active or j.parent in moving:
            moving.add(j.child)
    return moving


def _massless_frame(link: str, joints, body, active) -> bool:
    """A link without inertial whose subtree holds only fixed (or locked) joints and no
    inertial: a frame such as the tip."""
    for j in joints:
        if j.parent == link:
            if j.name in active or body[j.child].inertial is not None:
                return False
            if not _massless_frame(j.child, joints, body, active):
                return False
    return True
