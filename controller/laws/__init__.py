"""The paper's control laws as pure steps over any robot model.

``get(name)`` returns a :class:`~controller.laws.spec.LawSpec`; ``spec.make_params(model,
**gains)`` builds the frozen parameters; :func:`step` runs one step without mutating
anything. The kernels themselves are compiled: C (``controller/native``, what robocosim runs)
and numba (:mod:`controller.laws.kernels`, the reference), equal to the bit.
"""

from __future__ import annotations

import numpy as np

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
    Redundancy,
    Sizes,
    StepResult,
    diag_fields,
    no_projection,
    no_redundancy,
    sizes_of,
)
from controller.laws.catalog import SPECS
from controller.laws.spec import LawSpec

LAWS: dict[str, LawSpec] = {spec.name: spec for spec in SPECS}


def get(name: str) -> LawSpec:
    """The law called ``name``; ``KeyError`` naming the known ones otherwise."""
    try:
        return LAWS[name]
    except KeyError:
        raise KeyError(f"unknown law {name!r}; expected one of {sorted(LAWS)}") from None


def step(params, state: Estimates, y, r, h: float, *, backend: str | None = None) -> StepResult:
    """One step of the law whose parameters are ``params``; nothing is mutated.

    Parameters
    ----------
    params : NamedTuple
        A law's parameters (``spec.make_params(model, ...)``).
    state : Estimates
        ahat_d and ahat_k at t_k.
    y : (2n + nx + m,) array_like
        [q (rad), qd (rad/s), x (m; then a unit quaternion), xd (m/s; then rad/s)] at t_k.
    r : (nx + 2m,) array_like
        [x_d, xd_d, xdd_d] at t_k.
    h : float
        Sampling period (s).
    backend : {"native", "numba"}, optional
        The C kernels (default) or the numba reference.

    A non-finite entry in ``state``, ``y`` or ``r`` is not computed with: the result has
    status NONFINITE, a NaN command and diagnostics, and the estimates unchanged.
    """
    from controller.laws.backend import law_step

    sz = sizes_of(params.robot)
    theta = state.pack()
    y = np.ascontiguousarray(y, dtype=float)
    r = np.ascontiguousarray(r, dtype=float)
    if y.shape != (sz.ny,) or r.shape != (sz.nr,):
        raise ValueError(f"y has {y.size} entries and r {r.size}; expected {sz.ny} and {sz.nr}"
                         f" for {sz.n} joints and {sz.m} task components")
    u, theta_next, diag = np.empty(sz.n), np.empty_like(theta), np.empty(sz.ndiag)
    if not (np.isfinite(theta).all() and np.isfinite(y).all() and np.isfinite(r).all()):
        u[:], diag[:] = np.nan, np.nan
        diag[-1] = 0
        return StepResult(u, state, Diagnostics(diag[:sz.m], diag[sz.m:2 * sz.m],
                                                diag[2 * sz.m:2 * sz.m + sz.n],
                                                float(diag[2 * sz.m + sz.n]), 0), NONFINITE)
    status = law_step(params, theta, y, r, float(h), u, theta_next, diag, backend=backend)
    p_d = len(state.ahat_d)
    m, n = sz.m, sz.n
    return StepResult(
        u,
        Estimates(theta_next[:p_d], theta_next[p_d:]),
        Diagnostics(diag[:m], diag[m:2 * m], diag[2 * m:2 * m + n], float(diag[2 * m + n]),
                    int(diag[2 * m + n + 1])),
        int(status),
    )


__all__ = [
    "LAWS", "get", "step", "diag_fields", "LawSpec", "Estimates", "StepResult",
    "Diagnostics", "Projection", "Redundancy", "no_projection", "no_redundancy", "OK",
    "NONFINITE", "SINGULAR", "STATUS_NAMES", "PROJECTED_BOX", "PROJECTED_DET", "Sizes",
    "sizes_of",
]
