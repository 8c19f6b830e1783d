"""The laws as numba kernels: the readable reference, and the path for a user's own law.

Each kernel has the signature ``kernel(params, theta, y, r, h, u, theta_next, diag) ->
status`` (:mod:`controller.laws.base`); :func:`law_step` runs the one registered for
``type(params)``, from Python and inside other compiled code (the master's reference
cycle). robocosim runs the C twins of these kernels (``controller/native``), held equal to
them to the bit; a law of your own is a kernel here plus a :class:`~controller.laws.spec.
LawSpec` (docs/laws.md).
"""

from __future__ import annotations

from typing import Callable

from numba.core import types
from numba.extending import overload

from controller.laws import catalog
from controller.laws.kernels import (
    controller1, controller2, estimated_inertia, kinematic, transpose_jacobian,
)

_KERNELS: dict[type, Callable] = {}


def register_law(params_type: type, kernel: Callable) -> None:
    """Make :func:`law_step` dispatch on ``params_type`` to ``kernel``."""
    _KERNELS[params_type] = kernel


def law_step(params, theta, y, r, h, u, theta_next, diag):
    """Run the kernel registered for ``type(params)``; return its status code."""
    return _KERNELS[type(params)](params, theta, y, r, h, u, theta_next, diag)


@overload(law_step)
def _law_step_dispatch(params, theta, y, r, h, u, theta_next, diag):
    if isinstance(params, types.BaseNamedTuple) and params.instance_class in _KERNELS:
        kernel = _KERNELS[params.instance_class]

        def call(params, theta, y, r, h, u, theta_next, diag):
            return kernel(params, theta, y, r, h, u, theta_next, diag)

        return call
    return None


register_law(catalog.Controller1, controller1.kernel)
register_law(catalog.Controller2, controller2.kernel)
register_law(catalog.EstimatedInertia, estimated_inertia.kernel)
register_law(catalog.TransposeJacobian, transpose_jacobian.kernel)
register_law(catalog.VelocityController1, kinematic.kernel1)
register_law(catalog.VelocityController2, kinematic.kernel2)

__all__ = ["law_step", "register_law"]
