"""Law parameters and states the C laws are checked on against the numba kernels.

For an arm of :mod:`tests.native.conftest`: random gains (symmetric positive definite), with
the projection off or on (a box around the true a_k and a det floor near the estimate's own
|det J|, so that the restoration, the rate's projection and the box all act at some states),
and for a redundant arm the "damping" and "posture" null-space terms; states with the sensor
of the true arm (x = f(q), its quaternion, xd = J qd) and a reference near it; and states at
and around singular configurations, on both sides of the singularity verdict.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from controller import laws
from controller.laws.kernels import projection
from controller.robots import kernels
from tests.native.conftest import Arm

#: A law's name -> the gains it takes (besides projection and null_space).
GAINS = {name: [g for g in laws.get(name).gain_names if g not in ("projection", "null_space")]
         for name in laws.LAWS}
H = 0.005


@dataclass(frozen=True)
class Case:
    """One law step: the parameters and its inputs."""

    what: str
    params: tuple
    theta: np.ndarray
    y: np.ndarray
    r: np.ndarray


def model(arm: Arm):
    """What :meth:`LawSpec.make_params` reads of a robot model."""
    d = arm.data
    return SimpleNamespace(n=d.n, m=d.m_pos + 3 * d.orient, n_ad=arm.a_d.size,
                           n_ak=arm.a_k.size, data=d)


def _spd(rng, size: int, scale: float) -> np.ndarray:
    A = rng.standard_normal((size, size))
    return scale * (A @ A.T / size + 0.5 * np.eye(size))


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def gains(arm: Arm, law: str, rng) -> dict:
    """Random gains of ``law`` for ``arm``."""
    d, m = arm.data, arm.data.m_pos + 3 * arm.data.orient
    values = {"K": _spd(rng, m if law == "transpose_jacobian" else d.n, 20.0),
              "lambda_c": float(rng.uniform(2.0, 20.0)), "alpha": float(rng.uniform(2.0, 20.0)),
              "beta": float(rng.uniform(0.0, 1.0)), "Gamma_d": _spd(rng, arm.a_d.size, 50.0),
              "Gamma_k": _spd(rng, arm.a_k.size, 50.0)}
    # the baseline's null-space damping: a square task has none
    values["K_null"] = _spd(rng, d.n, 10.0) if m < d.n else 0.0
    return {g: values[g] for g in GAINS[law]}


def null_spaces(arm: Arm, rng) -> list[tuple[str, dict | None]]:
    """(name, null_space table): none for a square task; damping and posture, each with the
    default floor and a floor that damps nearly everywhere, for a redundant arm."""
    d = arm.data
    if d.m_pos + 3 * d.orient == d.n:
        return [("square", None)]
    posture = rng.uniform(-1.0, 1.0, d.n).tolist()
    return [("damping", {"kind": "damping"}),
            ("damping-wide", {"kind": "damping", "floor": 0.9, "damping": 0.2}),
            ("posture", {"kind": "posture", "gain": 3.0, "posture": posture}),
            ("posture-wide", {"kind": "posture", "gain": 1.5, "posture": posture,
                              "floor": 0.9, "damping": 0.1})]


def sensor(arm: Arm, q, qd, physical=None):
    """(x, xd) of the true arm at (q, qd)."""
    d = arm.data
    mu = kernels.mu_values(d, arm.physical if physical is None else physical)
    return kernels.sensor(d, mu, q, qd)


def reference_near(arm: Arm, x, rng) -> np.ndarray:
    """r = [x_d, xd_d, xdd_d] near x: positions off by centimetres, a quaternion a few degrees
    off, random rates."""
    d = arm.data
    mp, m = d.m_pos, d.m_pos + 3 * d.orient
    x_d = x.copy()
    x_d[:mp] += 0.05 * rng.standard_normal(mp)
    if d.orient:
        x_d[mp:] = _unit(x[mp:] + 0.1 * rng.standard_normal(4))
    return np.concatenate([x_d, 0.3 * rng.standard_normal(m), rng.standard_normal(m)])


def theta_near(arm: Arm, law: str, rng, spread: float = 0.3) -> np.ndarray:
    a_k = arm.a_k * (1.0 + spread * rng.standard_normal(arm.a_k.size))
    if not laws.get(law).adapts_dynamics:
        return a_k
    return np.concatenate([arm.a_d * rng.uniform(0.5, 2.0, arm.a_d.size), a_k])


def box(arm: Arm) -> dict:
    """A box of ahat_k around the true a_k (30 % and 5 cm either way)."""
    a = arm.a_k
    return {"lower": (a - 0.3 * np.abs(a) - 0.05).tolist(),
            "upper": (a + 0.3 * np.abs(a) + 0.05).tolist()}


def make_params(arm: Arm, law: str, values: dict, null_space, projection_table):
    extra = {} if null_space is None else {"null_space": null_space}
    if projection_table is not None:
        extra["projection"] = projection_table
    return laws.get(law).make_params(model(arm), **values, **extra)


def random_cases(arm: Arm, law: str, count: int, seed: int) -> list[Case]:
    """Random states with the projection off and on, for every null-space term."""
    rng = np.random.default_rng(seed)
    d, out = arm.data, []
    for null_name, null_space in null_spaces(arm, rng):
        values = gains(arm, law, rng)
        for k in range(count):
            q = rng.uniform(-np.pi, np.pi, d.n)
            qd = rng.standard_normal(d.n)
            x, xd = sensor(arm, q, qd)
            y = np.concatenate([q, qd, x, xd])
            r = reference_near(arm, x, rng)
            theta = theta_near(arm, law, rng)
            off = make_params(arm, law, values, null_space, None)
            out.append(Case(f"{null_name}, projection off, state {k}", off, theta, y, r))
            table = box(arm)
            ahat_k = np.clip(theta[theta.size - arm.a_k.size:], table["lower"], table["upper"])
            det, _ = projection.abs_det_and_gradient(d, q, ahat_k)
            table["det_floor"] = float(det * rng.uniform(0.3, 1.7))
            on = make_params(arm, law, values, null_space, table)
            out.append(Case(f"{null_name}, projection on, state {k}", on, theta, y, r))
    return out


def _ratio(arm: Arm, q, a_k) -> float:
    """The scale-free singularity measure of the laws: |det J| (or sqrt(det(J J^T))) over
    the product of J's row norms."""
    J = kernels.jacobian(arm.data, q, a_k)
    det = abs(np.linalg.det(J)) if J.shape[0] == J.shape[1] else np.sqrt(
        max(np.linalg.det(J @ J.T), 0.0))
    return det / np.prod(np.linalg.norm(J, axis=1))


def singular_configuration(arm: Arm, rng) -> np.ndarray:
    """A q where J(q, a_k) is singular to within rounding: for a square task a root of det J
    along a random line (bisected to the last bit), for a redundant one the minimum of the
    measure from the stretched arm."""
    from scipy import optimize

    d, a = arm.data, arm.a_k
    if d.m_pos + 3 * d.orient == d.n:
        det = lambda q: np.linalg.det(kernels.jacobian(d, q, a))  # noqa: E731
        for _ in range(50):
            q0, v = rng.uniform(-np.pi, np.pi, d.n), _unit(rng.standard_normal(d.n))
            t = np.linspace(-np.pi, np.pi, 121)
            f = np.array([det(q0 + s * v) for s in t])
            change = np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0)
            if change.size:
                i = int(change[0])
                root = optimize.brentq(lambda s: det(q0 + s * v), t[i], t[i + 1],
                                       xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=500)
                return q0 + root * v
        raise AssertionError(f"{arm.name}: no singular configuration found")
    start = np.zeros(d.n)
    result = optimize.minimize(lambda q: np.log(_ratio(arm, q, a) + 1e-300), start,
                               method="Nelder-Mead",
                               options={"xatol": 1e-14, "fatol": 1e-14, "maxiter": 4000})
    return result.x


def singular_cases(arm: Arm, law: str, seed: int) -> list[Case]:
    """States at a singular configuration and at distances 1e-15 .. 1e-3 from it along a
    random direction (both sides of the verdict), and with ahat_k = 0 (J_hat = 0 in its
    position rows); the projection off, and on with a box that holds 0 and no floor."""
    rng = np.random.default_rng(seed)
    d, out = arm.data, []
    null_name, null_space = null_spaces(arm, rng)[0]
    values = gains(arm, law, rng)
    q_s = singular_configuration(arm, rng)
    v = _unit(rng.standard_normal(d.n))
    a_k = arm.a_k
    ones = np.ones_like(arm.a_d)
    for k, delta in enumerate([0.0, 1e-15, 1e-13, 1e-11, 1e-9, 1e-6, 1e-3]):
        q = q_s + delta * v
        qd = rng.standard_normal(d.n)
        x, xd = sensor(arm, q, qd)
        y = np.concatenate([q, qd, x, xd])
        r = reference_near(arm, x, rng)
        theta = a_k if not laws.get(law).adapts_dynamics else np.concatenate([arm.a_d * ones,
                                                                              a_k])
        params = make_params(arm, law, values, null_space, None)
        out.append(Case(f"{null_name}, {delta:g} from a singular q", params, theta, y, r))
    zero = theta.copy()
    zero[zero.size - a_k.size:] = 0.0
    around_zero = {"lower": (-np.abs(a_k) - 1).tolist(), "upper": (np.abs(a_k) + 1).tolist()}
    for what, table in (("projection off", None),
                        ("projection on, no floor", {**around_zero, "det_floor": 0.0}),
                        ("projection on, a floor", {**around_zero, "det_floor": 0.1})):
        params = make_params(arm, law, values, null_space, table)
        out.append(Case(f"{null_name}, ahat_k = 0, {what}", params, zero, y, r))
    return out


def special_cases(arm: Arm, law: str, seed: int) -> list[Case]:
    """Edge states: no task error at all (x_d = x: a zero rotation vector), velocities that
    overflow (inf and nan inside: the non-finite status, nan through the projection's
    clipping), and for a task with an orientation the reference's quaternion negated (the
    same rotation: the shorter way) and one far from the tip's."""
    rng = np.random.default_rng(seed)
    d, out = arm.data, []
    null_name, null_space = null_spaces(arm, rng)[0]
    values = gains(arm, law, rng)
    mp = d.m_pos
    for k in range(3):
        q, qd = rng.uniform(-np.pi, np.pi, d.n), rng.standard_normal(d.n)
        x, xd = sensor(arm, q, qd)
        y = np.concatenate([q, qd, x, xd])
        theta = theta_near(arm, law, rng, spread=0.05)
        off = make_params(arm, law, values, null_space, None)
        on = make_params(arm, law, values, null_space, {**box(arm), "det_floor": 1e-6})
        r = reference_near(arm, x, rng)
        exact = r.copy()
        exact[:x.size] = x
        out.append(Case(f"{null_name}, x_d = x, state {k}", off, theta, y, exact))
        fast, hasty = y.copy(), r.copy()
        fast[d.n:2 * d.n] *= 1e300
        hasty[x.size:] = np.copysign(1.5e308, r[x.size:])
        for what, params in (("off", off), ("on", on)):
            out.append(Case(f"{null_name}, overflowing qd, projection {what}, state {k}",
                            params, theta, fast, r))
            out.append(Case(f"{null_name}, overflowing xd_d, projection {what}, state {k}",
                            params, theta, y, hasty))
        if d.orient:
            flipped = r.copy()
            flipped[mp:mp + 4] = -x[mp:mp + 4]
            far = r.copy()
            far[mp:mp + 4] = _unit(rng.standard_normal(4))
            out.append(Case(f"{null_name}, -quaternion, state {k}", off, theta, y, flipped))
            out.append(Case(f"{null_name}, a far orientation, state {k}", off, theta, y, far))
    return out
