"""Forward kinematics of the chain and the body Jacobians of its links (paper Sec. II).

Each joint moves its child frame relative to the parent frame by

    R = R_rpy R_motion,   t = origin + R_rpy axis sigma q   (sigma: prismatic scale)

with R_motion the rotation by q about the axis (revolute and continuous; a locked joint at
its lock angle) and the identity for fixed and prismatic joints. World poses compose along
the path from the base: R_0k = R_0j R, p_0k = p_0j + R_0j t. Every translation slot is a
parameter symbol (or an exact 0), so p_0k, and the task point x = f(q), are linear in the
kinematic parameters.

The body Jacobian of link k, in link k's frame, has for an active joint i on k's path the
columns

    revolute:   omega_i = (iR_k)^T a_i,        v_i = (iR_k)^T (a_i x ip_k)
    prismatic:  omega_i = 0,                   v_i = (iR_k)^T a_i sigma_i

with (iR_k, ip_k) the pose of link k in joint i's child frame and a_i the joint axis there
(the velocity of link k's origin and its angular velocity are J_v qd and J_omega qd).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from controller.robots.derive.frames import (
    Coordinates, axis_rotation, exact_angle, exact_component, rpy_rotation,
)
from controller.robots.description import Chain, Joint


def slot_vector(slots) -> sp.Matrix:
    return sp.Matrix([0 if s is None else sp.Symbol(s) for s in slots])


@dataclass(frozen=True)
class LocalJoint:
    """A joint's motion, ready to compose: child pose in the parent frame is (R, t)."""

    joint: Joint
    R: sp.Matrix
    t: sp.Matrix
    axis: sp.Matrix
    index: int | None   # the active coordinate, or None


def local_joints(chain: Chain, coords: Coordinates) -> list[LocalJoint]:
    active = {name: i for i, name in enumerate(chain.active)}
    out = []
    for j in chain.joints:
        R_rpy = rpy_rotation(j.rpy)
        axis = sp.Matrix([exact_component(a) for a in j.axis])
        index = active.get(j.name)
        motion, travel = sp.eye(3), sp.zeros(3, 1)
        if j.type in ("revolute", "continuous"):
            if index is not None:
                c = coords.items[index]
                motion = axis_rotation(axis, c.c, c.s)
            else:
                angle = exact_angle(chain.locks[j.name])
                motion = axis_rotation(axis, sp.cos(angle), sp.sin(angle))
        elif j.type == "prismatic":
            q = coords.items[index].p if index is not None else sp.Float(chain.locks[j.name])
            travel = R_rpy * axis * sp.Symbol(j.scale) * q
        out.append(LocalJoint(j, coords.reduce_matrix(R_rpy * motion),
                              coords.reduce_matrix(slot_vector(j.origin) + travel), axis, index))
    return out


def world_poses(chain: Chain, coords: Coordinates, joints: list[LocalJoint]) -> dict:
    """link -> (R_0k, p_0k), reduced."""
    poses = {chain.base: (sp.eye(3), sp.zeros(3, 1))}
    for lj in joints:  # topological order
        R0, p0 = poses[lj.joint.parent]
        poses[lj.joint.child] = (coords.reduce_matrix(R0 * lj.R),
                                 coords.reduce_matrix(p0 + R0 * lj.t))
    return poses


def relative_poses(chain: Chain, coords: Coordinates, joints: list[LocalJoint],
                   start: str) -> dict:
    """link -> (R, p): the links of ``start``'s subtree in ``start``'s frame."""
    poses = {start: (sp.eye(3), sp.zeros(3, 1))}
    for lj in joints:
        if lj.joint.parent in poses:
            R, p = poses[lj.joint.parent]
            poses[lj.joint.child] = (coords.reduce_matrix(R * lj.R),
                                     coords.reduce_matrix(p + R * lj.t))
    return poses


def body_jacobians(chain: Chain, coords: Coordinates, joints: list[LocalJoint]) -> dict:
    """link -> (J_v, J_omega), each 3 x n in the link's own frame (see the module docstring)."""
    n = coords.n
    out = {}
    columns: dict[str, dict[int, tuple]] = {}
    for lj in joints:
        if lj.index is None:
            continue
        for link, (R, p) in relative_poses(chain, coords, joints, lj.joint.child).items():
            if lj.joint.type == "prismatic":
                w = sp.zeros(3, 1)
                v = R.T * lj.axis * sp.Symbol(lj.joint.scale)
            else:
                w = R.T * lj.axis
                v = R.T * lj.axis.cross(p)
            columns.setdefault(link, {})[lj.index] = (coords.reduce_matrix(v),
                                                      coords.reduce_matrix(w))
    for link, cols in columns.items():
        Jv, Jw = sp.zeros(3, n), sp.zeros(3, n)
        for i, (v, w) in cols.items():
            Jv[:, i], Jw[:, i] = v, w
        out[link] = (Jv, Jw)
    return out


def task_point(chain: Chain, poses: dict) -> list[sp.Expr]:
    """x = f(q): the task components of the tip's origin in the base frame."""
    _, p = poses[chain.tip]
    return [p[i] for i in chain.task]


def kinematic_symbols(chain: Chain) -> list[sp.Symbol]:
    """The parameters that can enter f: translations and scales of the joints on the tip's
    path, in chain order."""
    out = []
    for j in chain.path_to(chain.tip):
        for s in (*j.origin, j.scale):
            if s is not None and sp.Symbol(s) not in out:
                out.append(sp.Symbol(s))
    return out
