"""From a chain to its derived model: kinematics, Lagrangian, linear extraction, base sets.

1. x = f(q) is linear in the kinematic parameters mu_k (:mod:`.kinematics`): x = Y_x(q) mu_k.
   Its minimal set a_k = K_k mu_k comes from Y_x at random q (:mod:`.minimal`). A column of
   Y_x that is constant over q (a base offset) stays in a_k, so that f is the whole forward
   kinematics; its column of Y_k is zero, so a velocity-driven law never adapts it.
2. M and g from the Lagrangian (:mod:`.dynamics`) are split by monomial of the physical
   parameters into raw parameters mu_d with parameter-free parts; the base set
   a_d = K_d mu_d comes from the parts (M's upper triangle and g) at random q: a dependence
   among the columns of Y_d holds iff it holds among their M and g parts, since C is linear
   in M.
3. A basis named by the description replaces a derived one through b = T a (:mod:`.basis`).
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from controller.robots.derive import basis, dynamics, kinematics, minimal
from controller.robots.derive.frames import Coordinates
from controller.robots.derive.model import DerivedModel, Entry
from controller.robots.description import Chain, fail

#: Seeds of the random states (fixed: the same description gives the same model).
SEED_KINEMATICS, SEED_DYNAMICS, SEED_BASIS = 11, 12, 13
NAME_LENGTH = 32


def derive(chain: Chain) -> DerivedModel:
    """The derived model of ``chain`` (see the module docstring)."""
    kinds = ["prismatic" if chain.joint(j).type == "prismatic" else "revolute"
             for j in chain.active]
    coords = Coordinates(kinds)
    joints = kinematics.local_joints(chain, coords)
    poses = kinematics.world_poses(chain, coords, joints)
    X_raw, mu_k = _kinematic_columns(chain, coords, poses)
    B_k, K_k = _reduce(coords, kinds, X_raw, SEED_KINEMATICS)
    a_k_expr = minimal.combine(K_k, mu_k)
    X = [X_raw[b] for b in B_k]
    parts, mu_d, physical_of = _dynamic_parts(chain, coords, joints, poses)
    B_d, K_d = _reduce(coords, kinds, [_flatten(*parts[mu]) for mu in mu_d], SEED_DYNAMICS)
    a_d_expr = [sp.expand(e.subs(physical_of)) for e in minimal.combine(K_d, mu_d)]
    M = [parts[mu_d[b]][0] for b in B_d]
    G = [parts[mu_d[b]][1] for b in B_d]
    values = chain.values
    a_k = _entries(a_k_expr, values, "a_k")
    a_d = _entries(a_d_expr, values, "a_d")
    named = "derived"
    if chain.basis.a_k:
        a_k, X = _named(chain, "a_k", chain.basis.a_k, a_k, X, coords, values)
        named = "named"
    if chain.basis.a_d:
        a_d, (M, G) = _named(chain, "a_d", chain.basis.a_d, a_d, (M, G), coords, values)
        named = "named"
    return DerivedModel(chain, coords, tuple(a_k), tuple(a_d), tuple(tuple(x) for x in X),
                        tuple(M), tuple(G), named, (len(mu_k), len(mu_d)))


def _kinematic_columns(chain: Chain, coords: Coordinates, poses):
    x = kinematics.task_point(chain, poses)
    mu = kinematics.kinematic_symbols(chain)
    if not mu:
        fail(chain.source, f"tip {chain.tip}", "is at the base origin for every q (no "
                                               "translation on its path); expected a chain "
                                               "that moves the tip")
    columns = [[coords.reduce(sp.diff(xi, m)) for xi in x] for m in mu]
    return columns, mu


def _dynamic_parts(chain: Chain, coords: Coordinates, joints, poses):
    jac = kinematics.body_jacobians(chain, coords, joints)
    bodies = dynamics.bodies(chain, set(jac))
    n = coords.n
    M, V = sp.zeros(n, n), sp.Integer(0)
    physical_of = {}
    for body in bodies:
        Jv, Jw = jac[body.link]
        M += dynamics.inertia_matrix(coords, body, Jv, Jw)
        V += dynamics.potential_energy(chain, body, *poses[body.link])
        physical_of.update(body.physical)
    body_symbols = [s for b in bodies for s in b.symbols.values()]
    lengths = [sp.Symbol(p.name) for p in chain.parameters if p.kind in ("length", "scale")]
    parts = dynamics.raw_terms(coords, M, coords.reduce(V), body_symbols + lengths)
    if not parts:
        fail(chain.source, "links", "no moving link has mass; expected inertials")
    mu = list(parts)
    return parts, mu, physical_of


def _flatten(Mpart: sp.Matrix, Gpart: sp.Matrix) -> list[sp.Expr]:
    n = Mpart.shape[0]
    return [Mpart[i, j] for i in range(n) for j in range(i, n)] + list(Gpart)


def _reduce(coords: Coordinates, kinds, columns: list[list[sp.Expr]], seed: int):
    """(B, exact K) of raw columns, each a list of functions of q."""
    rows_per_sample = len(columns[0])
    count = math.ceil(3 * len(columns) / rows_per_sample) + 10
    q = minimal.sample_states(coords.n, count, kinds, seed)
    symbols = coords.symbols
    f = sp.lambdify(symbols, [e for col in columns for e in col], "numpy")
    args = []
    for c in coords.items:
        i = c.index
        args += [q[:, i]] if c.p is not None else [np.cos(q[:, i]), np.sin(q[:, i])]
    values = [np.broadcast_to(np.asarray(v, float), (count,)) for v in f(*args)]
    W = np.array(values).reshape(len(columns), rows_per_sample, count)
    W = W.transpose(2, 1, 0).reshape(count * rows_per_sample, len(columns))
    B, K = minimal.base_columns(W)
    return B, minimal.exact_coefficients(W, B, K)


def _name_of(expr: sp.Expr, index: int, prefix: str) -> str:
    text = sp.sstr(expr)
    return text if len(text) <= NAME_LENGTH else f"{prefix}{index + 1}"


def _entries(exprs, values, prefix: str) -> list[Entry]:
    subs = {sp.Symbol(k): v for k, v in values.items()}
    return [Entry(_name_of(e, i, prefix), e, float(e.subs(subs).evalf(17)))
            for i, e in enumerate(exprs)]


def _named(chain: Chain, part: str, entries, derived: list[Entry], columns, coords, values):
    try:
        T, _ = basis.transform(list(entries), [e.expression for e in derived],
                               [e.name for e in derived], values, SEED_BASIS)
    except basis.BasisError as exc:
        fail(chain.source, f"basis.{part}", str(exc))
    Tinv = T.inv()
    a = [sp.expand(sum(T[i, j] * derived[j].expression for j in range(len(derived))))
         for i in range(len(derived))]
    new = [Entry(name, e, float(e.subs({sp.Symbol(k): v for k, v in values.items()})
                                .evalf(17))) for (name, _), e in zip(entries, a)]
    p = len(derived)

    def mix(old, reduce):
        return [reduce(sum((Tinv[j, b] * old[j] for j in range(p) if Tinv[j, b] != 0),
                           old[0] * 0)) for b in range(p)]

    if part == "a_k":
        m = len(columns[0])
        cols = [[columns[j][i] for j in range(p)] for i in range(m)]
        mixed = [mix(row, coords.reduce) for row in cols]
        return new, [[mixed[i][b] for i in range(m)] for b in range(p)]
    M, G = columns
    return new, (mix(M, coords.reduce_matrix), mix(G, coords.reduce_matrix))
