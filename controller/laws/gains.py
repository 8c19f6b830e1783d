"""The gains of the paper's laws, declared once: meaning, unit, the values each takes.

Every law takes a subset of :data:`GAINS` (a law whose gain means something else, such as
the transpose-Jacobian baseline's task-space K, restates it with :func:`restate`). A law's
parameters are a NamedTuple made by :func:`parameters_type`: the robot token, then one field
per gain in the law's order, so that one definition gives the parameter type, the checks of
:func:`build` and the scenario keys of docs/scenario-keys.md.

Sizes: n joints, m task components, p_d dynamic and p_k kinematic parameters; a matrix
gain is given as a number (that multiple of the identity), a list (the diagonal) or a list
of rows.
"""

from __future__ import annotations

import collections
import dataclasses
from typing import Any, Mapping

import numpy as np

from controller.laws import checks
from robocosim.keys import REQUIRED, Fail, Key, Kind, Number


@dataclasses.dataclass(frozen=True)
class Matrix(Kind):
    """A symmetric positive (semi)definite gain of size ``size`` (a context name)."""

    size: str
    semi: bool = False

    def describe(self, ctx=None) -> str:
        size = (ctx or {}).get(self.size, self.size)
        kind = "positive semidefinite" if self.semi else "positive definite"
        return f"a number, {size} numbers or an {size} x {size} {kind} matrix"

    def parse(self, value, ctx):
        return checks.matrix(value, ctx[self.size], semi=self.semi)


@dataclasses.dataclass(frozen=True)
class NullSpaceTable(Kind):
    """A redundant arm's null-space term: a table {kind, gain, posture, floor, damping}."""

    def describe(self, ctx=None) -> str:
        return ("a table {kind = \"damping\"} or {kind = \"posture\", gain = number, "
                "posture = [n numbers]}, with optional floor and damping")

    def parse(self, value, ctx):
        return checks.redundancy(ctx["n"], ctx["m"], value)


@dataclasses.dataclass(frozen=True)
class ProjectionTable(Kind):
    """The Remark 4 projection: a table with lower, upper (p_k each) and det_floor."""

    def describe(self, ctx=None) -> str:
        return "a table {lower = [...], upper = [...], det_floor = number}"

    def parse(self, value, ctx):
        return checks.projection(ctx["p_k"], value)


#: Every gain a law of the paper takes.
GAINS: dict[str, Key] = {g.name: g for g in (
    Key("K", Matrix("n"), "joint-space feedback gain of (11)", "N.m.s/rad"),
    Key("K_null", Matrix("n", semi=True), "a redundant arm's (n > m) damping of s where "
        "the transpose-Jacobian baseline's -J_hat^T K J_hat s leaves it undamped: -D s with "
        "D = K_null - J_hat^T (J_hat K_null^-1 J_hat^T)^-1 J_hat (K_null positive definite; "
        "with K_null = kappa M and K = kappa (J M^-1 J^T)^-1 the whole feedback is kappa M); "
        "0 is the baseline as published; refused for a square task", "N.m.s/rad",
        default=None, default_text="0 (the baseline as published)"),
    Key("lambda_c", Number(positive=True), "feedback rate of K = lambda_c M_hat(q), (21)",
        "1/s"),
    Key("alpha", Number(positive=True), "task-space error gain of the reference velocity, "
        "(6) or (a8)", "1/s"),
    Key("beta", Number(minimum=0.0, maximum=1.0), "weight of the velocity error in the "
        "kinematic adaptation (13)"),
    Key("Gamma_d", Matrix("p_d", semi=True), "dynamic adaptation gain of (12) or (22); 0 "
        "turns the adaptation off"),
    Key("Gamma_k", Matrix("p_k", semi=True), "kinematic adaptation gain of (13) or (a10); 0 "
        "turns the adaptation off"),
    Key("projection", ProjectionTable(), "Remark 4 projection of ahat_k: a box and a floor on "
        "|det J_hat| (absent: off, as in the paper)", default=None, default_text="off"),
    Key("null_space", NullSpaceTable(), "a redundant arm's (n > m) null-space term: "
        "\"damping\" (qr_d without self-motion, which -K s then damps) or \"posture\" "
        "(nu = -gain (q - posture), gain in 1/s); floor (default 0.01) is where the "
        "pseudo-inverse starts to be damped, on r = sqrt(det(J J^T) / prod |J_i|^2), and "
        "damping (default 0.05) its largest damping relative to |J|; required for a "
        "redundant arm, refused for a square task", default=None,
        default_text="none (a square task)"),
)}


def select(*names: str) -> tuple[Key, ...]:
    """The declarations of ``names``, in that order."""
    return tuple(GAINS[name] for name in names)


def restate(key: Key, **changes: Any) -> Key:
    """``key`` with another meaning or unit for one law."""
    return dataclasses.replace(key, **changes)


def parameters_type(name: str, gains: tuple[Key, ...], module: str, doc: str):
    """The NamedTuple of a law's parameters: ``robot``, then one field per gain."""
    cls = collections.namedtuple(name, ["robot", *(g.name for g in gains)], module=module)
    lines = [f"    {g.name}: {g.meaning}" + (f" ({g.unit})" if g.unit else "") for g in gains]
    cls.__doc__ = f"{doc}\n\n    robot: the robot token\n" + "\n".join(lines)
    return cls


def sizes(model) -> dict[str, int]:
    """The context of a model's gain sizes: n, m, p_d, p_k."""
    return {"n": model.n, "m": model.m, "p_d": model.n_ad, "p_k": model.n_ak}


def build(params_type, gains: tuple[Key, ...], model, values: Mapping[str, Any], fail: Fail):
    """The law's parameters for ``model`` from the gain ``values``; ``fail(key, message)``
    is called for an unknown, missing or bad gain."""
    for name in values:
        if name not in params_type._fields[1:]:
            fail(name, f"not a gain of this law; expected some of "
                       f"{[g.name for g in gains]}")
    ctx = sizes(model)
    checked = [g.read(values, fail, "", ctx) for g in gains]
    out = []
    for g, v in zip(gains, checked):
        if g.name == "projection" and v is None:
            v = checks.projection(model.n_ak, None)
        elif g.name == "K_null":
            v = _null_damping(model, v, fail)
        elif g.name == "null_space" and v is None:
            try:
                v = checks.redundancy(model.n, model.m, None)
            except ValueError as exc:
                fail("null_space", str(exc))
        out.append(v)
    return params_type(model.data, *out)


def _null_damping(model, value, fail):
    """K_null: zeros when absent or 0; else positive definite, and refused on a square task
    (J has no null space)."""
    if value is None or not np.any(value != 0.0):
        return np.zeros((model.n, model.n))
    if model.m == model.n:
        fail("K_null", f"a square task ({model.m} components on {model.n} joints) has no "
                       "null space to damp; expected 0 or no K_null")
    smallest = float(np.linalg.eigvalsh(value)[0])
    if not smallest > 0.0:
        fail("K_null", f"expected 0 or a positive definite matrix (its inverse weighs the "
                       f"null space), smallest eigenvalue {smallest:g}")
    return value


def required(gains: tuple[Key, ...]) -> list[str]:
    return [g.name for g in gains if g.default is REQUIRED]


def raise_value_error(key: str, message: str):
    """The ``fail`` of :func:`build` for Python callers: ValueError naming the gain."""
    raise ValueError(f"gain {key}: {message}")
