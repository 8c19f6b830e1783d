"""The C struct of a robot from its RobotData, after checking every index the kernels follow.

The C kernels trust the struct: an index out of range would read outside an array. So
:func:`to_struct` checks, once per robot, each array's shape against the sizes and each
index against the range the kernels use it in, and that every float is finite; a bad field
raises :class:`RobotDataError` naming it. The data is read by field name (any object with
RobotData's attributes), so this package needs nothing of :mod:`controller.robots`.
"""

from __future__ import annotations

import numpy as np

from controller.native.library import INT_FIELDS, POINTER_FIELDS, RcRobot

FIXED, REVOLUTE, PRISMATIC = 0, 1, 2
INERTIA, FIRST_MOMENT, MASS = 0, 1, 2


class RobotDataError(ValueError):
    """A RobotData field does not fit the others (shape, index range, non-finite value)."""


def _fail(field: str, message: str):
    raise RobotDataError(f"RobotData.{field}: {message}")


def _shapes(z: dict) -> dict:
    """field -> expected shape, from the sizes z."""
    nf, ns, nb, n, pk, pd = z["nf"], z["ns"], z["nb"], z["n"], z["pk"], z["pd"]
    return {
        "gravity": (3,), "frame_parent": (nf,), "frame_kind": (nf,), "frame_joint": (nf,),
        "frame_R": (nf, 3, 3), "frame_axis": (nf, 3), "frame_slots": (nf + 1,),
        "slot_param": (ns,), "slot_dir": (ns, 3), "slot_travel": (ns,), "joint_frame": (n,),
        "joint_slot": (n,), "path_joint": (nf, n), "task_rows": (z["m_pos"],),
        "body_frame": (nb,), "body_mass": (nb,), "body_com": (nb, 3), "body_inertia": (nb, 6),
        "body_Rin": (nb, 3, 3), "length_index": (z["L"],), "ak_param": (pk,),
        "Tk_inv": (pk, pk) if z["named_k"] else None, "ad_kind": (pd,), "ad_body": (pd,),
        "ad_e": (pd,), "ad_j": (pd,), "ad_l": (pd,),
        "Td_inv": (pd, pd) if z["named_d"] else None,
    }


def _in_range(field: str, values, low: int, high: int, what: str, where=None) -> None:
    """Every entry of ``values`` in [low, high] (only the entries where ``where`` is true)."""
    values = np.asarray(values)
    outside = (values < low) | (values > high)
    bad = np.flatnonzero(outside if where is None else outside & where)
    if bad.size:
        k = int(bad[0])
        index = ", ".join(str(int(i)) for i in np.unravel_index(k, values.shape))
        place = field if values.ndim == 0 else f"{field}[{index}]"
        _fail(place, f"{int(values.reshape(-1)[k])} is not {what} (expected {low}..{high})")


def _sizes(data) -> dict:
    z = {name: getattr(data, name) for name in ("n", "m_pos", "orient", "tip", "L",
                                                "n_physical", "named_k", "named_d")}
    for name, value in z.items():
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            _fail(name, f"expected an integer, got {value!r}")
    z = {name: int(value) for name, value in z.items()}
    for name, array in (("nf", "frame_parent"), ("ns", "slot_param"), ("nb", "body_frame"),
                        ("pk", "ak_param"), ("pd", "ad_kind")):
        z[name] = int(np.shape(getattr(data, array))[0]) if np.ndim(getattr(data, array)) else 0
    for name, low, high in (("n", 0, 1 << 20), ("m_pos", 0, 3), ("orient", 0, 1),
                            ("L", 0, 1 << 20), ("n_physical", 0, 1 << 20), ("named_k", 0, 1),
                            ("named_d", 0, 1), ("nf", 1, 1 << 20), ("tip", 0, z["nf"] - 1)):
        _in_range(name, z[name], low, high, "allowed")
    return z


def _arrays(data, z: dict) -> dict:
    shapes = _shapes(z)
    arrays = {}
    for name, kind in POINTER_FIELDS:
        if kind is None:
            continue
        value = getattr(data, name)
        try:
            array = np.ascontiguousarray(value, dtype=np.int64 if kind == "i" else np.float64)
        except (TypeError, ValueError) as exc:
            _fail(name, f"not a numeric array ({exc})")
        if kind == "i" and not np.array_equal(array, np.asarray(value)):
            _fail(name, "expected integers")
        expected = shapes[name]
        if expected is not None and array.shape != expected:
            _fail(name, f"expected shape {expected}, got {array.shape}")
        if kind == "f" and not np.isfinite(array).all():
            _fail(name, "expected finite values")
        arrays[name] = array
    return arrays


def _check_chain(a: dict, z: dict) -> None:
    nf, ns, n, L = z["nf"], z["ns"], z["n"], z["L"]
    parents = a["frame_parent"][1:]
    late = np.flatnonzero((parents < 0) | (parents >= np.arange(1, nf)))
    if late.size:
        f = int(late[0]) + 1
        _fail(f"frame_parent[{f}]", f"{int(parents[f - 1])} is not an earlier frame "
                                    f"(expected 0..{f - 1}: frames in topological order)")
    kind = a["frame_kind"]
    _in_range("frame_kind", kind, FIXED, PRISMATIC, "a frame kind")
    _in_range("frame_joint", a["frame_joint"], 0, n - 1, "a joint (the frame moves)",
              kind != FIXED)
    slots = a["frame_slots"][1:]
    _in_range("frame_slots", slots, 0, ns, "a slot bound")
    if np.any(np.diff(slots) < 0):
        _fail("frame_slots", "expected non-decreasing bounds")
    _in_range("slot_param", a["slot_param"], 0, L, "an index of mu")
    _in_range("slot_travel", a["slot_travel"], -1, n - 1, "a joint or -1")
    _in_range("joint_frame", a["joint_frame"], 1, nf - 1, "a frame after the base")
    _in_range("joint_slot", a["joint_slot"], -1, ns - 1, "a slot or -1")
    _in_range("joint_slot", a["joint_slot"], 0, ns - 1, "a slot (the joint does not turn)",
              kind[a["joint_frame"]] != REVOLUTE)
    prismatic_joints = a["frame_joint"][kind == PRISMATIC]
    _in_range("joint_slot", a["joint_slot"], 0, ns - 1, "a slot (the joint's frame slides)",
              np.isin(np.arange(n), prismatic_joints))
    _in_range("task_rows", a["task_rows"], 0, 2, "a position component")


def _check_parameters(a: dict, z: dict) -> None:
    nf, nb, L, n_physical = z["nf"], z["nb"], z["L"], z["n_physical"]
    _in_range("body_frame", a["body_frame"], 0, nf - 1, "a frame")
    _in_range("body_mass", a["body_mass"], 0, n_physical - 1, "a physical parameter")
    for name in ("body_com", "body_inertia"):
        _in_range(name, a[name], -1, n_physical - 1, "a physical parameter or -1")
    _in_range("length_index", a["length_index"], 0, n_physical - 1, "a physical parameter")
    _in_range("ak_param", a["ak_param"], 0, L, "an index of mu")
    kind = a["ad_kind"]
    _in_range("ad_kind", kind, INERTIA, MASS, "a column kind")
    _in_range("ad_body", a["ad_body"], 0, nb - 1, "a body")
    _in_range("ad_e", a["ad_e"], 0, 5, "an inertia entry", kind == INERTIA)
    _in_range("ad_e", a["ad_e"], 0, 2, "a first-moment component", kind == FIRST_MOMENT)
    _in_range("ad_j", a["ad_j"], 0, L, "an index of mu", kind != INERTIA)
    _in_range("ad_l", a["ad_l"], 0, L, "an index of mu", kind == MASS)


def to_struct(data) -> tuple[RcRobot, dict]:
    """(the rc_robot of ``data``, the arrays it points into): keep the arrays alive as long
    as the struct is used.

    Raises
    ------
    RobotDataError
        A field's shape, an index or a value does not fit (the message names the field).
    """
    z = _sizes(data)
    arrays = _arrays(data, z)
    _check_chain(arrays, z)
    _check_parameters(arrays, z)
    struct = RcRobot(**{name: z[name] for name in INT_FIELDS},
                     named_k=z["named_k"], named_d=z["named_d"])
    for name, array in arrays.items():
        setattr(struct, name, array.ctypes.data)  # an empty array's is valid too
    return struct, arrays
