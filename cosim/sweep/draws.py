"""Seeded random variations of scenario keys: the ``[random]`` table of a sweep file.

Each varied key has one distribution::

    {uniform = [lo, hi]}              uniform in [lo, hi], lo <= hi
    {log_uniform = [lo, hi]}          log-uniform in [lo, hi], 0 < lo <= hi
    {normal = [mean, std]}            normal, std >= 0
    {around = c, plus_minus = d}      uniform in [c - d, c + d], d >= 0; without ``around``
                                      the centre is the base scenario's own value of the key
    {choice = [v1, v2, ...]}          one of the values, each equally likely

Bounds are numbers for a scalar key, or two lists of equal length for a vector key
(``uniform = [[lo1, lo2], [hi1, hi2]]``); a single number for ``plus_minus`` applies to every
component of a vector centre.

Draws: key ``k`` draws from its own stream, seeded by ``(seed, crc32(k))``, one draw per
sample in sample order. Adding, removing or reordering other keys therefore leaves the
values of ``k`` unchanged, and two bases share the same draws.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from robocosim.keys import Key, Kind


@dataclass(frozen=True)
class Form(Kind):
    """How one distribution is written (parsed by :func:`parse`, described here)."""

    text: str = ""

    def describe(self, ctx=None) -> str:
        return self.text


#: The distributions of a varied key, ``"KEY" = {FORM = ...}`` (docs/sweep-keys.md).
FORMS = (
    Key("uniform", Form("[lo, hi]"), "uniform in [lo, hi], lo <= hi", default=None,
        default_text="-"),
    Key("log_uniform", Form("[lo, hi]"), "log-uniform in [lo, hi], 0 < lo <= hi",
        default=None, default_text="-"),
    Key("normal", Form("[mean, std]"), "normal, std >= 0", default=None, default_text="-"),
    Key("around", Form("c, with plus_minus = d"), "uniform in [c - d, c + d], d >= 0; "
        "plus_minus alone centres on the base scenario's own value", default=None,
        default_text="the base's value"),
    Key("choice", Form("[v1, v2, ...]"), "one of the values, each equally likely",
        default=None, default_text="-"),
)
KINDS = tuple(k.name for k in FORMS)


@dataclass(frozen=True)
class Distribution:
    """One key's distribution; ``a``, ``b`` are float arrays (``choice``: ``a`` is the list).

    ``size`` is the vector length, or None for a scalar key (``around`` without a centre:
    None until the base's value is known, see :meth:`draw`).
    """

    key: str
    kind: str
    a: Any
    b: Any
    size: int | None

    def _unit(self, seed: int, samples: int, size: int) -> np.ndarray:
        rng = np.random.default_rng([seed, zlib.crc32(self.key.encode("utf-8"))])
        if self.kind == "choice":
            return rng.integers(len(self.a), size=samples)
        if self.kind == "normal":
            return rng.standard_normal((samples, size))
        return rng.random((samples, size))

    def draw(self, seed: int, samples: int, center: Any = None) -> list:
        """``samples`` values of the key (Python floats or lists of floats).

        ``center`` is the base scenario's value, used by ``around`` without a centre.

        Raises
        ------
        ValueError
            The centre does not fit ``plus_minus`` (message names the key).
        """
        if self.kind == "choice":
            return [self.a[i] for i in self._unit(seed, samples, 1)]
        a, b, scalar = self.a, self.b, self.size is None
        if self.kind == "around" and a is None:
            a, scalar = _center(self.key, center, b), not isinstance(center, list)
        size = 1 if scalar else max(np.size(a), np.size(b))
        u = self._unit(seed, samples, size)
        if self.kind == "uniform":
            values = a + (b - a) * u
        elif self.kind == "log_uniform":
            values = np.exp(np.log(a) + (np.log(b) - np.log(a)) * u)
        elif self.kind == "normal":
            values = a + b * u
        else:
            values = a + b * (2.0 * u - 1.0)
        return [float(v[0]) if scalar else [float(x) for x in v] for v in values]


def _center(key: str, center: Any, plus_minus: np.ndarray) -> np.ndarray:
    numbers = center if isinstance(center, list) else [center]
    if not numbers or any(isinstance(v, bool) or not isinstance(v, (int, float))
                          for v in numbers):
        raise ValueError(f"random.{key}: plus_minus without around needs the base's value "
                         f"to be a number or a list of numbers, got {center!r}")
    if plus_minus.size not in (1, len(numbers)):
        raise ValueError(f"random.{key}: plus_minus has {plus_minus.size} values, the base's "
                         f"value {center!r} has {len(numbers)}")
    return np.asarray(numbers, dtype=float)


def _numbers(key: str, value: Any, what: str) -> np.ndarray:
    """A number or a list of numbers, as a 1-D float array."""
    items = value if isinstance(value, list) else [value]
    if not items or any(isinstance(v, bool) or not isinstance(v, (int, float))
                        or not math.isfinite(v) for v in items):
        raise ValueError(f"random.{key}: {what}: expected a finite number or a list of "
                         f"them, got {value!r}")
    return np.asarray(items, dtype=float)


def _bounds(key: str, kind: str, value: Any) -> tuple[np.ndarray, np.ndarray, int | None]:
    names = {"normal": "[mean, std]"}.get(kind, "[lo, hi]")
    if not isinstance(value, list) or len(value) != 2:
        raise ValueError(f"random.{key}: {kind}: expected {names} (numbers, or two lists "
                         f"for a vector key), got {value!r}")
    a, b = (_numbers(key, v, kind) for v in value)
    vector = isinstance(value[0], list) or isinstance(value[1], list)
    if vector and not (isinstance(value[0], list) and isinstance(value[1], list)
                       and a.size == b.size):
        raise ValueError(f"random.{key}: {kind}: expected two lists of equal length, "
                         f"got {value!r}")
    if kind == "normal" and np.any(b < 0):
        raise ValueError(f"random.{key}: normal: expected std >= 0, got {value[1]!r}")
    if kind != "normal" and np.any(a > b):
        raise ValueError(f"random.{key}: {kind}: expected lo <= hi, got {value!r}")
    if kind == "log_uniform" and np.any(a <= 0):
        raise ValueError(f"random.{key}: log_uniform: expected 0 < lo, got {value!r}")
    return a, b, (a.size if vector else None)


def _around(key: str, spec: dict) -> Distribution:
    extra = set(spec) - {"around", "plus_minus"}
    if "plus_minus" not in spec or extra:
        raise ValueError(f"random.{key}: expected {{plus_minus = d}} or {{around = c, "
                         f"plus_minus = d}}, got keys {sorted(spec)}")
    d = _numbers(key, spec["plus_minus"], "plus_minus")
    if np.any(d < 0):
        raise ValueError(f"random.{key}: plus_minus: expected >= 0, got {spec['plus_minus']!r}")
    if "around" not in spec:
        return Distribution(key, "around", None, d, None)
    c = _numbers(key, spec["around"], "around")
    if d.size not in (1, c.size) or (d.size > 1 and not isinstance(spec["around"], list)):
        raise ValueError(f"random.{key}: around has {c.size} values, plus_minus {d.size}")
    vector = isinstance(spec["around"], list)
    return Distribution(key, "around", c, d, c.size if vector else None)


def parse(key: str, spec: Any) -> Distribution:
    """The distribution ``spec`` (a TOML inline table) of the key ``key``.

    Raises
    ------
    ValueError
        Naming ``random.<key>`` and what was expected.
    """
    if not isinstance(spec, dict):
        raise ValueError(f"random.{key}: expected a table such as {{uniform = [lo, hi]}}, "
                         f"got {spec!r}")
    if "plus_minus" in spec or "around" in spec:
        return _around(key, spec)
    if len(spec) != 1 or next(iter(spec)) not in KINDS:
        raise ValueError(f"random.{key}: expected exactly one of {list(KINDS)} "
                         f"(around with plus_minus), got keys {sorted(spec)}")
    kind, value = next(iter(spec.items()))
    if kind == "choice":
        if not isinstance(value, list) or not value:
            raise ValueError(f"random.{key}: choice: expected a non-empty list, got {value!r}")
        return Distribution(key, "choice", list(value), None, None)
    a, b, size = _bounds(key, kind, value)
    return Distribution(key, kind, a, b, size)
