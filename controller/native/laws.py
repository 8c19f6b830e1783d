"""The six laws in C from Python: :func:`law_step`, the twin of
:func:`controller.laws.kernels.law_step` (equal to the bit), without numba.

A law's parameters (``spec.make_params(model, ...)``, a NamedTuple of
:mod:`controller.laws.catalog`, known here by its module and name: this package imports
nothing of :mod:`controller.laws`, which calls it) become the C structs ``rc_law`` and
``rc_robot`` once:
:class:`NativeLaw` checks every field (its shape against the robot's sizes, finite values)
and keeps the arrays the structs point into. :func:`law_step` caches one NativeLaw per
parameters object (by identity; the cache holds the object, so its identity is not reused
while cached). The arrays of the parameters are read where they are, as the numba kernels
read them: a parameters object is frozen, and its arrays are not to be modified.

Each call checks its inputs (shapes, real and finite values), copies them into buffers of
its own, and writes the outputs into the caller's float64 arrays. A lock makes one NativeLaw
safe to share between threads (the C runs without the GIL).

Compiled code calls the laws itself: :attr:`NativeLaw.robot_handle` and
:attr:`NativeLaw.law_handle` are the addresses of the structs (valid while the NativeLaw
lives), :attr:`NativeLaw.workspace_size` the doubles of workspace each calling thread
brings; the prototypes are in ``controller/native/c/laws.h``.
"""

from __future__ import annotations

import collections
import ctypes
import math
import threading

import numpy as np

from controller.native.library import RcLaw, library
from controller.native.robot import NativeInputError, _real_array
from controller.native.robotdata import to_struct

#: The module of the parameter types with a C law (controller/laws/catalog.py).
CATALOG = "controller.laws.catalog"
#: Their names -> (the law's code in c/laws.h, its C function).
LAWS = {
    "Controller1": (0, "rc_controller1"),
    "Controller2": (1, "rc_controller2"),
    "EstimatedInertia": (2, "rc_estimated_inertia"),
    "TransposeJacobian": (3, "rc_transpose_jacobian"),
    "VelocityController1": (4, "rc_velocity_controller1"),
    "VelocityController2": (5, "rc_velocity_controller2"),
}
#: controller.laws.base.Redundancy.posture: c/laws.h's RC_NULL_DAMPING, RC_NULL_POSTURE.
NULL_DAMPING, NULL_POSTURE = 0, 1


def law_of(params) -> tuple[int, str] | None:
    """(code, C function) of the law whose parameters are ``params``, or None."""
    kind = type(params)
    return LAWS.get(kind.__name__) if kind.__module__ == CATALOG else None
#: How many parameters objects :func:`law_step` keeps converted.
CACHED = 32


class UnknownLawError(TypeError):
    """The parameters are not of a law that has a C implementation."""


class LawParametersError(ValueError):
    """A field of a law's parameters does not fit its robot (shape) or is not finite."""


def _fail(params, field: str, message: str):
    raise LawParametersError(f"{type(params).__name__}.{field}: {message}")


def _matrix(params, field: str, value, shape: tuple, *, infinite_ok: bool = False):
    """``value`` as a C-contiguous float64 array of ``shape`` (the same array when it is
    one already), every entry finite (or, with ``infinite_ok``, not nan)."""
    try:
        array = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        _fail(params, field, f"expected an array of numbers ({exc})")
    if array.shape != shape:
        _fail(params, field, f"expected shape {shape}, got {array.shape}")
    bad = np.isnan(array) if infinite_ok else ~np.isfinite(array)
    if bad.any():
        _fail(params, field, f"expected {'numbers' if infinite_ok else 'finite values'}, got "
                             f"{array.reshape(-1)[int(np.flatnonzero(bad)[0])]}")
    return array


def _number(params, field: str, value) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                     np.floating)):
        _fail(params, field, f"expected a number, got {value!r}")
    if not math.isfinite(value):
        _fail(params, field, f"expected a finite number, got {value!r}")
    return float(value)


class NativeLaw:
    """One law's parameters as C structs, with a workspace (see the module docstring).

    Raises
    ------
    UnknownLawError
        ``params`` is not of a law of :mod:`controller.laws.catalog`.
    LawParametersError
        A gain, the projection or the null-space term does not fit the robot.
    controller.native.robotdata.RobotDataError
        The robot's data does not fit together.
    robocosim.errors.BuildError
        The C library could not be compiled.
    """

    def __init__(self, params):
        law = law_of(params)
        if law is None:
            raise UnknownLawError(
                f"law parameters of type {type(params).__name__} have no C law; expected one "
                f"of {', '.join(LAWS)} of {CATALOG} (a law of your own runs on its numba "
                "kernel: backend 'numba')")
        lib = library()
        code, function = law
        self.params = params
        self.robot, self._robot_arrays = to_struct(params.robot)
        s = self.robot
        self.n, self.m_pos, self.orient, self.p_k = s.n, s.m_pos, s.orient, s.pk
        self.m, self.nx = s.m_pos + 3 * s.orient, s.m_pos + 4 * s.orient
        torque = hasattr(params, "Gamma_d")
        self.p_d = s.pd if torque else 0
        self.n_theta = self.p_d + s.pk
        self.ny, self.nr = 2 * s.n + self.nx + self.m, self.nx + 2 * self.m
        self.ndiag = 2 * self.m + s.n + 2
        self.law = self._struct(params, code)
        self.robot_handle = ctypes.addressof(self.robot)
        self.law_handle = ctypes.addressof(self.law)
        #: doubles of workspace a law step needs (compiled callers bring their own)
        self.workspace_size = int(lib.rc_law_workspace_size(self.robot_handle))
        self._work = np.zeros(max(self.workspace_size, 1))
        self._function = getattr(lib, function)
        self._staging = np.zeros(self.n_theta + self.ny + self.nr)
        cut = np.cumsum([self.n_theta, self.ny])
        self._inputs = tuple(zip(np.split(self._staging, cut),
                                 ((self.n_theta,), (self.ny,), (self.nr,)),
                                 ("theta", "y", "r")))
        self._outputs = tuple((np.zeros(size), (size,), name) for size, name in
                              ((self.n, "u"), (self.n_theta, "theta_next"),
                               (self.ndiag, "diag")))
        self._input_addresses = tuple(view.ctypes.data for view, _, _ in self._inputs)
        self._work_address = self._work.ctypes.data
        self._addresses: collections.OrderedDict = collections.OrderedDict()
        self._lock = threading.Lock()

    def _struct(self, params, code: int) -> RcLaw:
        n, m, pk = self.n, self.m, self.p_k
        keep = {}
        law = RcLaw(law=code, p_d=self.p_d)
        task_space_K = code == LAWS["TransposeJacobian"][0]
        for field, shape in (("K", (m, m) if task_space_K else (n, n)), ("K_null", (n, n)),
                             ("Gamma_d", (self.p_d, self.p_d)), ("Gamma_k", (pk, pk))):
            if field in params._fields:
                keep[field] = _matrix(params, field, getattr(params, field), shape)
                setattr(law, field, keep[field].ctypes.data)
        for field in ("lambda_c", "alpha", "beta"):
            if field in params._fields:
                setattr(law, field, _number(params, field, getattr(params, field)))
        proj = params.projection
        law.projection = 1 if proj.enabled else 0
        for side in ("lower", "upper"):
            keep[side] = _matrix(params, f"projection.{side}", getattr(proj, side), (pk,),
                                 infinite_ok=True)
            setattr(law, side, keep[side].ctypes.data)
        law.det_floor = _number(params, "projection.det_floor", proj.det_floor)
        red = params.null_space
        if red.posture not in (NULL_DAMPING, NULL_POSTURE):
            _fail(params, "null_space.posture", f"expected {NULL_DAMPING} (damping) or "
                                                f"{NULL_POSTURE} (posture), got {red.posture!r}")
        law.posture = int(red.posture)
        keep["q_posture"] = _matrix(params, "null_space.q_posture", red.q_posture, (n,))
        law.q_posture = keep["q_posture"].ctypes.data
        for field in ("k_null", "floor", "damping"):
            setattr(law, field, _number(params, f"null_space.{field}", getattr(red, field)))
        self._law_arrays = keep
        return law

    def _address(self, array: np.ndarray) -> int:
        """The address of ``array``'s data, remembered for the last few arrays (holding them:
        an array kept alive keeps its identity and its data)."""
        entry = self._addresses.get(id(array))
        if entry is None or entry[0] is not array:
            entry = (array, array.ctypes.data)
            self._addresses[id(array)] = entry
            if len(self._addresses) > 3 * len(self._outputs):
                self._addresses.popitem(last=False)
        return entry[1]

    def _output(self, value, k: int):
        """(the address to write output k at, the array to copy it into afterwards or None)."""
        buffer, shape, name = self._outputs[k]
        if (type(value) is np.ndarray and value.dtype == np.float64 and value.shape == shape
                and value.flags.writeable):
            if value.flags.c_contiguous:
                return self._address(value), None
            return self._address(buffer), value
        got = (f"shape {value.shape}, dtype {value.dtype}" if isinstance(value, np.ndarray)
               else type(value).__name__)
        raise NativeInputError(f"{name}: expected a writeable float64 array of shape {shape}, "
                               f"got {got}")

    def _stage(self, values) -> None:
        for (view, shape, name), value in zip(self._inputs, values):
            if type(value) is not np.ndarray or value.dtype.kind not in "fiu":
                value = _real_array(value, name)
            if value.shape != shape:
                raise NativeInputError(f"{name}: expected shape {shape}, got {value.shape}")
            view[...] = value
        if not math.isfinite(sum(self._staging.tolist())):
            for view, _, name in self._inputs:  # else only an overflow of the sum
                bad = np.flatnonzero(~np.isfinite(view))
                if bad.size:
                    raise NativeInputError(f"{name}: expected finite values, got "
                                           f"{view[int(bad[0])]} at index {int(bad[0])}")

    def step(self, theta, y, r, h, u, theta_next, diag) -> int:
        """One law step (the signature of ``controller.laws.kernels.law_step`` after the
        parameters): writes u (n,), theta_next (p,) and diag (2m + n + 2,); returns the
        status (0 ok, 1 non-finite, 2 near-singular J_hat).

        Raises
        ------
        NativeInputError
            An input has the wrong shape or is not real and finite, ``h`` is not a positive
            finite number, or an output is not a writeable float64 array of its shape.
        """
        if isinstance(h, (bool, np.bool_)) or not isinstance(h, (int, float, np.integer,
                                                                 np.floating)) \
                or not (math.isfinite(h) and h > 0):
            raise NativeInputError(f"h: expected a positive finite number (s), got {h!r}")
        with self._lock:
            self._stage((theta, y, r))
            targets = [self._output(value, k) for k, value in enumerate((u, theta_next, diag))]
            status = self._function(self.robot_handle, self.law_handle,
                                    *self._input_addresses, float(h),
                                    *(address for address, _ in targets), self._work_address)
            for (buffer, _, _), (_, copy_to) in zip(self._outputs, targets):
                if copy_to is not None:
                    copy_to[...] = buffer
        return int(status)


_CACHE: collections.OrderedDict = collections.OrderedDict()
_CACHE_LOCK = threading.Lock()


def native_law(params) -> NativeLaw:
    """The NativeLaw of ``params``, made on first use and cached (see the module docstring)."""
    key = id(params)
    with _CACHE_LOCK:
        entry = _CACHE.get(key)
        if entry is not None and entry.params is params:
            _CACHE.move_to_end(key)
            return entry
    law = NativeLaw(params)
    with _CACHE_LOCK:
        _CACHE[key] = law
        _CACHE.move_to_end(key)
        while len(_CACHE) > CACHED:
            _CACHE.popitem(last=False)
    return law


def law_step(params, theta, y, r, h, u, theta_next, diag) -> int:
    """One step of the law whose parameters are ``params``, in C; the status code.

    The twin of :func:`controller.laws.kernels.law_step` (same arguments, same bits): u
    (n,), theta_next (p,) and diag (2m + n + 2,) are the caller's float64 arrays, written.
    See :meth:`NativeLaw.step` for what is refused.
    """
    return native_law(params).step(theta, y, r, h, u, theta_next, diag)


__all__ = ["NativeLaw", "native_law", "law_step", "law_of", "LAWS", "UnknownLawError",
           "LawParametersError"]
