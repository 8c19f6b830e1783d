"""The expressions a description may write (a named basis' entries), read and evaluated.

The grammar, and nothing else: numbers, parameter names and ``pi``; ``+ - * /``; ``**``
with an integer exponent between -:data:`MAX_POWER` and :data:`MAX_POWER`; unary ``+ -``;
and the functions ``sqrt sin cos tan`` of one argument. The text is parsed with Python's
``ast`` (nothing is evaluated while parsing) after a bound on its length, then checked node
by node (at most :data:`MAX_NODES`) into a small tree that :meth:`Expression.value`
evaluates with floats. Nothing is ever passed to ``eval``, ``sympify`` or an import.
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass
from typing import Mapping

MAX_TEXT = 2000
MAX_NODES = 500
MAX_POWER = 8
MAX_NUMBER = 1e12
FUNCTIONS = {"sqrt": math.sqrt, "sin": math.sin, "cos": math.cos, "tan": math.tan}
_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


class ExpressionError(ValueError):
    """An expression outside the grammar, or one that cannot be evaluated (says why)."""


@dataclass(frozen=True)
class Expression:
    """A parsed expression: ``op`` is "num", "name", "neg", a binary operator, or a function
    name; ``args`` its operands; ``number`` a number's value, ``name`` a name."""

    op: str
    args: tuple = ()
    number: float = 0.0
    name: str = ""

    def names(self) -> set[str]:
        if self.op == "name":
            return {self.name}
        return set().union(*(a.names() for a in self.args)) if self.args else set()

    def value(self, values: Mapping[str, float]) -> float:
        """The value for ``values`` (name -> number); ExpressionError if not finite."""
        try:
            out = self._value(values)
        except (ZeroDivisionError, OverflowError, ValueError) as exc:
            raise ExpressionError(f"cannot be evaluated ({exc})") from None
        if not math.isfinite(out):
            raise ExpressionError(f"is not finite ({out})")
        return out

    def _value(self, values) -> float:
        op, args = self.op, self.args
        if op == "num":
            return self.number
        if op == "name":
            return float(values[self.name])
        if op == "neg":
            return -args[0]._value(values)
        if op in FUNCTIONS:
            return FUNCTIONS[op](args[0]._value(values))
        a, b = args[0]._value(values), args[1]._value(values)
        if op == "+":
            return a + b
        if op == "-":
            return a - b
        if op == "*":
            return a * b
        if op == "/":
            return a / b
        return a ** int(b)


def parse(text: str, names) -> Expression:
    """The expression ``text`` over ``names`` (and ``pi``), or ExpressionError saying why."""
    if not isinstance(text, str):
        raise ExpressionError(f"expected an expression as a string, got {text!r}")
    if len(text) > MAX_TEXT:
        raise ExpressionError(f"{len(text)} characters; expected at most {MAX_TEXT}")
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        raise ExpressionError(f"{text[:60]!r} is not an expression") from None
    count = sum(1 for _ in ast.walk(tree))
    if count > MAX_NODES:
        raise ExpressionError(f"{count} terms; expected at most {MAX_NODES}")
    return _node(tree.body, set(names), text)


def _number(value) -> Expression:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ExpressionError(f"{value!r} is not a number")
    if not abs(value) <= MAX_NUMBER:
        raise ExpressionError(f"the number {value!r}: expected a magnitude of at most "
                              f"{MAX_NUMBER:g}")
    return Expression("num", number=float(value))


def _node(node, names: set[str], text: str) -> Expression:
    if isinstance(node, ast.Constant):
        return _number(node.value)
    if isinstance(node, ast.Name):
        if node.id == "pi":
            return Expression("num", number=math.pi)
        if node.id not in names:
            raise ExpressionError(f"unknown name {node.id!r} in {text[:60]!r}; expected "
                                  f"parameters {sorted(names)[:20]}")
        return Expression("name", name=node.id)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _node(node.operand, names, text)
        return Expression("neg", (inner,)) if isinstance(node.op, ast.USub) else inner
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        op = _BINARY[type(node.op)]
        left = _node(node.left, names, text)
        if op == "**":
            exponent = node.right
            sign = 1
            if isinstance(exponent, ast.UnaryOp) and isinstance(exponent.op, ast.USub):
                sign, exponent = -1, exponent.operand
            if not (isinstance(exponent, ast.Constant) and isinstance(exponent.value, int)
                    and not isinstance(exponent.value, bool)
                    and abs(exponent.value) <= MAX_POWER):
                raise ExpressionError(f"{text[:60]!r}: a power must be an integer between "
                                      f"-{MAX_POWER} and {MAX_POWER}")
            return Expression("**", (left, Expression("num", number=float(sign * exponent.value))))
        return Expression(op, (left, _node(node.right, names, text)))
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in FUNCTIONS and len(node.args) == 1 and not node.keywords):
        return Expression(node.func.id, (_node(node.args[0], names, text),))
    raise ExpressionError(f"{text[:60]!r}: only numbers, parameter names, pi, + - * / "
                          f"**integer and {sorted(FUNCTIONS)} are allowed")
