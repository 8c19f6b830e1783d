"""Checking the gains that are not plain numbers: matrices and the projection table.

Each function raises ``ValueError`` saying what was expected and what was received; the
caller (:func:`controller.laws.gains.build`) names the gain.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from controller.laws.base import (
    NULL_DAMPING, NULL_POSTURE, Projection, Redundancy, no_projection, no_redundancy,
)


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


NULL_KINDS = {"damping": NULL_DAMPING, "posture": NULL_POSTURE}
_NULL_KEYS = {"kind", "gain", "posture", "floor", "damping"}


def _positive(spec: Mapping, key: str, default, *, zero_ok: bool = False) -> float:
    value = spec.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) \
            or not (value >= 0 if zero_ok else value > 0):
        bound = ">= 0" if zero_ok else "> 0"
        raise ValueError(f"{key}: expected a finite number {bound}, got {value!r}")
    return float(value)


def redundancy(n: int, m: int, spec: Mapping | None) -> Redundancy:
    """The null-space term of a redundant arm from ``{"kind": "damping"}`` or ``{"kind":
    "posture", "gain": k, "posture": [n angles]}``, with optional ``floor`` and ``damping``
    of the pseudo-inverse (:class:`~controller.laws.base.Redundancy`).

    Required when m < n (ValueError saying so), refused when m == n.
    """
    if spec is None:
        if m < n:
            raise ValueError(f"the arm is redundant ({n} joints, {m} task components): "
                             "expected a null-space term, {kind = \"damping\"} or {kind = "
                             "\"posture\", gain = ..., posture = [...]}")
        return no_redundancy(n)
    if m == n:
        raise ValueError(f"the arm is not redundant ({n} joints, {m} task components); "
                         "expected no null-space term")
    if not isinstance(spec, Mapping):
        raise ValueError(f"expected a table {{kind = ...}}, got {spec!r}")
    unknown = set(spec) - _NULL_KEYS
    if unknown:
        raise ValueError(f"unknown key {sorted(unknown)}; expected some of "
                         f"{sorted(_NULL_KEYS)}")
    kind = spec.get("kind")
    if kind not in NULL_KINDS:
        raise ValueError(f"kind: expected one of {sorted(NULL_KINDS)}, got {kind!r}")
    floor = _positive(spec, "floor", 0.01)
    if not floor < 1.0:
        raise ValueError(f"floor: expected a number in (0, 1), got {floor!r}")
    damping = _positive(spec, "damping", 0.05, zero_ok=True)
    if kind == "damping":
        extra = set(spec) & {"gain", "posture"}
        if extra:
            raise ValueError(f"{sorted(extra)}: only for kind = \"posture\"")
        return Redundancy(1, NULL_DAMPING, 0.0, np.zeros(n), floor, damping)
    gain = _positive(spec, "gain", None)
    try:
        posture = np.asarray(spec.get("posture"), dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"posture: expected {n} numbers (rad or m), got "
                         f"{spec.get('posture')!r}") from None
    if posture.shape != (n,) or not np.all(np.isfinite(posture)):
        raise ValueError(f"posture: expected {n} finite numbers (rad or m), got "
                         f"{spec.get('posture')!r}")
    return Redundancy(1, NULL_POSTURE, gain, np.ascontiguousarray(posture), floor, damping)
