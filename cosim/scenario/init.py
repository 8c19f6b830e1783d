"""A runnable scenario for a derived robot (``robocosim scenario init DIR --law LAW``).

- The circle: its centre is f(q_c) at the configuration q_c, among ``SAMPLES`` random ones,
  whose Jacobian has the largest smallest singular value (the farthest from a singularity);
  it lies in the plane of the first two task coordinates (the others stay at the centre's),
  with radius 0.15 sigma_min(J(q_c)) x 1 rad, halved until the smallest singular value
  stays above half of sigma_min(J(q_c)) all along it (inverse kinematics by Newton steps,
  continued around the circle); one turn every ``PERIOD`` seconds.
- The initial pose: the circle's start moved ``offset`` (default 3 cm, at most half the
  radius) outward, solved for q by the same Newton steps.
- The initial estimates: each a_k entry off by +-``kinematic_error`` (default 20 %,
  alternating signs), ahat_d = 0 as in the paper.
- The gains: alpha = lambda_c = ``rate`` (``controller.design.design_for_rate``, what
  ``robocosim design --rate`` prints); beta = BETA. For Controller I, K = kappa M(q_c) with
  kappa = INNER * rate: the joint-space loop of s runs INNER times faster than the task loop
  and at the same rate in every direction near the circle. (The constant K = k I that
  ``robocosim design`` gives for the rate, k = rate max lambda_max(M), is too weak against
  gravity on an arm whose inertia is far from isotropic, and a k large enough is unstable at
  a 5 ms sampling period in the light directions.) The adaptation gains are multiples of I
  scaled by the largest squared norm of a regressor column along the circle (q, qd on the
  circle, qr = qd): Gamma_d = lambda_max(M(q_c)) (kappa / 2)^2 / max_j |Y_d[:, j]|^2 I, so
  that the linearised loop of s and the estimate error (M s' = -K s + Y_d a~,
  a~' = -Gamma_d Y_d^T s) has a natural frequency of about kappa / 2 at most, and
  Gamma_k = (rate / 2) / max_j |Y_k[:, j]|^2 I, an adaptation no faster than rate / 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controller import design, laws, robots
from robocosim.errors import ScenarioError

SAMPLES = 400
PERIOD = 4.0
BETA = 0.5
INNER = 10.0
SEED = 1


@dataclass(frozen=True)
class InitOptions:
    law: str = "controller1"
    rate: float = 5.0
    kinematic_error: float = 0.2
    offset: float = 0.03
    duration: float = 10.0


def _sample_q(model, count: int, rng) -> np.ndarray:
    return rng.uniform(-math.pi, math.pi, size=(count, model.n))


def _sigma_min(model, q, a_k) -> float:
    return float(np.linalg.svd(robots.jacobian(model.token, q, a_k), compute_uv=False)[-1])


def _solve(model, q, x, a_k, iterations: int = 50) -> np.ndarray:
    """q with f(q) = x by Newton steps from ``q``; ScenarioError when they do not converge."""
    q = np.array(q, dtype=float)
    for _ in range(iterations):
        err = x - robots.fkine(model.token, q, a_k)
        if np.abs(err).max() < 1e-12:
            return q
        q = q + np.linalg.lstsq(robots.jacobian(model.token, q, a_k), err, rcond=None)[0]
    raise ScenarioError(f"scenario init: the inverse kinematics of {model.name} did not "
                        f"converge near x = {np.round(x, 4).tolist()}; expected a reachable "
                        "circle")


def _circle_points(center, radius, n_points=64):
    out = []
    for k in range(n_points + 1):
        x = np.array(center, dtype=float)
        angle = 2 * math.pi * k / n_points
        x[0] += radius * math.cos(angle)
        x[1] += radius * math.sin(angle)
        out.append(x)
    return out


def circle(model, a_k):
    """(q_c, centre, radius, q at the circle's points) as in the module docstring."""
    rng = np.random.default_rng(SEED)
    qs = _sample_q(model, SAMPLES, rng)
    scores = [_sigma_min(model, q, a_k) for q in qs]
    q_c = qs[int(np.argmax(scores))]
    best = max(scores)
    center = robots.fkine(model.token, q_c, a_k)
    radius = 0.15 * best
    for _ in range(6):
        try:
            q, path = q_c, []
            for x in _circle_points(center, radius):
                q = _solve(model, q, x, a_k)
                path.append(q)
            if min(_sigma_min(model, q, a_k) for q in path) >= 0.5 * best:
                return q_c, center, radius, path
        except ScenarioError:
            pass
        radius *= 0.5
    raise ScenarioError(f"scenario init: no circle around f(q_c) of {model.name} stays away "
                        "from singularities; expected a non-degenerate arm")


def _path_states(model, path, center, radius, a_k):
    """(q, qd, qdd) at the circle's points, tracking it at one turn per PERIOD."""
    w = 2 * math.pi / PERIOD
    out = []
    for k, q in enumerate(path[:-1]):
        angle = 2 * math.pi * k / (len(path) - 1)
        xd = np.zeros(model.n)
        xdd = np.zeros(model.n)
        xd[:2] = radius * w * np.array([-math.sin(angle), math.cos(angle)])
        xdd[:2] = -radius * w * w * np.array([math.cos(angle), math.sin(angle)])
        J = robots.jacobian(model.token, q, a_k)
        qd = np.linalg.solve(J, xd)
        qdd = np.linalg.solve(J, xdd - robots.jacobian_dot(model.token, q, qd, a_k) @ qd)
        out.append((q, qd, qdd))
    return out


def adaptation_gains(model, states, M_c, kappa: float, rate: float) -> tuple[float, float]:
    """(gamma_d, gamma_k): Gamma_d = gamma_d I, Gamma_k = gamma_k I (module docstring)."""
    yd = yk = 0.0
    for q, qd, qdd in states:
        yd = max(yd, float((robots.Y_d(model.token, q, qd, qd, qdd) ** 2).sum(axis=0).max()))
        yk = max(yk, float((robots.Y_k(model.token, q, qd) ** 2).sum(axis=0).max()))
    return float(np.linalg.eigvalsh(M_c)[-1]) * (kappa / 2) ** 2 / yd, rate / 2 / yk


def scenario(model, robot_ref: str, plant_fmu: str, ports: str, options: InitOptions) -> dict:
    """The scenario table (to be written as TOML)."""
    if options.law not in laws.LAWS:
        raise ScenarioError(f"--law: unknown law {options.law!r}; expected one of "
                            f"{sorted(laws.LAWS)}")
    a_d, a_k = model.true_parameters()
    q_c, center, radius, path = circle(model, a_k)
    q_start = path[0]
    offset = min(options.offset, 0.5 * radius)
    x0 = np.array(center, dtype=float)
    x0[0] += radius + offset
    q0 = _solve(model, q_start, x0, a_k)
    signs = np.array([1.0 if i % 2 == 0 else -1.0 for i in range(model.n_ak)])
    ahat_k = a_k * (1.0 + options.kinematic_error * signs)
    d = design.design_for_rate(options.rate)
    kappa = INNER * options.rate
    M_c = robots.inertia(model.token, q_c, a_d)
    K = kappa * 0.5 * (M_c + M_c.T)
    spec = laws.get(options.law)
    Gamma_d, Gamma_k = adaptation_gains(model, _path_states(model, path, center, radius, a_k),
                                        M_c, kappa, options.rate)
    gains = {"K": K.tolist(), "alpha": d.alpha, "beta": BETA, "Gamma_d": Gamma_d,
             "Gamma_k": Gamma_k, "lambda_c": d.lambda_c}
    law = {"name": spec.name, **{g.name: gains[g.name] for g in spec.gains if g.name in gains}}
    initial = {"q": q0.tolist(), "ahat_k": ahat_k.tolist()}
    if spec.adapts_dynamics:
        initial["ahat_d"] = [0.0] * model.n_ad
    return {
        "name": f"{model.name}_{spec.name}",
        "description": (f"{spec.title} on the derived robot {model.name}: a circle of "
                        f"{radius:.4g} m, start {offset:.3g} m off it, a_k off by "
                        f"+-{100 * options.kinematic_error:g} %, rate {options.rate:g} /s"),
        "robot": robot_ref, "duration": options.duration, "step": 0.005,
        "plant": {"fmu": plant_fmu, "ports": ports},
        "law": law,
        "trajectory": {"kind": "circle", "center": [float(v) for v in center],
                       "radius": float(radius), "omega": 2 * math.pi / PERIOD},
        "initial": initial,
    }
