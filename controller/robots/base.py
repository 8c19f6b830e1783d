"""The robot-model interface the control laws are written against.

A robot model supplies the structure the paper assumes known (Sec. II): the forward
kinematics f, the Jacobian J and its time derivative, the kinematic regressor Y_k of
Property 1, the dynamic regressor Y_d of Property 4, and M, C, g, each as a function of the
joint state and of a parameter vector (a_k for kinematics, a_d for dynamics). The laws call
the generic functions below with a robot *token* as first argument; the token's type selects
the robot's kernels when a law is compiled, so a law never names the robot it drives and a
second robot is one new module that calls :func:`register`.

The generic functions work from plain Python too (tests, the plant twin, the analysis):
``jacobian(model.token, q, a_k)``.

Shapes, with n joints (= task dimension), p_k kinematic and p_d dynamic parameters:
q, qd, xi, z, zd: (n,); a_k: (p_k,); a_d: (p_d,); f: (n,); J, dJ/dt, M, C: (n, n);
g: (n,); Y_k: (n, p_k); Y_d: (n, p_d). SI units: rad, rad/s, m, kg, N.m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, NamedTuple

import numpy as np
from numba.core import types
from numba.extending import overload

__all__ = [
    "Kernels",
    "RobotModel",
    "register",
    "fkine",
    "jacobian",
    "jacobian_dot",
    "Y_k",
    "Y_d",
    "inertia",
    "coriolis",
    "gravity",
]


class Kernels(NamedTuple):
    """A robot's compiled kernels (each a ``controller._jit.jit`` function).

    fkine(q, a_k) -> x; jacobian(q, a_k) -> J; jacobian_dot(q, qd, a_k) -> dJ/dt at fixed
    a_k; Y_k(q, xi) with J(q) xi = Y_k(q, xi) a_k (eq. 3); Y_d(q, qd, z, zd) with
    M zd + C z + g = Y_d a_d (eq. 4); inertia(q, a_d) -> M; coriolis(q, qd, a_d) -> C with
    Mdot - 2C skew-symmetric; gravity(q, a_d) -> g.
    """

    fkine: Callable
    jacobian: Callable
    jacobian_dot: Callable
    Y_k: Callable
    Y_d: Callable
    inertia: Callable
    coriolis: Callable
    gravity: Callable


_REGISTRY: dict[type, Kernels] = {}


def register(token_type: type, kernels: Kernels) -> None:
    """Make the generic functions dispatch on ``token_type`` to ``kernels``."""
    if not (isinstance(token_type, type) and issubclass(token_type, tuple)):
        raise TypeError(f"a robot token type must be a NamedTuple class, got {token_type!r}")
    _REGISTRY[token_type] = kernels


def _kernels_of(token) -> Kernels:
    try:
        return _REGISTRY[type(token)]
    except KeyError:
        raise TypeError(
            f"no robot model is registered for a token of type {type(token).__name__}; "
            f"registered: {sorted(t.__name__ for t in _REGISTRY)}"
        ) from None


def _generic(name: str):
    """Build the generic function ``name`` and its compile-time dispatch for numba."""

    def generic(robot, *args):
        return getattr(_kernels_of(robot), name)(*args)

    generic.__name__ = generic.__qualname__ = name
    generic.__doc__ = f"``{name}`` of the robot whose token is ``robot`` (see :class:`Kernels`)."

    @overload(generic)
    def _dispatch(robot, *args):
        if isinstance(robot, types.BaseNamedTuple) and robot.instance_class in _REGISTRY:
            impl = getattr(_REGISTRY[robot.instance_class], name)

            def call(robot, *args):
                return impl(*args)

            return call
        return None

    return generic


fkine = _generic("fkine")
jacobian = _generic("jacobian")
jacobian_dot = _generic("jacobian_dot")
Y_k = _generic("Y_k")
Y_d = _generic("Y_d")
inertia = _generic("inertia")
coriolis = _generic("coriolis")
gravity = _generic("gravity")


@dataclass(frozen=True)
class RobotModel:
    """What a robot model is, beyond its kernels.

    Parameters
    ----------
    name : str
        Identifier used in scenarios (``robot = "planar2r_tool"``).
    token : NamedTuple
        The value passed as first argument to the generic kernels.
    joint_names, task_names, ak_names, ad_names : tuple of str
        Names of q, x, a_k and a_d components, for reports and scenario keys.
    physical_defaults : mapping
        Default physical parameters (SI), the keys :attr:`parameters` accepts.
    parameters : callable
        ``parameters(physical) -> (a_d, a_k)``: the true parameter vectors for the given
        physical parameters (missing keys take their defaults).
    folder : str, optional
        The derived folder the model was loaded from (``model.toml``, ``kernels.py``, ...).
    joint_kinds : tuple of str, optional
        "revolute" (continuous joints included) or "prismatic" for each joint; empty means
        all revolute. A prismatic joint's q is in m, its qd in m/s, its tau in N.
    """

    name: str
    token: tuple
    joint_names: tuple[str, ...]
    task_names: tuple[str, ...]
    ak_names: tuple[str, ...]
    ad_names: tuple[str, ...]
    physical_defaults: Mapping[str, float] = field(repr=False)
    parameters: Callable[[Mapping[str, float]], tuple[np.ndarray, np.ndarray]] = field(
        repr=False
    )
    folder: str | None = None
    joint_kinds: tuple[str, ...] = ()

    def joint_kind(self, i: int) -> str:
        return self.joint_kinds[i] if self.joint_kinds else "revolute"

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def n_ak(self) -> int:
        return len(self.ak_names)

    @property
    def n_ad(self) -> int:
        return len(self.ad_names)

    def true_parameters(self, physical: Mapping[str, float] | None = None):
        """(a_d, a_k) for ``physical`` (defaults where a key is missing)."""
        unknown = set(physical or {}) - set(self.physical_defaults)
        if unknown:
            raise KeyError(
                f"robot {self.name!r} has no physical parameter {sorted(unknown)}; "
                f"expected some of {sorted(self.physical_defaults)}"
            )
        return self.parameters({**self.physical_defaults, **(physical or {})})
