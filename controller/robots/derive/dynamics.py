"""The Lagrangian of the chain with its body parameters entering linearly (paper Sec. II).

Each moving link k is a rigid body with, in its own frame, the body parameters

    m,   h = m c (first moment),   I_O = R_in I_c R_in^T + m (c.c 1 - c c^T)

(I_O the inertia about the frame's origin, I_c the description's inertia about the centre
of mass c, R_in its frame's rotation). With v = J_v qd and omega = J_omega qd its kinetic
energy is T_k = 1/2 m v.v + v.(omega x h) + 1/2 omega.I_O omega, so

    M = sum_k [ m J_v^T J_v - J_v^T S(h) J_omega + J_omega^T S(h) J_v + J_omega^T I_O J_omega ]

and its potential energy is V_k = -g0.(m p_0k + R_0k h), so g(q) = dV/dq with
V = sum_k V_k. Both are linear in the body parameters, but J_v and p_0k are linear in the
kinematic parameters (lengths), which are symbols too: every entry of M and g is a
polynomial in the physical parameters. :func:`raw_terms` collects it by monomial (m2*l1**2,
hx_link2*l1, Izz_link1, ...): each monomial is one raw dynamic parameter, whose part of M
and g is free of parameters. The Christoffel C(q, qd) of each part follows from its M
(:func:`christoffel`), so M zd + C z + g is the same sum of monomials.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from controller.robots.derive.frames import Coordinates, rpy_rotation, skew
from controller.robots.derive.kinematics import slot_vector
from controller.robots.description import Chain

BODY_PARAMETERS = ("m", "hx", "hy", "hz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz")
_INERTIA_INDEX = {"Ixx": (0, 0), "Ixy": (0, 1), "Ixz": (0, 2), "Iyy": (1, 1), "Iyz": (1, 2),
                  "Izz": (2, 2)}


@dataclass(frozen=True)
class Body:
    """A moving link's body-parameter symbols (those not structurally 0) and their
    expressions in the physical parameters."""

    link: str
    symbols: dict[str, sp.Symbol]
    physical: dict[sp.Symbol, sp.Expr]

    def matrix_I(self) -> sp.Matrix:
        I = sp.zeros(3, 3)
        for name, (a, b) in _INERTIA_INDEX.items():
            if name in self.symbols:
                I[a, b] = I[b, a] = self.symbols[name]
        return I

    def vector_h(self) -> sp.Matrix:
        return sp.Matrix([self.symbols.get(k, 0) for k in ("hx", "hy", "hz")])


def bodies(chain: Chain, moving: set[str]) -> list[Body]:
    out = []
    for link in chain.links:
        if link.name not in moving or link.inertial is None:
            continue
        b = link.inertial
        m = sp.Symbol(b.mass)
        c = slot_vector(b.com)
        v = [0 if s is None else sp.Symbol(s) for s in b.inertia]
        Ic = sp.Matrix([[v[0], v[1], v[2]], [v[1], v[3], v[4]], [v[2], v[4], v[5]]])
        R = rpy_rotation(b.rpy)
        IO = sp.expand(R * Ic * R.T + m * ((c.T * c)[0, 0] * sp.eye(3) - c * c.T))
        exprs = {"m": m, "hx": m * c[0], "hy": m * c[1], "hz": m * c[2]}
        exprs.update({k: IO[a, b_] for k, (a, b_) in _INERTIA_INDEX.items()})
        symbols, physical = {}, {}
        for name in BODY_PARAMETERS:
            expr = sp.expand(exprs[name])
            if expr != 0:
                symbols[name] = sp.Symbol(f"{name}_{link.name}")
                physical[symbols[name]] = expr
        out.append(Body(link.name, symbols, physical))
    return out


def inertia_matrix(coords: Coordinates, body: Body, Jv: sp.Matrix, Jw: sp.Matrix):
    """Link k's part of M (see the module docstring), reduced."""
    m = body.symbols.get("m", 0)
    S = skew(body.vector_h())
    M = m * (Jv.T * Jv) - Jv.T * S * Jw + Jw.T * S * Jv + Jw.T * body.matrix_I() * Jw
    return coords.reduce_matrix(M)


def potential_energy(chain: Chain, body: Body, R0: sp.Matrix, p0: sp.Matrix) -> sp.Expr:
    g0 = sp.Matrix([exact_gravity(g) for g in chain.gravity])
    m = body.symbols.get("m", 0)
    return -(g0.T * (m * p0 + R0 * body.vector_h()))[0, 0]


def exact_gravity(value: float) -> sp.Expr:
    """A gravity component: exact when it is a whole or a hundredth (9.81), else a float."""
    hundredths = round(value * 100)
    return sp.Rational(hundredths, 100) if abs(value * 100 - hundredths) < 1e-9 else \
        sp.Float(value)


def raw_terms(coords: Coordinates, M: sp.Matrix, V: sp.Expr, parameters: list[sp.Symbol]):
    """{monomial: (M part, g part)}: M and g = dV/dq split by monomial of ``parameters``."""
    n = coords.n
    g = [coords.dq(V, i) for i in range(n)]
    terms: dict[sp.Expr, tuple[sp.Matrix, sp.Matrix]] = {}

    def part(monomial):
        if monomial not in terms:
            terms[monomial] = (sp.zeros(n, n), sp.zeros(n, 1))
        return terms[monomial]

    for i in range(n):
        for j in range(i, n):
            for monomial, coefficient in _by_monomial(M[i, j], parameters):
                Mm, _ = part(monomial)
                Mm[i, j] = Mm[j, i] = coefficient
        for monomial, coefficient in _by_monomial(g[i], parameters):
            part(monomial)[1][i] = coefficient
    return terms


def _by_monomial(expr, parameters):
    if expr == 0:
        return []
    poly = sp.Poly(expr, *parameters)
    out = []
    for exponents, coefficient in poly.terms():
        monomial = sp.Mul(*[p ** e for p, e in zip(parameters, exponents)])
        out.append((monomial, sp.expand(coefficient)))
    return out


def christoffel(coords: Coordinates, M: sp.Matrix, qd: list[sp.Symbol]) -> sp.Matrix:
    """C(q, qd) with C_ij = sum_k c_ijk qd_k, c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)/2
    (Property 3: Mdot - 2C is skew-symmetric)."""
    n = coords.n
    dM = [M.applyfunc(lambda e, k=k: coords.dq(e, k)) for k in range(n)]
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = coords.reduce(sum(
                sp.Rational(1, 2) * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) * qd[k]
                for k in range(n)))
    return C
