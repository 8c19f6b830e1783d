"""A derived robot as the kernels see it: :class:`RobotData`, a tuple of numbers and arrays.

The fields of :class:`~controller.robots.derive.structure.Structure` (the chain) plus the
base sets the derivation chose:

- ``ak_param[b]``: the kinematic parameter mu[j] whose column of the tip's position is the
  b-th column of the base regressor (x = sum_b a_k[b] P_tip[ak_param[b]](q));
- ``ad_kind, ad_body, ad_e, ad_j, ad_l``: the b-th dynamic base column, one raw monomial of
  a body's parameters and the lengths (:data:`INERTIA`: the body's inertia entry e about its
  origin; :data:`FIRST_MOMENT`: its first moment h_e times mu[j]; :data:`MASS`: its mass
  times mu[j] mu[l]);
- ``Tk_inv``, ``Td_inv``: T^-1 of a basis the description names (b = T a), applied to the
  regressors (Y T^-1) when ``named_k``/``named_d`` is 1.

One type for every robot (only the array sizes differ), so compiled code made for one robot
serves all. Field order is the C struct's (``controller/native/c/robot.h``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Kinds of a dynamic base column.
INERTIA, FIRST_MOMENT, MASS = 0, 1, 2
#: Names of a body's inertia entries about its origin, and of its first-moment components.
INERTIA_NAMES = ("Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz")
MOMENT_NAMES = ("hx", "hy", "hz")


class RobotData(NamedTuple):
    n: int
    m_pos: int
    orient: int
    tip: int
    L: int
    n_physical: int
    gravity: np.ndarray
    frame_parent: np.ndarray
    frame_kind: np.ndarray
    frame_joint: np.ndarray
    frame_R: np.ndarray
    frame_axis: np.ndarray
    frame_slots: np.ndarray
    slot_param: np.ndarray
    slot_dir: np.ndarray
    slot_travel: np.ndarray
    joint_frame: np.ndarray
    joint_slot: np.ndarray
    path_joint: np.ndarray
    task_rows: np.ndarray
    body_frame: np.ndarray
    body_mass: np.ndarray
    body_com: np.ndarray
    body_inertia: np.ndarray
    body_Rin: np.ndarray
    length_index: np.ndarray
    ak_param: np.ndarray
    named_k: int
    Tk_inv: np.ndarray
    ad_kind: np.ndarray
    ad_body: np.ndarray
    ad_e: np.ndarray
    ad_j: np.ndarray
    ad_l: np.ndarray
    named_d: int
    Td_inv: np.ndarray

    @property
    def m(self) -> int:
        return self.m_pos + 3 * self.orient

    @property
    def p_k(self) -> int:
        return self.ak_param.shape[0]

    @property
    def p_d(self) -> int:
        return self.ad_kind.shape[0]

    @property
    def nf(self) -> int:
        return self.frame_parent.shape[0]

    @property
    def nb(self) -> int:
        return self.body_frame.shape[0]


_INT = ("frame_parent", "frame_kind", "frame_joint", "frame_slots", "slot_param",
        "slot_travel", "joint_frame", "joint_slot", "path_joint", "task_rows", "body_frame",
        "body_mass", "body_com", "body_inertia", "length_index", "ak_param", "ad_kind",
        "ad_body", "ad_e", "ad_j", "ad_l")
_FLOAT = ("gravity", "frame_R", "frame_axis", "slot_dir", "body_Rin", "Tk_inv", "Td_inv")


def make(structure, ak_param, ad_columns, Tk_inv=None, Td_inv=None) -> RobotData:
    """RobotData from a structure, the base sets (ak_param; ad_columns rows (kind, body, e,
    j, l)) and the named bases' T^-1 (None: the derived basis)."""
    s = structure
    cols = np.asarray(ad_columns, np.int64).reshape(-1, 5)
    fields = dict(
        n=s.n, m_pos=len(s.task_rows), orient=int(s.orientation), tip=s.tip, L=s.L,
        n_physical=len(s.physical), gravity=s.gravity, frame_parent=s.frame_parent,
        frame_kind=s.frame_kind, frame_joint=s.frame_joint, frame_R=s.frame_R,
        frame_axis=s.frame_axis, frame_slots=s.frame_slots, slot_param=s.slot_param,
        slot_dir=s.slot_dir, slot_travel=s.slot_travel, joint_frame=s.joint_frame,
        joint_slot=s.joint_slot, path_joint=s.path_joint, task_rows=s.task_rows,
        body_frame=s.body_frame, body_mass=s.body_mass, body_com=s.body_com,
        body_inertia=s.body_inertia, body_Rin=s.body_Rin, length_index=s.length_index,
        ak_param=np.asarray(ak_param, np.int64),
        named_k=int(Tk_inv is not None),
        Tk_inv=np.zeros((0, 0)) if Tk_inv is None else np.asarray(Tk_inv, float),
        ad_kind=cols[:, 0], ad_body=cols[:, 1], ad_e=cols[:, 2], ad_j=cols[:, 3],
        ad_l=cols[:, 4], named_d=int(Td_inv is not None),
        Td_inv=np.zeros((0, 0)) if Td_inv is None else np.asarray(Td_inv, float))
    data = normalised(RobotData(**fields))
    check(data)
    return data


def normalised(data: RobotData) -> RobotData:
    """The same data with every array C-contiguous int64 or float64 (one compiled type)."""
    fields = data._asdict()
    for name in _INT:
        fields[name] = np.ascontiguousarray(fields[name], dtype=np.int64)
    for name in _FLOAT:
        fields[name] = np.ascontiguousarray(fields[name], dtype=np.float64)
    for name in ("n", "m_pos", "orient", "tip", "L", "n_physical", "named_k", "named_d"):
        fields[name] = int(fields[name])
    return RobotData(**fields)


#: Bounds of a derived robot (the kernels' workspaces scale with them).
MAX_JOINTS, MAX_FRAMES, MAX_LENGTHS, MAX_COLUMNS = 16, 512, 256, 4096


def check(d: RobotData) -> None:
    """Raise ValueError naming the first field that is not a consistent RobotData: every
    shape, every index in range, frames in topological order, joints and slots where the
    frames say. The C kernels index arrays by these numbers: nothing else reaches them."""
    n, nf = d.n, d.frame_parent.shape[0] if d.frame_parent.ndim == 1 else -1
    ns, nb, pk, pd, L = (d.slot_param.shape[0], d.body_frame.shape[0], d.ak_param.shape[0],
                         d.ad_kind.shape[0], d.L)

    def need(ok, what):
        if not ok:
            raise ValueError(f"inconsistent robot data: {what}")

    need(1 <= n <= MAX_JOINTS, f"n = {n}, expected 1..{MAX_JOINTS}")
    need(2 <= nf <= MAX_FRAMES, f"{nf} frames, expected 2..{MAX_FRAMES}")
    need(0 <= L <= MAX_LENGTHS and pd <= MAX_COLUMNS, "too many parameters")
    need(d.orient in (0, 1) and 1 <= d.m_pos <= 3 and d.m_pos + 3 * d.orient <= n,
         f"task of {d.m_pos} positions and orientation {d.orient} for {n} joints")
    shapes = {"gravity": (3,), "frame_kind": (nf,), "frame_joint": (nf,),
              "frame_R": (nf, 3, 3), "frame_axis": (nf, 3), "frame_slots": (nf + 1,),
              "slot_dir": (ns, 3), "slot_travel": (ns,), "joint_frame": (n,),
              "joint_slot": (n,), "path_joint": (nf, n), "task_rows": (d.m_pos,),
              "body_mass": (nb,), "body_com": (nb, 3), "body_inertia": (nb, 6),
              "body_Rin": (nb, 3, 3), "length_index": (L,), "ad_body": (pd,),
              "ad_e": (pd,), "ad_j": (pd,), "ad_l": (pd,),
              "Tk_inv": (pk, pk) if d.named_k else (0, 0),
              "Td_inv": (pd, pd) if d.named_d else (0, 0)}
    for name, shape in shapes.items():
        need(getattr(d, name).shape == shape, f"{name} has shape "
                                              f"{getattr(d, name).shape}, expected {shape}")
    for name in _FLOAT:
        need(np.all(np.isfinite(getattr(d, name))), f"{name} is not finite")
    need(d.named_k in (0, 1) and d.named_d in (0, 1), "named_k, named_d must be 0 or 1")
    need(0 <= d.tip < nf, "tip out of range")
    need(d.frame_parent[0] == -1 and all(0 <= d.frame_parent[f] < f for f in range(1, nf)),
         "frame_parent: expected -1 for the base and an earlier frame for every other")
    need(np.all((d.frame_kind >= 0) & (d.frame_kind <= 2)) and d.frame_kind[0] == 0,
         "frame_kind out of range")
    joints = [int(j) for j in d.frame_joint]
    need(all((j == -1) == (k == 0) for j, k in zip(joints, d.frame_kind)),
         "frame_joint: expected a joint exactly for the moving frames")
    need(sorted(j for j in joints if j >= 0) == list(range(n)),
         "frame_joint: expected each joint on exactly one frame")
    need(all(d.joint_frame[j] == f for f, j in enumerate(joints) if j >= 0),
         "joint_frame does not match frame_joint")
    starts = d.frame_slots
    need(starts[0] == 0 and starts[1] == 0 and starts[-1] == ns
         and np.all(np.diff(starts) >= 0), "frame_slots: expected 0, 0, ..., ns, increasing")
    need(np.all((d.slot_param >= 1) & (d.slot_param <= L)), "slot_param out of range")
    slot_frame = np.repeat(np.arange(nf), np.diff(starts))
    for i in range(n):
        f = d.joint_frame[i]
        s = d.joint_slot[i]
        if d.frame_kind[f] == 2:
            need(0 <= s < ns and slot_frame[s] == f and d.slot_travel[s] == i,
                 f"joint_slot of prismatic joint {i}")
        else:
            need(s == -1, f"joint_slot of revolute joint {i}")
    need(all(t == -1 or d.joint_slot[t] == s for s, t in enumerate(d.slot_travel)
             if -1 <= t < n) and np.all((d.slot_travel >= -1) & (d.slot_travel < n)),
         "slot_travel does not match joint_slot")
    path = np.zeros((nf, n), np.int64)
    for f in range(1, nf):
        path[f] = path[d.frame_parent[f]]
        if joints[f] >= 0:
            path[f, joints[f]] = 1
    need(np.array_equal(path, d.path_joint), "path_joint does not follow the frames")
    need(len(set(d.task_rows.tolist())) == d.m_pos and np.all((d.task_rows >= 0)
                                                              & (d.task_rows < 3)),
         "task_rows out of range")
    P = d.n_physical
    need(np.all((d.body_frame >= 1) & (d.body_frame < nf)), "body_frame out of range")
    need(np.all((d.body_mass >= 0) & (d.body_mass < P)), "body_mass out of range")
    for name in ("body_com", "body_inertia"):
        a = getattr(d, name)
        need(np.all((a >= -1) & (a < P)), f"{name} out of range")
    need(np.all((d.length_index >= 0) & (d.length_index < P)), "length_index out of range")
    need(np.all((d.ak_param >= 1) & (d.ak_param <= L)), "ak_param out of range")
    e_max = np.where(d.ad_kind == 0, 6, np.where(d.ad_kind == 1, 3, 1))
    need(np.all((d.ad_kind >= 0) & (d.ad_kind <= 2)) and np.all((d.ad_body >= 0)
                                                                 & (d.ad_body < nb)),
         "ad_kind or ad_body out of range")
    need(np.all((d.ad_e >= 0) & (d.ad_e < e_max)), "ad_e out of range")
    need(np.all((d.ad_j >= 0) & (d.ad_j <= L) & (d.ad_l >= 0) & (d.ad_l <= L)),
         "ad_j or ad_l out of range")
