"""Checking the gains that are not plain numbers: matrices and the projection table.

Each function raises ``ValueError`` saying what was expected and what was received; the
caller (:func:`controller.laws.gains.build`) names the gain.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from controller.laws.base import Projection, no_projection


def matrix(value, size: int, *, semi: bool = False) -> np.ndarray:
    """A symmetric positive (semi)definite size x size gain.

    A scalar means that multiple of the identity, a list of ``size`` numbers a diagonal,
    a list of ``size`` rows a full matrix.
    """
    if isinstance(value, bool):
        raise ValueError(f"expected a number, {size} numbers or a {size}x{size} matrix, "
                         f"got {value!r}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"expected a number, {size} numbers or a {size}x{size} matrix, "
                         f"got {value!r}") from None
    if arr.ndim == 0:
        arr = float(arr) * np.eye(size)
    elif arr.ndim == 1:
        if arr.shape != (size,):
            raise ValueError(f"expected {size} diagonal entries, got {arr.shape[0]}")
        arr = np.diag(arr)
    elif arr.shape != (size, size):
        raise ValueError(f"expected a {size}x{size} matrix, got shape "
                         f"{'x'.join(map(str, arr.shape))}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"expected finite entries, got {arr.tolist()}")
    if not np.allclose(arr, arr.T, rtol=0, atol=1e-12 * (1 + np.abs(arr).max())):
        raise ValueError(f"expected a symmetric matrix, got {arr.tolist()}")
    smallest = float(np.linalg.eigvalsh(arr).min()) if size else 0.0
    if smallest < 0 or (smallest == 0 and not semi):
        kind = "positive semidefinite" if semi else "positive definite"
        raise ValueError(f"expected a {kind} matrix, smallest eigenvalue {smallest:g}")
    return np.ascontiguousarray(arr)


def projection(n_ak: int, spec: Mapping | None) -> Projection:
    """A :class:`Projection` from ``{"lower": [...], "upper": [...], "det_floor": f}``.

    ``None`` or an empty mapping disables projection (the paper's setting).
    """
    if not spec:
        return no_projection(n_ak)
    if not isinstance(spec, Mapping):
        raise ValueError(f"expected a table with lower, upper, det_floor, got {spec!r}")
    unknown = set(spec) - {"lower", "upper", "det_floor"}
    if unknown:
        raise ValueError(f"unknown key {sorted(unknown)}; expected lower, upper, det_floor")
    bounds = {}
    for key, default in (("lower", -np.inf), ("upper", np.inf)):
        try:
            arr = np.asarray(spec.get(key, np.full(n_ak, default)), dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{key}: expected {n_ak} numbers, got {spec[key]!r}") from None
        if arr.shape != (n_ak,):
            raise ValueError(f"{key}: expected {n_ak} entries, got {arr.size}")
        bounds[key] = arr
    if np.any(bounds["lower"] > bounds["upper"]):
        raise ValueError(f"expected lower <= upper, got {bounds['lower'].tolist()} and "
                         f"{bounds['upper'].tolist()}")
    floor = spec.get("det_floor", 0.0)
    if isinstance(floor, bool) or not isinstance(floor, (int, float)) or not floor >= 0 \
            or not np.isfinite(floor):
        raise ValueError(f"det_floor: expected a finite number >= 0, got {floor!r}")
    return Projection(True, bounds["lower"], bounds["upper"], float(floor))
