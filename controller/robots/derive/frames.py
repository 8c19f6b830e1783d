"""Exact rotations and the trigonometric algebra the derivation works in.

A revolute joint's angle q_i enters only through c_i = cos q_i and s_i = sin q_i; a prismatic
joint's travel through p_i = q_i. Every kinematic quantity is then a polynomial in these
symbols (and in the parameters). :meth:`Coordinates.reduce` brings a polynomial to a canonical
form modulo c_i^2 + s_i^2 = 1 (every s_i to the power 0 or 1), so that an identity such as
R^T R = I, or a combination of regressor columns that vanishes, is exactly 0.
:meth:`Coordinates.dq` differentiates along q_i (dc_i = -s_i dq_i, ds_i = c_i dq_i).

Structure is exact where the description allows it: an angle within 1e-12 rad of a multiple
of pi/12 (or of a whole degree) is that multiple of pi, so cos(pi/6) is sqrt(3)/2, and an
axis component within 1e-12 of 0, +-1/2, +-sqrt(2)/2, +-sqrt(3)/2 or +-1 is that number.
Other values stay binary floats (53 bits).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

#: Tolerance (rad, or absolute for an axis component) of the exact forms above.
EXACT_TOLERANCE = 1e-12
_DENOMINATORS = (1, 2, 3, 4, 6, 12, 180)
_AXIS_VALUES = (sp.Integer(0), sp.Rational(1, 2), sp.sqrt(2) / 2, sp.sqrt(3) / 2,
                sp.Integer(1))


def exact_angle(angle: float) -> sp.Expr:
    """``angle`` (rad) as k pi / d when it is one within :data:`EXACT_TOLERANCE`."""
    for d in _DENOMINATORS:
        k = round(angle * d / math.pi)
        if abs(angle - k * math.pi / d) <= EXACT_TOLERANCE:
            return sp.Rational(k, d) * sp.pi
    return sp.Float(angle)


def exact_component(value: float) -> sp.Expr:
    for exact in _AXIS_VALUES:
        if abs(abs(value) - float(exact)) <= EXACT_TOLERANCE:
            return exact if value >= 0 else -exact
    return sp.Float(value)


def skew(v) -> sp.Matrix:
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def axis_rotation(axis, c, s) -> sp.Matrix:
    """Rotation by the angle whose cosine and sine are c and s about the unit ``axis``."""
    k = sp.Matrix(axis)
    return c * sp.eye(3) + s * skew(k) + (1 - c) * (k * k.T)


def rpy_rotation(rpy) -> sp.Matrix:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (exact_angle(float(a)) for a in rpy)
    Rx = sp.Matrix([[1, 0, 0], [0, sp.cos(r), -sp.sin(r)], [0, sp.sin(r), sp.cos(r)]])
    Ry = sp.Matrix([[sp.cos(p), 0, sp.sin(p)], [0, 1, 0], [-sp.sin(p), 0, sp.cos(p)]])
    Rz = sp.Matrix([[sp.cos(y), -sp.sin(y), 0], [sp.sin(y), sp.cos(y), 0], [0, 0, 1]])
    return Rz * Ry * Rx


@dataclass(frozen=True)
class Coordinate:
    """Active joint i: ``kind`` revolute (symbols c, s) or prismatic (symbol p)."""

    index: int
    kind: str
    c: sp.Symbol | None = None
    s: sp.Symbol | None = None
    p: sp.Symbol | None = None


class Coordinates:
    """The symbols of the active joints and the algebra over them."""

    def __init__(self, kinds: list[str]):
        self.items = []
        for i, kind in enumerate(kinds):
            if kind == "prismatic":
                self.items.append(Coordinate(i, kind, p=sp.Symbol(f"p{i}")))
            else:
                self.items.append(Coordinate(i, "revolute", sp.Symbol(f"c{i}"),
                                             sp.Symbol(f"s{i}")))
        self.sines = [c.s for c in self.items if c.s is not None]
        self._cos_of = {c.s: c.c for c in self.items if c.s is not None}

    @property
    def n(self) -> int:
        return len(self.items)

    @property
    def symbols(self) -> list[sp.Symbol]:
        out = []
        for c in self.items:
            out += [c.p] if c.p is not None else [c.c, c.s]
        return out

    def reduce(self, expr) -> sp.Expr:
        """``expr`` expanded, every s_i^k with k >= 2 replaced by s_i^(k%2) (1 - c_i^2)^(k//2)."""
        expr = sp.expand(expr)
        if not self.sines or expr.is_number:
            return expr
        poly = sp.Poly(expr, *self.sines)
        if poly.total_degree() <= 1:
            return expr
        out = 0
        for exponents, coefficient in poly.terms():
            term = coefficient
            for s, e in zip(self.sines, exponents):
                term *= s ** (e % 2) * (1 - self._cos_of[s] ** 2) ** (e // 2)
            out += term
        return sp.expand(out)

    def reduce_matrix(self, matrix: sp.Matrix) -> sp.Matrix:
        return matrix.applyfunc(self.reduce)

    def dq(self, expr, i: int) -> sp.Expr:
        """d expr / d q_i, reduced."""
        c = self.items[i]
        if c.p is not None:
            return self.reduce(sp.diff(expr, c.p))
        return self.reduce(-c.s * sp.diff(expr, c.c) + c.c * sp.diff(expr, c.s))

    def values(self, q) -> dict:
        """Numeric values of the symbols at the joint positions ``q`` (rad or m)."""
        out = {}
        for c, v in zip(self.items, q):
            if c.p is not None:
                out[c.p] = v
            else:
                out[c.c], out[c.s] = math.cos(v), math.sin(v)
        return out
