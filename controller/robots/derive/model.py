"""The derived model: what a derivation produces, before any code is printed.

Symbols: the joint coordinates of :class:`~.frames.Coordinates` (c_i, s_i, p_i) and the
physical parameters (by their names). The kinematics are the columns X_b(q) of the task
point, x = f(q) = sum_b a_k[b] X_b(q); the dynamics are, per entry b of a_d, the parts
M_b(q) and g_b(q), so that M(q) = sum_b a_d[b] M_b(q), g = sum_b a_d[b] g_b(q), C the
Christoffel matrix of M (linear in M, so C = sum_b a_d[b] C_b) and

    Y_d(q, qd, z, zd)[:, b] = M_b(q) zd + C_b(q, qd) z + g_b(q)          (Property 4)
    Y_k(q, xi)[:, b] = (dX_b/dq) xi                                      (Property 1)
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from controller.robots.derive.frames import Coordinates
from controller.robots.description import Chain


@dataclass(frozen=True)
class Entry:
    """One entry of a_k or a_d: its name, its expression in the physical parameters and
    its value for the description's parameters."""

    name: str
    expression: sp.Expr
    value: float


@dataclass(frozen=True)
class DerivedModel:
    """See the module docstring. ``basis`` is "derived" or "named" (the description's)."""

    chain: Chain
    coords: Coordinates
    a_k: tuple[Entry, ...]
    a_d: tuple[Entry, ...]
    X: tuple[tuple[sp.Expr, ...], ...]          # per a_k entry: m task components
    M: tuple[sp.Matrix, ...]                    # per a_d entry: n x n
    G: tuple[sp.Matrix, ...]                    # per a_d entry: n x 1
    basis: str
    raw_counts: tuple[int, int]                 # raw kinematic and dynamic parameters

    @property
    def n(self) -> int:
        return self.coords.n

    @property
    def name(self) -> str:
        return self.chain.name
