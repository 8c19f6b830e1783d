"""The thin binding of robocosim's C library: the structs, the functions' C types, loading.

:func:`library` builds (once, cached) and loads the library once per process and declares
every function's argument and result types; :class:`RcRobot` is the C struct ``rc_robot``
of ``c/robot.h``, :class:`RcLaw` the struct ``rc_law`` of ``c/laws.h``, :class:`RcFmu` and
:class:`RcBlock` those of ``c/cycle.h``, each checked field by field against the library's
own layout when it is loaded. Pointers are passed as integers (``c_void_p``): the caller
keeps the arrays alive.

Calls release the GIL (:class:`ctypes.CDLL`): the kernels keep no state, so threads with
their own outputs and workspace run them at once.
"""

from __future__ import annotations

import ctypes
import functools
import threading
from ctypes import c_double, c_int, c_int64, c_void_p

from controller.native import build

#: Integer fields of rc_robot, in the struct's order (RobotData's ints, then the sizes).
INT_FIELDS = ("n", "m_pos", "orient", "tip", "L", "n_physical", "nf", "ns", "nb", "pk", "pd")
#: Every field of rc_robot after those, in order; None marks an integer field.
POINTER_FIELDS = (
    ("gravity", "f"), ("frame_parent", "i"), ("frame_kind", "i"), ("frame_joint", "i"),
    ("frame_R", "f"), ("frame_axis", "f"), ("frame_slots", "i"), ("slot_param", "i"),
    ("slot_dir", "f"), ("slot_travel", "i"), ("joint_frame", "i"), ("joint_slot", "i"),
    ("path_joint", "i"), ("task_rows", "i"), ("body_frame", "i"), ("body_mass", "i"),
    ("body_com", "i"), ("body_inertia", "i"), ("body_Rin", "f"), ("length_index", "i"),
    ("ak_param", "i"), ("named_k", None), ("Tk_inv", "f"), ("ad_kind", "i"),
    ("ad_body", "i"), ("ad_e", "i"), ("ad_j", "i"), ("ad_l", "i"), ("named_d", None),
    ("Td_inv", "f"),
)


class RcRobot(ctypes.Structure):
    """``rc_robot`` (``c/robot.h``)."""

    _fields_ = ([(name, c_int64) for name in INT_FIELDS]
                + [(name, c_int64 if kind is None else c_void_p)
                   for name, kind in POINTER_FIELDS])


P = c_void_p
#: name -> argument types of every kernel (all return nothing).
KERNELS = {
    "rc_poses": (P, P, P, P, P, P),
    "rc_angular_velocities": (P, P, P, P),
    "rc_velocities": (P, P, P, P, P, P),
    "rc_fkine": (P, P, P, P, P),
    "rc_orientation": (P, P, P, P),
    "rc_jacobian": (P, P, P, P, P),
    "rc_jacobian_dot": (P, P, P, P, P, P),
    "rc_Y_k": (P, P, P, P, P),
    "rc_accelerations": (P, P, P, P, P, P, P, P, P, c_int, P, P),
    "rc_regressor": (P, P, P, P, P, c_int, P, P),
    "rc_Y_d": (P, P, P, P, P, P, P),
    "rc_inertia": (P, P, P, P, P),
    "rc_coriolis": (P, P, P, P, P, P),
    "rc_gravity": (P, P, P, P, P),
    "rc_body_parameters": (P, P, P),
    "rc_mu_values": (P, P, P),
    "rc_rnea": (P, P, P, P, P, P, c_int, P, P),
    "rc_mass_matrix": (P, P, P, P, P, P),
    "rc_bias": (P, P, P, P, P, P, P),
    "rc_quaternion": (P, P),
    "rc_sensor": (P, P, P, P, P, P, P),
}


#: Fields of rc_law (c/laws.h), in order: "i" an int64, "f" a double, "p" a pointer.
LAW_FIELDS = (("law", "i"), ("p_d", "i"), ("K", "p"), ("K_null", "p"), ("lambda_c", "f"),
              ("alpha", "f"), ("beta", "f"), ("Gamma_d", "p"), ("Gamma_k", "p"),
              ("projection", "i"), ("lower", "p"), ("upper", "p"), ("det_floor", "f"),
              ("posture", "i"), ("k_null", "f"), ("q_posture", "p"), ("floor", "f"),
              ("damping", "f"))


class RcLaw(ctypes.Structure):
    """``rc_law`` (``c/laws.h``)."""

    _fields_ = [(name, {"i": c_int64, "f": c_double, "p": c_void_p}[kind])
                for name, kind in LAW_FIELDS]


class RcFmu(ctypes.Structure):
    """``rc_fmu`` (``c/cycle.h``): function pointers and buffers as addresses."""

    _fields_ = [("fmi3", c_int64), ("instance", c_void_p),
                *((name, c_void_p) for name in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep",
                                                "fmi3GetFloat64", "fmi3SetFloat64",
                                                "fmi3DoStep")),
                ("outputs", c_void_p), ("n_outputs", c_int64), ("inputs", c_void_p),
                ("n_inputs", c_int64), ("y", c_void_p), ("u", c_void_p),
                ("event_handling_needed", c_void_p), ("terminate_simulation", c_void_p),
                ("early_return", c_void_p), ("last_successful_time", c_void_p)]


class RcBlock(ctypes.Structure):
    """``rc_block`` (``c/cycle.h``)."""

    _fields_ = [("rows", c_int64), ("columns", c_int64), ("k0", c_int64),
                ("last_row", c_int64), ("t0", c_double),
                ("h", c_double), ("deadline", c_double), ("cursor", c_void_p),
                *((name, c_int64) for name in ("done", "steps", "status", "failed",
                                               "fmi_status", "row"))]


#: name -> (argument types, result type) of the laws, the cycle and the block.
LAW_STEP = (P, P, P, P, P, c_double, P, P, P, P)
CONTROL = {
    "rc_law_step": (LAW_STEP, c_int64),
    "rc_controller1": (LAW_STEP, c_int64),
    "rc_controller2": (LAW_STEP, c_int64),
    "rc_estimated_inertia": (LAW_STEP, c_int64),
    "rc_transpose_jacobian": (LAW_STEP, c_int64),
    "rc_velocity_controller1": (LAW_STEP, c_int64),
    "rc_velocity_controller2": (LAW_STEP, c_int64),
    "rc_law_workspace_size": ((P,), c_int64),
    "rc_cycle": ((P, P, P, P, P, P, P, P, c_double, P), c_int64),
    "rc_run_block": ((P,) * 9, None),
}


class LayoutError(RuntimeError):
    """A struct of the library is not the binding's (a header of c/ and this module differ)."""


def _check_layout(lib, struct=RcRobot, name: str = "rc_robot") -> None:
    fields = [field for field, _ in struct._fields_]
    expected = [ctypes.sizeof(struct)] + [getattr(struct, field).offset for field in fields]
    out = (c_int64 * (len(expected) + 1))()
    function = getattr(lib, f"{name}_layout")
    function.argtypes = (P, c_int64)
    function.restype = c_int64
    count = function(out, len(out))
    got = list(out[:min(count, len(out))])
    if got != expected:
        raise LayoutError(f"{name} in the C library has the layout {got} (size, then the "
                          f"offset of each field); the binding expects {expected}")


_LOADING = threading.Lock()


def library() -> ctypes.CDLL:
    """The loaded library, every function declared (built first if need be).

    Raises
    ------
    robocosim.errors.BuildError
        It could not be compiled.
    LayoutError
        Its struct does not match :class:`RcRobot`.
    """
    with _LOADING:
        return _load()


@functools.lru_cache(maxsize=None)
def _load() -> ctypes.CDLL:
    lib = ctypes.CDLL(str(build.library_path()))
    lib.rc_workspace_size.argtypes = (P,)
    lib.rc_workspace_size.restype = c_int64
    for name, argtypes in KERNELS.items():
        function = getattr(lib, name)
        function.argtypes = argtypes
        function.restype = None
    for name, (argtypes, restype) in CONTROL.items():
        function = getattr(lib, name)
        function.argtypes, function.restype = argtypes, restype
    _check_layout(lib, RcRobot, "rc_robot")
    _check_layout(lib, RcLaw, "rc_law")
    _check_layout(lib, RcFmu, "rc_fmu")
    _check_layout(lib, RcBlock, "rc_block")
    return lib


def function_addresses() -> dict[str, int]:
    """name (without ``rc_``) -> address of every kernel and of ``workspace_size``, for
    compiled code that calls them through the prototypes of ``c/robot.h``."""
    return dict(_addresses())


@functools.lru_cache(maxsize=None)
def _addresses() -> tuple:
    lib = library()
    names = [*KERNELS, "rc_workspace_size"]
    return tuple((name[3:], ctypes.cast(getattr(lib, name), c_void_p).value) for name in names)
