"""Minimal parameter sets by QR with column pivoting of a regressor stacked over random states.

Given raw parameters mu (monomials) and their regressor columns W (rows: functions of the
state sampled at random states, stacked), the base parameters are found numerically:

    W P = Q R,  rank r = #{i : |R_ii| > RANK_TOLERANCE |R_00|}

The first r pivoted columns B are independent; every other column d is W_B k_d with
k_d = R_11^-1 R_12 (its coefficients), so W mu = W_B (mu_B + K mu_D): the base parameters
are beta = mu_B + K mu_D, each a linear combination of raw parameters. A column that is 0
at every sample drops out. Each coefficient is made exact (:func:`exact_number`) when a
rational with a small denominator, or such a rational times sqrt(2), sqrt(3) or sqrt(6),
is within COEFFICIENT_TOLERANCE of it; the exact K is accepted only if it reproduces the
dependent columns to RESIDUAL_TOLERANCE, otherwise the floats are kept.

Why numerically: the symbolic route (Gaussian elimination on the columns as functions of q)
needs a canonical form of every column and exact arithmetic over sums of trigonometric
products, which grows quickly with the number of joints; random states identify the column
space exactly with probability one, in milliseconds, and the tolerances are stated.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import scipy.linalg
import sympy as sp

#: |R_ii| / |R_00| at or below which a pivoted column counts as dependent.
RANK_TOLERANCE = 1e-9
#: How close a coefficient must be to its exact form.
COEFFICIENT_TOLERANCE = 1e-10
#: Relative residual ||W_D - W_B K|| / ||W_D|| that an exact K must reach.
RESIDUAL_TOLERANCE = 1e-9
_SURDS = (sp.Integer(1), sp.sqrt(2), sp.sqrt(3), sp.sqrt(6))


def exact_number(x: float) -> sp.Expr:
    """``x`` as a simple exact number when one is within tolerance, else a float."""
    if abs(x) < COEFFICIENT_TOLERANCE:
        return sp.Integer(0)
    for surd in _SURDS:
        y = x / float(surd)
        frac = Fraction(y).limit_denominator(720)
        if abs(y - float(frac)) <= COEFFICIENT_TOLERANCE * max(1.0, abs(y)):
            return sp.Rational(frac.numerator, frac.denominator) * surd
    return sp.Float(x)


def base_columns(W: np.ndarray) -> tuple[list[int], np.ndarray]:
    """(pivoted independent columns B, coefficients K with W_D = W_B K) of ``W``."""
    norms = np.linalg.norm(W, axis=0)
    scale = norms.max() if norms.size and norms.max() > 0 else 1.0
    Q, R, perm = scipy.linalg.qr(W / scale, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > RANK_TOLERANCE * diag[0])) if diag.size and diag[0] > 0 else 0
    B = [int(i) for i in perm[:rank]]
    D = [int(i) for i in perm[rank:]]
    K = np.zeros((rank, W.shape[1]))
    if D and rank:
        K[:, D] = scipy.linalg.solve_triangular(R[:rank, :rank], R[:rank, rank:])
    for b_index, b in enumerate(B):
        K[b_index, b] = 1.0
    return B, K


def exact_coefficients(W: np.ndarray, B: list[int], K: np.ndarray) -> sp.Matrix:
    """K with each entry exact where possible, checked against the columns of ``W``."""
    exact = sp.Matrix(K.shape[0], K.shape[1], lambda i, j: exact_number(float(K[i, j])))
    K_exact = np.array(exact.evalf(17).tolist(), dtype=float)
    WD = W - W[:, B] @ K_exact
    scale = max(np.linalg.norm(W), 1e-300)
    if np.linalg.norm(WD) <= RESIDUAL_TOLERANCE * scale:
        return exact
    return sp.Matrix(K.shape[0], K.shape[1], lambda i, j: sp.Float(float(K[i, j])))


def combine(K: sp.Matrix, raw: list[sp.Expr]) -> list[sp.Expr]:
    """beta = K mu: the base parameters as combinations of the raw parameters."""
    return [sp.expand(sum(K[b, j] * raw[j] for j in range(len(raw)) if K[b, j] != 0))
            for b in range(K.shape[0])]


def sample_states(n: int, count: int, kinds: list[str], seed: int) -> np.ndarray:
    """``count`` random joint positions (uniform angles, travels in [-1, 1] m)."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-math.pi, math.pi, size=(count, n))
    for i, kind in enumerate(kinds):
        if kind == "prismatic":
            q[:, i] = rng.uniform(-1.0, 1.0, size=count)
    return q
