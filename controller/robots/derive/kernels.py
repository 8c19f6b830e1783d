"""The kernels of a derived model as language-neutral specifications (entries as SymPy).

Each :class:`KernelSpec` is one function of :class:`controller.robots.base.Kernels` (or
``parameters``): its arguments (arrays), its output array's shape and its nonzero entries
as expressions in the arguments (``IndexedBase`` elements) and the joint symbols c_i, s_i,
p_i of :class:`~.frames.Coordinates`, which a printer defines from ``q``. The numba
printer (:mod:`.printing`) and the C printer print the same specifications.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from controller.robots.derive.dynamics import christoffel
from controller.robots.derive.model import DerivedModel

q, qd, z, zd, xi = (sp.IndexedBase(name) for name in ("q", "qd", "z", "zd", "xi"))
a_k, a_d = sp.IndexedBase("a_k"), sp.IndexedBase("a_d")


@dataclass(frozen=True)
class KernelSpec:
    """``out = name(*args)``; ``entries`` maps an index tuple of ``out`` to its expression."""

    name: str
    args: tuple[str, ...]
    out: str
    shape: tuple[int, ...]
    entries: dict[tuple[int, ...], sp.Expr]
    doc: str


def _joint_values(model: DerivedModel) -> dict:
    """p_i -> q[i] (a prismatic joint's travel is q itself)."""
    return {c.p: q[c.index] for c in model.coords.items if c.p is not None}


def _nonzero(entries: dict) -> dict:
    return {k: v for k, v in entries.items() if v != 0}


def specs(model: DerivedModel) -> list[KernelSpec]:
    """The eight kernels (fkine ... gravity) of ``model``."""
    n, m, pk, pd = model.n, len(model.X[0]), len(model.a_k), len(model.a_d)
    co, sub = model.coords, _joint_values(model)
    dX = [[[co.dq(model.X[b][i], j) for j in range(n)] for i in range(m)] for b in range(pk)]
    x = {(i,): sum(a_k[b] * model.X[b][i] for b in range(pk)) for i in range(m)}
    J = {(i, j): co.reduce(sum(a_k[b] * dX[b][i][j] for b in range(pk)))
         for i in range(m) for j in range(n)}
    Jd = {(i, j): co.reduce(sum(co.dq(J[i, j], k) * qd[k] for k in range(n)))
          for i in range(m) for j in range(n)}
    Yk = {(i, b): co.reduce(sum(dX[b][i][j] * xi[j] for j in range(n)))
          for i in range(m) for b in range(pk)}
    qd_symbols = [qd[k] for k in range(n)]
    C = [christoffel(co, Mb, qd_symbols) for Mb in model.M]
    zd_v = sp.Matrix([zd[j] for j in range(n)])
    z_v = sp.Matrix([z[j] for j in range(n)])
    columns = [model.M[b] * zd_v + C[b] * z_v + model.G[b] for b in range(pd)]
    Yd = {(i, b): sp.expand(columns[b][i]) for i in range(n) for b in range(pd)}
    Mq = {(i, j): sp.expand(sum(a_d[b] * model.M[b][i, j] for b in range(pd)))
          for i in range(n) for j in range(n)}
    Cq = {(i, j): sp.expand(sum(a_d[b] * C[b][i, j] for b in range(pd)))
          for i in range(n) for j in range(n)}
    g = {(i,): sp.expand(sum(a_d[b] * model.G[b][i] for b in range(pd))) for i in range(n)}
    table = [
        ("fkine", ("q", "a_k"), "x", (m,), x, "x = f(q) (m) for a_k"),
        ("jacobian", ("q", "a_k"), "J", (m, n), J, "J(q) = df/dq (m/rad), eq. (2)"),
        ("jacobian_dot", ("q", "qd", "a_k"), "Jd", (m, n), Jd,
         "dJ/dt along qd at fixed a_k"),
        ("Y_k", ("q", "xi"), "Y", (m, pk), Yk,
         "J(q) xi = Y_k(q, xi) a_k (Property 1, eq. 3)"),
        ("Y_d", ("q", "qd", "z", "zd"), "Y", (n, pd), Yd,
         "M(q) zd + C(q, qd) z + g(q) = Y_d(q, qd, z, zd) a_d (Property 4, eq. 4)"),
        ("inertia", ("q", "a_d"), "M", (n, n), Mq, "M(q) (kg.m2), symmetric positive definite"),
        ("coriolis", ("q", "qd", "a_d"), "C", (n, n), Cq,
         "C(q, qd), the Christoffel choice: Mdot - 2C is skew-symmetric (Property 3)"),
        ("gravity", ("q", "a_d"), "g", (n,), g, "g(q) = dP/dq (N.m)"),
    ]
    return [KernelSpec(name, args, out, shape,
                       _nonzero({k: sp.expand(v.subs(sub)) for k, v in entries.items()}), doc)
            for name, args, out, shape, entries, doc in table]


def parameter_entries(model: DerivedModel) -> tuple[list[sp.Expr], list[sp.Expr]]:
    """(a_d, a_k) as expressions in the physical parameters (Symbols by name)."""
    return [e.expression for e in model.a_d], [e.expression for e in model.a_k]
