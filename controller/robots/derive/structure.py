"""A chain's structure as tables of numbers: frames, translation slots, bodies and the task.

This is what the kernels (:mod:`controller.robots.kernels` and their C twin) compute from:
nothing of a description reaches them but numbers and indices.

Frames are the links the dynamics and the task need (every link on the path from the base
to the tip or to a moving body), in topological order, frame 0 the base. Frame f's pose in
its parent p's frame is (R_f, t_f) with

    R_f = Rfix_f Rot(axis_f, q_i)         (revolute joint i; Rfix_f alone otherwise)
    t_f = sum over f's slots s of mu[param_s] dir_s (times q_i for a prismatic travel)

where Rfix_f is the joint's fixed rotation (rpy, and a locked revolute joint's angle), and
each *slot* is one translation component that is a kinematic parameter: a joint origin's
x, y or z (dir_s the unit vector of that axis in the parent frame), or a prismatic joint's
travel along its axis (dir_s = Rfix_f axis_f, parameter the joint's scale, times q_i; a
locked prismatic joint's travel is a constant slot). The kinematic parameters mu[1..L] are
the description's lengths and scales; mu[0] = 1 stands for "no length", the index of
constant terms (gravity, a body's own moments).

Bodies are the moving links with mass, each at its own frame, with its physical parameters
(indices into the description's parameter list, -1 for an exact zero): mass, centre of mass
(link frame) and inertia about the centre of mass (in the frame rotated by Rin).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.robots.description import Chain, fail

#: Frame kinds.
FIXED, REVOLUTE, PRISMATIC = 0, 1, 2


def rpy_matrix(rpy) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    Ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    Rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return Rz @ Ry @ Rx


def axis_rotation(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    k = np.asarray(axis, float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


@dataclass(frozen=True)
class Structure:
    """See the module docstring. Arrays are numpy (int64, float64); names are for people."""

    n: int                       # active joints
    task_rows: np.ndarray        # (m_pos,) position components of the task (0 x, 1 y, 2 z)
    orientation: bool            # the task's three orientation rows follow the positions
    tip: int                     # the tip's frame
    gravity: np.ndarray          # (3,) m/s2, base frame
    frame_names: tuple[str, ...]
    frame_parent: np.ndarray     # (nf,) -1 for the base
    frame_kind: np.ndarray       # (nf,) FIXED, REVOLUTE or PRISMATIC
    frame_joint: np.ndarray      # (nf,) active joint index, -1 if none
    frame_R: np.ndarray          # (nf, 3, 3) Rfix
    frame_axis: np.ndarray       # (nf, 3) joint axis in the frame after Rfix
    frame_slots: np.ndarray      # (nf + 1,) slots of frame f: frame_slots[f]:frame_slots[f+1]
    slot_param: np.ndarray       # (ns,) 1..L
    slot_dir: np.ndarray         # (ns, 3) in the parent frame
    slot_travel: np.ndarray      # (ns,) the joint whose q multiplies it, -1 if none
    joint_frame: np.ndarray      # (n,) the frame each active joint moves
    joint_slot: np.ndarray       # (n,) a prismatic joint's travel slot, -1 if revolute
    path_joint: np.ndarray       # (nf, n) 1 where joint i moves frame f
    body_frame: np.ndarray       # (nb,)
    body_names: tuple[str, ...]
    body_mass: np.ndarray        # (nb,) physical parameter index
    body_com: np.ndarray         # (nb, 3) physical parameter index or -1
    body_inertia: np.ndarray     # (nb, 6) physical parameter index or -1 (ixx ixy ixz iyy iyz izz)
    body_Rin: np.ndarray         # (nb, 3, 3)
    lengths: tuple[str, ...]     # names of mu[1..L]
    length_index: np.ndarray     # (L,) physical parameter index of mu[j + 1]
    physical: tuple[str, ...]    # every physical parameter, in the description's order

    @property
    def L(self) -> int:
        return len(self.lengths)

    @property
    def m(self) -> int:
        return len(self.task_rows) + (3 if self.orientation else 0)

    @property
    def nf(self) -> int:
        return len(self.frame_names)

    @property
    def nb(self) -> int:
        return len(self.body_names)

    def mu(self, values: np.ndarray) -> np.ndarray:
        """mu[0..L] (mu[0] = 1) from the physical parameter values."""
        return np.concatenate([[1.0], np.asarray(values, float)[self.length_index]])


def _needed_links(chain: Chain) -> list[str]:
    """The links on a path from the base to the tip or to a moving body, base first."""
    targets = [chain.tip] + [l.name for l in chain.links if l.inertial is not None]
    needed = {chain.base}
    for link in targets:
        for joint in chain.path_to(link):
            needed.add(joint.child)
    return [chain.base] + [j.child for j in chain.joints if j.child in needed]


def build(chain: Chain) -> Structure:
    """The structure of ``chain`` (see the module docstring)."""
    names = [p.name for p in chain.parameters]
    index = {name: i for i, name in enumerate(names)}
    lengths = [p.name for p in chain.parameters if p.kind in ("length", "scale")]
    length_of = {name: j + 1 for j, name in enumerate(lengths)}
    active = {name: i for i, name in enumerate(chain.active)}
    links = _needed_links(chain)
    frame_of = {link: f for f, link in enumerate(links)}
    nf, n = len(links), len(chain.active)
    parent = np.full(nf, -1, np.int64)
    kind = np.zeros(nf, np.int64)
    joint = np.full(nf, -1, np.int64)
    R = np.tile(np.eye(3), (nf, 1, 1))
    axis = np.zeros((nf, 3))
    starts, s_param, s_dir, s_travel = [0, 0], [], [], []
    joint_frame = np.zeros(n, np.int64)
    joint_slot = np.full(n, -1, np.int64)
    for f, link in enumerate(links[1:], start=1):
        j = chain.parent_joint(link)
        parent[f] = frame_of[j.parent]
        Rfix = rpy_matrix(j.rpy)
        for c, slot in enumerate(j.origin):
            if slot is not None:
                s_param.append(length_of[slot])
                s_dir.append(np.eye(3)[c])
                s_travel.append(-1)
        i = active.get(j.name)
        if j.type in ("revolute", "continuous"):
            if i is None:
                Rfix = Rfix @ axis_rotation(j.axis, chain.locks[j.name])
            else:
                kind[f], joint[f], axis[f] = REVOLUTE, i, j.axis
        elif j.type == "prismatic":
            travel = Rfix @ np.asarray(j.axis, float)
            if i is None:
                if chain.locks[j.name] != 0.0:
                    s_param.append(length_of[j.scale])
                    s_dir.append(travel * chain.locks[j.name])
                    s_travel.append(-1)
            else:
                kind[f], joint[f], axis[f] = PRISMATIC, i, j.axis
                joint_slot[i] = len(s_param)
                s_param.append(length_of[j.scale])
                s_dir.append(travel)
                s_travel.append(i)
        if i is not None:
            joint_frame[i] = f
        R[f] = Rfix
        starts.append(len(s_param))
    path = np.zeros((nf, n), np.int64)
    for f in range(1, nf):
        path[f] = path[parent[f]]
        if joint[f] >= 0:
            path[f, joint[f]] = 1
    bodies = [l for l in chain.links if l.inertial is not None and l.name in frame_of]

    def slots(values):
        return [index[s] if s is not None else -1 for s in values]

    if chain.tip not in frame_of:
        fail(chain.source, f"tip {chain.tip}", "is not below the base")
    return Structure(
        n=n, task_rows=np.array(chain.task, np.int64), orientation=chain.orientation,
        tip=frame_of[chain.tip], gravity=np.array(chain.gravity, float),
        frame_names=tuple(links), frame_parent=parent, frame_kind=kind, frame_joint=joint,
        frame_R=R, frame_axis=axis, frame_slots=np.array(starts, np.int64),
        slot_param=np.array(s_param, np.int64).reshape(-1),
        slot_dir=np.array(s_dir, float).reshape(-1, 3),
        slot_travel=np.array(s_travel, np.int64).reshape(-1),
        joint_frame=joint_frame, joint_slot=joint_slot, path_joint=path,
        body_frame=np.array([frame_of[b.name] for b in bodies], np.int64),
        body_names=tuple(b.name for b in bodies),
        body_mass=np.array([index[b.inertial.mass] for b in bodies], np.int64),
        body_com=np.array([slots(b.inertial.com) for b in bodies], np.int64).reshape(-1, 3),
        body_inertia=np.array([slots(b.inertial.inertia) for b in bodies],
                              np.int64).reshape(-1, 6),
        body_Rin=np.array([rpy_matrix(b.inertial.rpy) for b in bodies]).reshape(-1, 3, 3),
        lengths=tuple(lengths), length_index=np.array([index[x] for x in lengths], np.int64),
        physical=tuple(names))
