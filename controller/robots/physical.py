"""From physical parameters to the true (a_d, a_k) of a derived robot, in numpy.

A body's parameters about its frame's origin, in that frame, from its mass m, centre of
mass c (link frame) and inertia I_c about c given in the frame rotated by Rin:

    h = m c,    I_O = Rin I_c Rin^T + m (c.c 1 - c c^T)

stored as (m, hx, hy, hz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz). The raw dynamic parameters are
monomials of these and the lengths mu (:mod:`controller.robots.derive.identify`); the base
parameters are a_k = K_k mu[1..L] and a_d = K_d raw, then T of a named basis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controller.robots.data import FIRST_MOMENT, INERTIA

_PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


def mu(data, values) -> np.ndarray:
    """mu[0..L] (mu[0] = 1) from the physical parameter values."""
    return np.concatenate([[1.0], np.asarray(values, float)[data.length_index]])


def body_parameters(data, values) -> np.ndarray:
    """(nb, 10): each body's (m, h, I_O) from the physical parameter values."""
    values = np.asarray(values, float)
    nb = data.body_frame.shape[0]
    out = np.zeros((nb, 10))
    for b in range(nb):
        m = values[data.body_mass[b]]
        c = np.array([values[k] if k >= 0 else 0.0 for k in data.body_com[b]])
        Ic = np.zeros((3, 3))
        for e, k in enumerate(data.body_inertia[b]):
            if k >= 0:
                r, t = _PAIRS[e]
                Ic[r, t] = Ic[t, r] = values[k]
        rotated = data.body_Rin[b] @ Ic @ data.body_Rin[b].T
        cc = float(c @ c)
        out[b, 0] = m
        out[b, 1:4] = m * c
        for e, (r, t) in enumerate(_PAIRS):
            out[b, 4 + e] = rotated[r, t] + m * ((cc if r == t else 0.0) - c[r] * c[t])
    return out


def raw_values(raw: np.ndarray, body: np.ndarray, mu_: np.ndarray) -> np.ndarray:
    """The raw dynamic parameters' values; ``raw`` has rows (kind, body, e, j, l)."""
    out = np.empty(len(raw))
    for k, (kind, b, e, j, l) in enumerate(np.asarray(raw, np.int64).reshape(-1, 5)):
        if kind == INERTIA:
            out[k] = body[b, 4 + e]
        elif kind == FIRST_MOMENT:
            out[k] = body[b, 1 + e] * mu_[j]
        else:
            out[k] = body[b, 0] * mu_[j] * mu_[l]
    return out


@dataclass(frozen=True)
class ParameterMap:
    """physical -> (a_d, a_k): the raw dynamic columns (R, 5), K_k (p_k x L), K_d
    (p_d x R) and the named bases' T (None: derived)."""

    raw: np.ndarray
    K_k: np.ndarray
    K_d: np.ndarray
    T_k: np.ndarray | None = None
    T_d: np.ndarray | None = None

    def __call__(self, data, values) -> tuple[np.ndarray, np.ndarray]:
        m = mu(data, values)
        a_k = self.K_k @ m[1:]
        a_d = self.K_d @ raw_values(self.raw, body_parameters(data, values), m)
        if self.T_k is not None:
            a_k = self.T_k @ a_k
        if self.T_d is not None:
            a_d = self.T_d @ a_d
        return a_d, a_k
