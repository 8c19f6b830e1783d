"""A basis named by the description: b = T a, checked to span the derived one.

Each entry of a named basis is an expression in the physical parameters (or in the derived
entries' names), e.g. ``"l2 + tool_length*cos(pi/6)"``. The expressions are parsed by
:func:`parse` (Python syntax, read by ``ast`` without evaluation: numbers, names, + - * /
**, and the functions sqrt, sin, cos, tan). T is found by solving b = T a over random
physical values (each a true value times U(0.5, 2)); the residual must be below
RESIDUAL_TOLERANCE, i.e. each entry must be a linear combination of the derived ones. T must
be square (as many entries as derived ones) and invertible (its condition number below
CONDITION_LIMIT): then the named basis spans the derived one and the regressor in it is
Y T^-1, since Y a = (Y T^-1) (T a). T's entries are made exact like the base coefficients.
"""

from __future__ import annotations

import ast

import numpy as np
import sympy as sp

from controller.robots.derive.minimal import exact_number

RESIDUAL_TOLERANCE = 1e-9
CONDITION_LIMIT = 1e10
_FUNCTIONS = {"sqrt": sp.sqrt, "sin": sp.sin, "cos": sp.cos, "tan": sp.tan}
_OPERATORS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b,
              ast.Mult: lambda a, b: a * b, ast.Div: lambda a, b: a / b,
              ast.Pow: lambda a, b: a ** b}


class BasisError(ValueError):
    """A named basis entry that cannot be used (the message says why)."""


def parse(text: str, names: dict[str, sp.Expr]) -> sp.Expr:
    """The expression ``text`` over ``names`` (name -> SymPy value) and ``pi``."""
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError:
        raise BasisError(f"{text!r} is not an expression") from None
    return _node(tree.body, names, text)


def _node(node, names, text):
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
            and not isinstance(node.value, bool):
        return sp.nsimplify(node.value) if isinstance(node.value, int) else sp.Float(node.value)
    if isinstance(node, ast.Name):
        if node.id == "pi":
            return sp.pi
        if node.id not in names:
            raise BasisError(f"unknown name {node.id!r} in {text!r}; expected parameters "
                             f"{sorted(names)}")
        return names[node.id]
    if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
        return _OPERATORS[type(node.op)](_node(node.left, names, text),
                                         _node(node.right, names, text))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        value = _node(node.operand, names, text)
        return -value if isinstance(node.op, ast.USub) else value
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in _FUNCTIONS and len(node.args) == 1 and not node.keywords):
        return _FUNCTIONS[node.func.id](_node(node.args[0], names, text))
    raise BasisError(f"{text!r}: only numbers, parameter names, + - * / ** and "
                     f"{sorted(_FUNCTIONS)} are allowed")


def transform(entries: list[tuple[str, str]], derived: list[sp.Expr],
              derived_names: list[str], physical: dict[str, float],
              seed: int) -> tuple[sp.Matrix, list[sp.Expr]]:
    """(T, b): the exact T with b = T a for the named ``entries``, and b's expressions.

    ``derived`` are the derived entries a as expressions in the physical parameters.
    """
    p = len(derived)
    if len(entries) != p:
        raise BasisError(f"{len(entries)} entries; expected {p}, as many as the derived "
                         "basis has")
    symbols = {name: sp.Symbol(name) for name in physical}
    names = {**symbols, **dict(zip(derived_names, derived))}
    b = [sp.expand(parse(text, names)) for _, text in entries]
    ordered = [symbols[k] for k in physical]
    rng = np.random.default_rng(seed)
    samples = [np.array(list(physical.values())) * rng.uniform(0.5, 2.0, len(physical))
               for _ in range(3 * p + 5)]
    f_a = sp.lambdify(ordered, derived, "math")
    f_b = sp.lambdify(ordered, b, "math")
    A = np.array([f_a(*s) for s in samples], dtype=float)
    Bv = np.array([f_b(*s) for s in samples], dtype=float)
    T, *_ = np.linalg.lstsq(A, Bv, rcond=None)
    T = T.T
    for j, (name, _) in enumerate(entries):
        residual = np.linalg.norm(Bv[:, j] - A @ T[j]) / max(np.linalg.norm(Bv[:, j]), 1e-300)
        if not residual < RESIDUAL_TOLERANCE:
            raise BasisError(f"entry {name!r} is not a linear combination of the derived "
                             f"entries (relative residual {residual:.2g}); expected one")
    if not np.linalg.cond(T) < CONDITION_LIMIT:
        raise BasisError(f"the entries do not span the derived basis (T is singular, "
                         f"condition number {np.linalg.cond(T):.2g}); expected independent "
                         "entries")
    exact = sp.Matrix(p, p, lambda i, j: exact_number(float(T[i, j])))
    if np.abs(np.array(exact.evalf(17).tolist(), dtype=float) - T).max() > 1e-9 * max(
            1.0, np.abs(T).max()):
        exact = sp.Matrix(p, p, lambda i, j: sp.Float(float(T[i, j])))
    return exact, b
