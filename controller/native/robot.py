"""A derived robot's kernels in C: :class:`NativeRobot`, the twin of
:mod:`controller.robots.kernels` (equal to the bit), without numba.

``NativeRobot(data)`` builds the C struct of a RobotData (checked once,
:mod:`controller.native.robotdata`) and a workspace; each method checks its inputs (shape,
real and finite values), calls one C kernel and returns new numpy arrays. To keep a call
cheap, inputs are copied into buffers whose addresses are known in advance and outputs are
computed into such buffers, then copied out; a lock makes one robot safe to share between
threads (the kernels run without the GIL).

Compiled code calls the kernels itself: :attr:`NativeRobot.handle` is the address of the
``rc_robot`` (valid while the NativeRobot lives), :attr:`NativeRobot.functions` the kernels'
addresses (prototypes in ``controller/native/c/robot.h``, include folder
:data:`controller.native.build.SOURCE_DIR`), and :attr:`NativeRobot.workspace_size` the
doubles of workspace each calling thread brings.
"""

from __future__ import annotations

import ctypes
import math
import threading
from typing import NamedTuple

import numpy as np

from controller.native.library import function_addresses, library
from controller.native.robotdata import to_struct


class NativeInputError(ValueError):
    """An input of a kernel has the wrong shape, is not real numbers or is not finite."""


#: kernel -> (inputs (name, shape), outputs' shapes, where the gravity flag goes (index into
#: the C arguments after the robot, or None), whether it takes the workspace). Shapes name
#: the robot's sizes: n, m, m_pos, x (m_pos + 4 orient), pk, pd, nf, ns, nb, L1 (L + 1),
#: phys (n_physical).
SIGNATURES = {
    "poses": ((("q", "n"),), (("nf", 3, 3), ("nf", 3), ("ns", 3), ("nf", "L1", 3)),
              None, False),
    "angular_velocities": ((("a", ("nf", 3)), ("v", "n")), (("nf", 3),), None, False),
    "velocities": ((("q", "n"), ("S", ("ns", 3)), ("W", ("nf", 3)), ("v", "n")),
                   (("nf", "L1", 3),), None, False),
    "fkine": ((("q", "n"), ("a_k", "pk")), (("m_pos",),), None, True),
    "orientation": ((("q", "n"),), ((3, 3),), None, True),
    "jacobian": ((("q", "n"), ("a_k", "pk")), (("m", "n"),), None, True),
    "jacobian_dot": ((("q", "n"), ("qd", "n"), ("a_k", "pk")), (("m", "n"),), None, True),
    "Y_k": ((("q", "n"), ("xi", "n")), (("m", "pk"),), None, True),
    "accelerations": ((("q", "n"), ("qd", "n"), ("z", "n"), ("zd", "n"), ("a", ("nf", 3)),
                       ("S", ("ns", 3)), ("W1", ("nf", 3)), ("W2", ("nf", 3))),
                      (("nf", 3), ("nf", "L1", 3)), 8, False),
    "regressor": ((("q", "n"), ("qd", "n"), ("z", "n"), ("zd", "n")), (("n", "pd"),), 4,
                  True),
    "Y_d": ((("q", "n"), ("qd", "n"), ("z", "n"), ("zd", "n")), (("n", "pd"),), None, True),
    "inertia": ((("q", "n"), ("a_d", "pd")), (("n", "n"),), None, True),
    "coriolis": ((("q", "n"), ("qd", "n"), ("a_d", "pd")), (("n", "n"),), None, True),
    "gravity": ((("q", "n"), ("a_d", "pd")), (("n",),), None, True),
    "body_parameters": ((("physical", "phys"),), (("nb", 10),), None, False),
    "mu_values": ((("physical", "phys"),), (("L1",),), None, False),
    "rnea": ((("mu", "L1"), ("body", ("nb", 10)), ("q", "n"), ("v", "n"), ("qdd", "n")),
             (("n",),), 5, True),
    "mass_matrix": ((("mu", "L1"), ("body", ("nb", 10)), ("q", "n")), (("n", "n"),), None,
                    True),
    "bias": ((("mu", "L1"), ("body", ("nb", 10)), ("q", "n"), ("qd", "n")), (("n",),), None,
             True),
    "sensor": ((("mu", "L1"), ("q", "n"), ("qd", "n")), (("x",), ("m",)), None, True),
}


def _real_array(value, name: str) -> np.ndarray:
    if type(value) is not np.ndarray:
        try:
            value = np.asarray(value)
        except (TypeError, ValueError) as exc:
            raise NativeInputError(f"{name}: expected an array of numbers ({exc})") from None
    if value.dtype.kind not in "fiu":
        raise NativeInputError(f"{name}: expected real numbers, got dtype {value.dtype}")
    return value


class _Call(NamedTuple):
    """One kernel's C function and buffers: the inputs' views of one staging array, the
    outputs, and the C arguments after the robot (addresses; the flag's place is None)."""

    function: object
    staging: np.ndarray
    inputs: tuple
    outputs: tuple
    arguments: tuple
    flag: int | None


def _shape(spec, sizes: dict) -> tuple:
    spec = spec if isinstance(spec, tuple) else (spec,)
    return tuple(sizes[s] if isinstance(s, str) else s for s in spec)


def _make_call(lib, name: str, sizes: dict, handle: int, work: int) -> _Call:
    inputs, outputs, flag, takes_work = SIGNATURES[name]
    shapes = [_shape(spec, sizes) for _, spec in inputs]
    staging = np.zeros(max(sum(math.prod(s) for s in shapes), 1))
    views, offset = [], 0
    for (input_name, _), shape in zip(inputs, shapes):
        size = math.prod(shape)
        views.append((staging[offset:offset + size].reshape(shape), shape, input_name))
        offset += size
    out = tuple(np.zeros(_shape(spec, sizes)) for spec in outputs)
    arguments = [handle, *(v.ctypes.data for v, _, _ in views), *(o.ctypes.data for o in out)]
    if flag is not None:
        arguments.insert(1 + flag, None)
    if takes_work:
        arguments.append(work)
    return _Call(getattr(lib, "rc_" + name), staging[:offset], tuple(views), out,
                 tuple(arguments), None if flag is None else 1 + flag)


def _not_finite(call: _Call) -> None:
    """Raise for the first input with a value that is not finite, if there is one."""
    for view, _, name in call.inputs:
        bad = np.flatnonzero(~np.isfinite(view.reshape(-1)))
        if bad.size:
            k = int(bad[0])
            raise NativeInputError(f"{name}: expected finite values, got "
                                   f"{view.reshape(-1)[k]} at flat index {k}")


class NativeRobot:
    """The C kernels of one robot (see the module docstring); the methods are those of
    :mod:`controller.robots.kernels` without the data argument, in the same units.

    Raises
    ------
    controller.native.robotdata.RobotDataError
        The data does not fit together (shape, index, non-finite value).
    robocosim.errors.BuildError
        The C library could not be compiled.
    """

    def __init__(self, data):
        lib = library()
        self._struct, self._arrays = to_struct(data)
        s = self._struct
        self.handle = ctypes.addressof(s)
        self.n, self.m_pos, self.orient, self.L = s.n, s.m_pos, s.orient, s.L
        self.m = s.m_pos + 3 * s.orient
        self.nf, self.ns, self.nb, self.p_k, self.p_d = s.nf, s.ns, s.nb, s.pk, s.pd
        self.n_physical = s.n_physical
        sizes = dict(n=s.n, m=self.m, m_pos=s.m_pos, x=s.m_pos + 4 * s.orient, pk=s.pk,
                     pd=s.pd, nf=s.nf, ns=s.ns, nb=s.nb, L1=s.L + 1, phys=s.n_physical)
        #: doubles of workspace a kernel needs (compiled callers bring their own)
        self.workspace_size = int(lib.rc_workspace_size(self.handle))
        self._work = np.zeros(max(self.workspace_size, 1))
        self._calls = {name: _make_call(lib, name, sizes, self.handle, self._work.ctypes.data)
                       for name in SIGNATURES}
        self._lock = threading.Lock()

    @property
    def functions(self) -> dict[str, int]:
        """Kernel name (``Y_d``, ``jacobian``, ...; ``workspace_size``) -> its address."""
        return function_addresses()

    def _run(self, name: str, values, flag=None):
        call = self._calls[name]
        with self._lock:
            for (view, shape, input_name), value in zip(call.inputs, values):
                if type(value) is not np.ndarray or value.dtype.kind not in "fiu":
                    value = _real_array(value, input_name)
                if value.shape != shape:
                    raise NativeInputError(f"{input_name}: expected shape {shape}, got "
                                           f"{value.shape}")
                view[...] = value
            if not math.isfinite(sum(call.staging.tolist())):
                _not_finite(call)  # else only an overflow of the sum: every value is finite
            arguments = call.arguments
            if call.flag is not None:
                arguments = list(arguments)
                arguments[call.flag] = 1 if flag else 0
            call.function(*arguments)
            if len(call.outputs) == 1:
                return call.outputs[0].copy()
            return tuple(o.copy() for o in call.outputs)

    # -- kinematics -------------------------------------------------------------------------
    def poses(self, q):
        """(R (nf, 3, 3), a (nf, 3), S (ns, 3), P (nf, L + 1, 3)) at q: world rotations,
        world joint axes, world slot directions and the position coefficients of frames."""
        return self._run("poses", (q,))

    def angular_velocities(self, a, v):
        """omega_f (nf, 3), rad/s, for the world joint axes a (nf, 3) and joint rates v."""
        return self._run("angular_velocities", (a, v))

    def velocities(self, q, S, W, v):
        """V (nf, L + 1, 3): the rates of P along v (W: the angular velocities for v)."""
        return self._run("velocities", (q, S, W, v))

    def fkine(self, q, a_k):
        """x = f(q) (m_pos,), m: the task's position components of the tip for a_k."""
        return self._run("fkine", (q, a_k))

    def orientation(self, q):
        """The tip's rotation matrix (3, 3) in the base frame."""
        return self._run("orientation", (q,))

    def jacobian(self, q, a_k):
        """J(q, a_k) (m, n) (eq. 2)."""
        return self._run("jacobian", (q, a_k))

    def jacobian_dot(self, q, qd, a_k):
        """dJ/dt (m, n) along qd at fixed a_k."""
        return self._run("jacobian_dot", (q, qd, a_k))

    def Y_k(self, q, xi):
        """The kinematic regressor (m, p_k): J(q, a_k) xi = Y_k(q, xi) a_k (eq. 3)."""
        return self._run("Y_k", (q, xi))

    # -- dynamics ---------------------------------------------------------------------------
    def accelerations(self, q, qd, z, zd, a, S, W1, W2, gravity):
        """(omegad (nf, 3), A (nf, L + 1, 3)) of the bilinear recursion."""
        return self._run("accelerations", (q, qd, z, zd, a, S, W1, W2), gravity)

    def regressor(self, q, qd, z, zd, gravity):
        """Y (n, p_d) with Y a_d = M zd + C(q, qd) z (+ g(q) if ``gravity``)."""
        return self._run("regressor", (q, qd, z, zd), gravity)

    def Y_d(self, q, qd, z, zd):
        """Y_d (n, p_d): M(q) zd + C(q, qd) z + g(q) = Y_d a_d (eq. 4)."""
        return self._run("Y_d", (q, qd, z, zd))

    def inertia(self, q, a_d):
        """M(q) (n, n) for the dynamic parameters a_d."""
        return self._run("inertia", (q, a_d))

    def coriolis(self, q, qd, a_d):
        """C(q, qd) (n, n), the Christoffel choice (Property 3)."""
        return self._run("coriolis", (q, qd, a_d))

    def gravity(self, q, a_d):
        """g(q) (n,) for a_d, N.m or N."""
        return self._run("gravity", (q, a_d))

    # -- the plant --------------------------------------------------------------------------
    def body_parameters(self, physical):
        """(nb, 10): each body's (m, h, I_O) from the physical parameter values."""
        return self._run("body_parameters", (physical,))

    def mu_values(self, physical):
        """mu[0..L] (mu[0] = 1) from the physical parameter values."""
        return self._run("mu_values", (physical,))

    def rnea(self, mu, body, q, v, qdd, gravity):
        """tau (n,) = M(q) qdd + C(q, v) v (+ g(q)) for the true parameters (mu, body)."""
        return self._run("rnea", (mu, body, q, v, qdd), gravity)

    def mass_matrix(self, mu, body, q):
        """M(q) (n, n) for the true parameters."""
        return self._run("mass_matrix", (mu, body, q))

    def bias(self, mu, body, q, qd):
        """C(q, qd) qd + g(q) (n,) for the true parameters."""
        return self._run("bias", (mu, body, q, qd))

    def sensor(self, mu, q, qd):
        """(x, xd): the tip's task position (then its quaternion w, x, y, z if the task has
        an orientation) and their rates (then the tip's angular velocity, rad/s)."""
        return self._run("sensor", (mu, q, qd))


def quaternion(R) -> np.ndarray:
    """The unit quaternion (w, x, y, z), w >= 0, of the rotation matrix R (3, 3)."""
    R = _real_array(R, "R")
    if R.shape != (3, 3):
        raise NativeInputError(f"R: expected shape (3, 3), got {R.shape}")
    if not np.isfinite(R).all():
        raise NativeInputError("R: expected finite values")
    R = np.ascontiguousarray(R, dtype=np.float64)
    out = np.empty(4)
    library().rc_quaternion(R.ctypes.data, out.ctypes.data)
    return out
