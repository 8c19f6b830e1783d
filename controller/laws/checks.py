"""Checking a law's gains once, when its parameters are built, with precise messages.

Every function raises ``ValueError`` naming the gain, what was expected and what was
received; scenario loading turns that into an error naming the file and the key.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from controller.laws.base import Projection, no_projection


def _number(name: str, value) -> float:
    if isinstance(value, bool):
        raise ValueError(f"gain {name}: expected a number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"gain {name}: expected a number, got {value!r}") from None
    if not np.isfinite(v):
        raise ValueError(f"gain {name}: expected a finite number, got {v}")
    return v


def positive(name: str, value) -> float:
    """``value`` as a float > 0."""
    v = _number(name, value)
    if not v > 0:
        raise ValueError(f"gain {name}: expected a positive number, got {v:g}")
    return v


def unit_interval(name: str, value) -> float:
    """``value`` as a float in [0, 1]."""
    v = _number(name, value)
    if not 0.0 <= v <= 1.0:
        raise ValueError(f"gain {name}: expected a number in [0, 1], got {v:g}")
    return v


def gain(name: str, value, size: int, *, semi: bool = False) -> np.ndarray:
    """A symmetric positive (semi)definite size x size gain.

    A scalar means that multiple of the identity, a list of ``size`` numbers a diagonal,
    a list of ``size`` rows a full matrix.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"gain {name}: expected a number, {size} numbers or a {size}x{size} "
                         f"matrix, got {value!r}") from None
    if arr.ndim == 0:
        arr = _number(name, value) * np.eye(size)
    elif arr.ndim == 1:
        if arr.shape != (size,):
            raise ValueError(f"gain {name}: expected {size} diagonal entries, got {arr.shape[0]}")
        arr = np.diag(arr)
    elif arr.shape != (size, size):
        raise ValueError(f"gain {name}: expected a {size}x{size} matrix, got shape "
                         f"{'x'.join(map(str, arr.shape))}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"gain {name}: expected finite entries, got {arr.tolist()}")
    if not np.allclose(arr, arr.T, rtol=0, atol=1e-12 * (1 + np.abs(arr).max())):
        raise ValueError(f"gain {name}: expected a symmetric matrix, got {arr.tolist()}")
    smallest = float(np.linalg.eigvalsh(arr).min()) if size else 0.0
    if smallest < 0 or (smallest == 0 and not semi):
        kind = "positive semidefinite" if semi else "positive definite"
        raise ValueError(f"gain {name}: expected a {kind} matrix, smallest eigenvalue {smallest:g}")
    return np.ascontiguousarray(arr)


def projection(model, spec: Mapping | None) -> Projection:
    """A :class:`Projection` from ``{"lower": [...], "upper": [...], "det_floor": f}``.

    ``None`` or an empty mapping disables projection (the paper's setting).
    """
    if not spec:
        return no_projection(model.n_ak)
    if not isinstance(spec, Mapping):
        raise ValueError(f"gain projection: expected a table with lower, upper, det_floor, "
                         f"got {spec!r}")
    unknown = set(spec) - {"lower", "upper", "det_floor"}
    if unknown:
        raise ValueError(f"gain projection: unknown key {sorted(unknown)}; "
                         "expected lower, upper, det_floor")
    bounds = {}
    for key, default in (("lower", -np.inf), ("upper", np.inf)):
        arr = np.asarray(spec.get(key, np.full(model.n_ak, default)), dtype=float)
        if arr.shape != (model.n_ak,):
            raise ValueError(f"gain projection.{key}: expected {model.n_ak} entries, "
                             f"got {arr.size}")
        bounds[key] = arr
    if np.any(bounds["lower"] > bounds["upper"]):
        raise ValueError(f"gain projection: expected lower <= upper, got "
                         f"{bounds['lower'].tolist()} and {bounds['upper'].tolist()}")
    floor = _number("projection.det_floor", spec.get("det_floor", 0.0))
    if floor < 0:
        raise ValueError(f"gain projection.det_floor: expected a number >= 0, got {floor:g}")
    return Projection(True, bounds["lower"], bounds["upper"], floor)
