"""The paper's control laws as pure compiled steps over any robot model.

``get(name)`` returns a :class:`~controller.laws.spec.LawSpec`; ``spec.make_params(model,
**gains)`` builds the frozen parameters; :func:`step` runs one step without mutating
anything; :func:`law_step` is the same kernel on caller-provided output buffers (the
co-simulation master's hot path).
"""

from __future__ import annotations

from controller.laws import (
    controller1,
    controller2,
    estimated_inertia,
    kinematic,
    transpose_jacobian,
)
from controller.laws.base import (
    NONFINITE,
    OK,
    PROJECTED_BOX,
    PROJECTED_DET,
    SINGULAR,
    STATUS_NAMES,
    Diagnostics,
    Estimates,
    Projection,
    StepResult,
    diag_fields,
    law_step,
    no_projection,
    step,
)
from controller.laws.spec import LawSpec

LAWS: dict[str, LawSpec] = {
    spec.name: spec
    for spec in (controller1.SPEC, controller2.SPEC, estimated_inertia.SPEC,
                 transpose_jacobian.SPEC, kinematic.SPEC1, kinematic.SPEC2)
}


def get(name: str) -> LawSpec:
    """The law called ``name``; ``KeyError`` naming the known ones otherwise."""
    try:
        return LAWS[name]
    except KeyError:
        raise KeyError(f"unknown law {name!r}; expected one of {sorted(LAWS)}") from None


__all__ = [
    "LAWS", "get", "step", "law_step", "diag_fields", "LawSpec", "Estimates", "StepResult",
    "Diagnostics", "Projection", "no_projection", "OK", "NONFINITE", "SINGULAR",
    "STATUS_NAMES", "PROJECTED_BOX", "PROJECTED_DET",
]
