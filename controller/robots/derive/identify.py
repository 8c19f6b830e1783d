"""The minimal parameter sets, identified numerically at random states.

Raw parameters. Kinematic: mu[1..L], the lengths and scales; the tip's position is
x = sum_j mu_j P_tip[j](q). Dynamic: the monomials the dynamics is linear in (module
docstring of :mod:`controller.robots.kernels.dynamics`), for each body b with parameters
(m, h, I_O) about its frame's origin and the kinematic parameters J_b on its path (with
mu[0] = 1 for "no length"):

    I_O,e (each entry not structurally 0),   h_e mu_j (h_e not 0, j in {0} + J_b),
    m mu_j mu_l (j <= l in {0} + J_b, not both 0)

Base sets. The raw columns are evaluated at random states (uniform angles, travels in
[-1, 1] m, normal velocities and accelerations), each scaled to unit norm, and QR with
column pivoting picks independent ones: a column counts as dependent when its pivot is
below RANK_TOLERANCE of the first. The chosen columns, in raw order, are the base
regressor: W mu = W_B (mu_B + K_D mu_D) = W_B a, so Y_B is a selection of raw columns and
a = K mu with K = lstsq(W_B, W), each entry snapped to a simple rational (times 1, sqrt 2,
sqrt 3 or sqrt 6) when within COEFFICIENT_TOLERANCE.

Random states identify the column space with probability one, in milliseconds; the
tolerances are stated. A near-dependency below RANK_TOLERANCE (a rotation written as
1.57079632679 instead of pi/2) is a dependency: that combination could not be estimated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from controller.robots.data import FIRST_MOMENT, INERTIA, INERTIA_NAMES, MASS, MOMENT_NAMES
from controller.robots.derive.structure import Structure
from controller.robots.physical import body_parameters

RANK_TOLERANCE = 1e-9
COEFFICIENT_TOLERANCE = 1e-10
#: |value| / max |value| below which a body parameter counts as structurally zero.
STRUCTURAL_ZERO = 1e-13
SEED_STRUCTURE, SEED_KINEMATICS, SEED_DYNAMICS = 10, 11, 12
_SURDS = (1.0, math.sqrt(2.0), math.sqrt(3.0), math.sqrt(6.0))


def random_values(s: Structure, true_values, count: int, seed: int) -> list[np.ndarray]:
    """``count`` random physical values, each a true value times U(0.5, 2)."""
    rng = np.random.default_rng(seed)
    true_values = np.asarray(true_values, float)
    return [true_values * rng.uniform(0.5, 2.0, true_values.size) for _ in range(count)]


@dataclass(frozen=True)
class RawColumn:
    """One raw dynamic parameter: (kind, body, e, j, l) and its name."""

    kind: int
    body: int
    e: int
    j: int
    l: int
    name: str

    @property
    def row(self) -> tuple[int, int, int, int, int]:
        return (self.kind, self.body, self.e, self.j, self.l)


def _path_lengths(s: Structure) -> list[set[int]]:
    """For each frame, the kinematic parameters of the slots on its path from the base."""
    out: list[set[int]] = [set()]
    for f in range(1, s.nf):
        own = {int(s.slot_param[k]) for k in range(s.frame_slots[f], s.frame_slots[f + 1])}
        out.append(out[s.frame_parent[f]] | own)
    return out


def raw_columns(s: Structure, true_values) -> list[RawColumn]:
    """Every raw dynamic parameter (module docstring), in body order."""
    samples = random_values(s, true_values, 3, SEED_STRUCTURE)
    params = np.array([body_parameters(s, v) for v in samples])       # (3, nb, 10)
    paths = _path_lengths(s)
    length = ["1"] + list(s.lengths)
    out = []
    for b in range(s.nb):
        link = s.body_names[b]
        scale = np.abs(params[:, b, 4:]).max()
        lengths = [0] + sorted(paths[s.body_frame[b]])
        for e in range(6):
            if np.abs(params[:, b, 4 + e]).max() > STRUCTURAL_ZERO * scale:
                out.append(RawColumn(INERTIA, b, e, 0, 0, f"{INERTIA_NAMES[e]}_{link}"))
        for e in range(3):
            if s.body_com[b, e] >= 0:
                for j in lengths:
                    name = f"{MOMENT_NAMES[e]}_{link}" + (f"*{length[j]}" if j else "")
                    out.append(RawColumn(FIRST_MOMENT, b, e, j, 0, name))
        for ai, j in enumerate(lengths):
            for l in lengths[ai:]:
                if j == 0 and l == 0:
                    continue
                factors = [length[x] for x in (j, l) if x]
                if len(factors) == 2 and factors[0] == factors[1]:
                    factors = [f"{factors[0]}**2"]
                out.append(RawColumn(MASS, b, 0, j, l, "*".join([f"m_{link}", *factors])))
    return out


def snap(x: float) -> float:
    """``x`` as a simple rational (times a surd) when one is within tolerance."""
    if abs(x) < COEFFICIENT_TOLERANCE:
        return 0.0
    for surd in _SURDS:
        y = x / surd
        frac = Fraction(y).limit_denominator(720)
        if abs(y - float(frac)) <= COEFFICIENT_TOLERANCE * max(1.0, abs(y)):
            return float(frac) * surd
    return float(x)


def base_columns(W: np.ndarray) -> tuple[list[int], np.ndarray]:
    """(independent columns B in increasing order, K with W = W_B K) of ``W``."""
    norms = np.linalg.norm(W, axis=0)
    top = norms.max() if norms.size else 0.0
    nonzero = np.flatnonzero(norms > 1e-12 * top) if top > 0 else np.array([], int)
    if nonzero.size == 0:
        return [], np.zeros((0, W.shape[1]))
    scaled = W[:, nonzero] / norms[nonzero]
    import scipy.linalg        # here: loading a derived robot (a sweep's member) needs none

    _, R, perm = scipy.linalg.qr(scaled, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > RANK_TOLERANCE * diag[0]))
    B = sorted(int(nonzero[k]) for k in perm[:rank])
    K, *_ = np.linalg.lstsq(W[:, B] / norms[B], W, rcond=None)
    K = K / norms[B][:, None]
    snapped = np.vectorize(snap)(K)
    scale = max(float(np.linalg.norm(W)), 1e-300)
    if np.linalg.norm(W - W[:, B] @ snapped) <= RANK_TOLERANCE * scale:
        K = snapped
    K[:, B] = np.eye(len(B))
    return B, K


def sample_states(s: Structure, count: int, seed: int):
    """``count`` random (q, qd, z, zd) (uniform angles, travels in [-1, 1] m)."""
    rng = np.random.default_rng(seed)
    prismatic = np.array([s.frame_kind[s.joint_frame[i]] == 2 for i in range(s.n)])
    out = []
    for _ in range(count):
        q = rng.uniform(-math.pi, math.pi, s.n)
        q[prismatic] = rng.uniform(-1.0, 1.0, int(prismatic.sum()))
        out.append((q, rng.normal(0, 1, s.n), rng.normal(0, 1, s.n), rng.normal(0, 1, s.n)))
    return out
