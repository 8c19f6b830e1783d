"""From a chain to its derived model: structure, base sets, parameter map, named bases.

1. The structure (:mod:`.structure`): frames, slots and bodies as numbers.
2. The kinematic base set: the tip's position is linear in mu[1..L] with columns
   P_tip[j](q); :func:`~.identify.base_columns` over random q picks a_k. A column that is
   constant over q (a base offset) stays in a_k, so that f is the whole forward kinematics;
   its column of Y_k is zero, so a law never adapts it.
3. The dynamic base set: the raw monomials of :mod:`.identify`, their regressor columns
   evaluated at random (q, qd, z, zd), the same selection.
4. A basis named by the description replaces a derived one through b = T a: T is fitted at
   random physical values (each a true value times U(0.5, 2)), its entries snapped like K;
   each entry must be a combination of the derived ones (relative residual below
   RESIDUAL_TOLERANCE) and T invertible (condition number below CONDITION_LIMIT). The
   regressor in the named basis is Y T^-1, since Y a = (Y T^-1) (T a).
5. The task must not be singular everywhere: J(q, a_k) must have full row rank at some of
   the sampled q.

The kernels evaluate the columns (:mod:`controller.native` when the C library can be
built, else the numba reference), so a derivation is numbers all the way: a 7-joint arm in
about a second.
"""

from __future__ import annotations

import math

import numpy as np

from controller.robots.data import make
from controller.robots.derive import expressions, identify, structure as structures
from controller.robots.derive.evaluate import (
    regressor_rows, singular_values, still_joints, tip_columns,
)
from controller.robots.derive.model import DerivedModel, Entry
from controller.robots.description import Chain, fail
from controller.robots.physical import ParameterMap

RESIDUAL_TOLERANCE = 1e-9
CONDITION_LIMIT = 1e10
SEED_BASIS = 13
NAME_LENGTH = 32
#: J(q, a_k) counts as rank-deficient when sigma_min / sigma_max is below this at every q.
SINGULAR_TASK = 1e-9


def derive(chain: Chain) -> DerivedModel:
    """The derived model of ``chain`` (see the module docstring)."""
    s = structures.build(chain)
    values = np.array([chain.parameter(name).value for name in s.physical])
    B_k, K_k = _kinematic_base(chain, s)
    raw = identify.raw_columns(s, values)
    B_d, K_d = _dynamic_base(chain, s, raw)
    rows = np.array([c.row for c in raw], np.int64).reshape(-1, 5)
    derived_map = ParameterMap(rows, K_k, K_d)
    T_k = T_d = None
    if chain.basis.a_k or chain.basis.a_d:
        derived = derived_map(s, values)
        samples = identify.random_values(s, values, 3 * (len(B_k) + len(B_d)) + 5,
                                         SEED_BASIS)
        at = [derived_map(s, v) for v in samples]
        if chain.basis.a_k:
            T_k = _named(chain, "a_k", chain.basis.a_k, s, samples, [a[1] for a in at],
                         _names(K_k, list(s.lengths), "a_k"), derived[1])
        if chain.basis.a_d:
            T_d = _named(chain, "a_d", chain.basis.a_d, s, samples, [a[0] for a in at],
                         _names(K_d, [c.name for c in raw], "a_d"), derived[0])
    pmap = ParameterMap(rows, K_k, K_d, T_k, T_d)
    a_d, a_k = pmap(s, values)
    data = make(s, [b + 1 for b in B_k], [raw[b].row for b in B_d],
                None if T_k is None else np.linalg.inv(T_k),
                None if T_d is None else np.linalg.inv(T_d))
    _check_task(chain, s, data, a_k)
    k_entries = _entries(K_k, list(s.lengths), a_k, "a_k", chain.basis.a_k)
    d_entries = _entries(K_d, [c.name for c in raw], a_d, "a_d", chain.basis.a_d)
    return DerivedModel(chain, s, data, k_entries, d_entries, tuple(raw), pmap)


def _kinematic_base(chain: Chain, s):
    count = math.ceil(3 * max(s.L, 1) / len(s.task_rows)) + 10
    W = tip_columns(make(s, [], []), identify.sample_states(s, count,
                                                            identify.SEED_KINEMATICS))
    B, K = identify.base_columns(W)
    if not B:
        fail(chain.source, f"tip {chain.tip}", "does not move with q in the task's position "
                                               "components (no translation on its path); "
                                               "expected a chain that moves the tip")
    return B, K


def _dynamic_base(chain: Chain, s, raw):
    if not raw:
        fail(chain.source, "links", "no moving link has mass; expected inertials")
    count = math.ceil(3 * len(raw) / s.n) + 10
    data = make(s, [], [c.row for c in raw])
    W = regressor_rows(data, identify.sample_states(s, count, identify.SEED_DYNAMICS))
    B, K = identify.base_columns(W)
    if not B:
        fail(chain.source, "links", "the moving links' masses do not enter the dynamics; "
                                    "expected inertials that the joints move")
    return B, K


def _names(K, raw_names, prefix) -> list[str]:
    return [e.name for e in _entries(K, raw_names, np.zeros(K.shape[0]), prefix, ())]


def _expression(row, raw_names) -> str:
    terms = []
    for k in np.flatnonzero(row):
        c = float(row[k])
        coefficient = "" if c == 1.0 else "-" if c == -1.0 else f"{c:.17g}*"
        terms.append(f"{coefficient}{raw_names[k]}")
    return " + ".join(terms).replace("+ -", "- ") or "0"


def _entries(K, raw_names, values, prefix, named) -> tuple[Entry, ...]:
    if named:
        return tuple(Entry(name, text, float(v)) for (name, text), v in zip(named, values))
    out = []
    for b, row in enumerate(K):
        text = _expression(row, raw_names)
        name = text if len(text) <= NAME_LENGTH else f"{prefix}{b + 1}"
        out.append(Entry(name, text, float(values[b])))
    return tuple(out)


def _named(chain: Chain, part: str, entries, s, samples, derived_at, derived_names,
           derived_true) -> np.ndarray:
    """T with b = T a for the named ``entries`` (module docstring, step 4)."""
    where = f"basis.{part}"
    p = len(derived_true)
    if len(entries) != p:
        fail(chain.source, where, f"{len(entries)} entries; expected {p}, as many as the "
                                  "derived basis has")
    names = list(s.physical) + [n for n in derived_names if n.isidentifier()]
    parsed = []
    for name, text in entries:
        try:
            parsed.append(expressions.parse(text, names))
        except expressions.ExpressionError as exc:
            fail(chain.source, f"{where}.{name}", str(exc))
    A = np.array(derived_at)
    Bv = np.empty((len(samples), p))
    for k, (v, a) in enumerate(zip(samples, derived_at)):
        env = dict(zip(s.physical, v))
        env.update({n: x for n, x in zip(derived_names, a)})
        for c, (expr, (name, _)) in enumerate(zip(parsed, entries)):
            try:
                Bv[k, c] = expr.value(env)
            except expressions.ExpressionError as exc:
                fail(chain.source, f"{where}.{name}", str(exc))
    T, *_ = np.linalg.lstsq(A, Bv, rcond=None)
    T = T.T
    for c, (name, _) in enumerate(entries):
        residual = np.linalg.norm(Bv[:, c] - A @ T[c]) / max(np.linalg.norm(Bv[:, c]), 1e-300)
        if not residual < RESIDUAL_TOLERANCE:
            fail(chain.source, f"{where}.{name}", f"not a linear combination of the derived "
                 f"entries (relative residual {residual:.2g}); expected one")
    cond = np.linalg.cond(T)
    if not cond < CONDITION_LIMIT:
        fail(chain.source, where, f"the entries do not span the derived basis (T is singular, "
                                  f"condition number {cond:.2g}); expected independent entries")
    snapped = np.vectorize(identify.snap)(T)
    return snapped if np.abs(snapped - T).max() <= 1e-9 * max(1.0, np.abs(T).max()) else T


def _check_task(chain: Chain, s, data, a_k) -> None:
    """Refuse a task that is singular at every sampled configuration (step 5)."""
    states = identify.sample_states(s, 20, identify.SEED_KINEMATICS)
    ratios = singular_values(data, a_k, [q for q, *_ in states])
    if not ratios.max() > SINGULAR_TASK:
        qs = [q for q, *_ in states]
        still = [chain.active[j] for j in still_joints(data, a_k, qs)]
        if still and not chain.orientation:
            fail(chain.source, "task", f"{list(chain.task_names)} is singular at every "
                 f"configuration: joint {', '.join(still)} does not move the task point "
                 f"(the origin of {chain.tip} lies on its axis); expected a task point off "
                 f"it: a tip link further out, or a tip_offset (--tip-offset X,Y,Z) in "
                 f"{chain.tip}'s frame")
        fail(chain.source, "task", f"{list(chain.task_names)} is singular at every "
             f"configuration (J has rank below {chain.m} wherever it was sampled); expected "
             "task components the joints can move independently, e.g. the coordinates of "
             "the plane an arm moves in")
