"""A runnable scenario for a derived robot (``robocosim scenario init DIR --law LAW``).

- The circle: its centre is f(q_c) at the configuration q_c, among ``SAMPLES`` random ones,
  whose Jacobian has the largest smallest singular value (the farthest from a singularity);
  it lies in the plane of the first two position components (the others stay at the
  centre's), with radius 0.15 sigma_min(J(q_c)) x 1 rad, halved until the smallest singular
  value stays above half of sigma_min(J(q_c)) all along it (inverse kinematics by Newton
  steps, continued around the circle); one turn every ``PERIOD`` seconds. A task with an
  orientation holds the tip's orientation at q_c all along.
- Joint ranges: where the description gives a joint's limits, q_c is drawn inside them (the
  most central of the samples within ``NEAR_BEST`` of the best sigma_min), and
  every configuration of the circle and the start stays inside them less ``LIMIT_MARGIN``
  of the range at each end (a circle that leaves them is halved like one that nears a
  singularity; a start that leaves them is refused).
- The initial pose: the circle's start moved ``offset`` (default 3 cm, at most half the
  radius) outward, and for an orientation task turned ``TURN`` rad about the first base
  axis, solved for q by the same Newton steps.
- The initial estimates: each a_k entry off by +-``kinematic_error`` (default 20 %,
  alternating signs), ahat_d = 0 as in the paper.
- The gains: :mod:`cosim.scenario.gains`, from the linear analysis along the circle.
- A redundant arm (m < n) gets the null-space term ``posture``: nu = -``NULL_GAIN``
  (q - q_start), so that the self-motion stays near where it starts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controller import laws
from controller.rotations import quaternion, rotation_vector
from robocosim.errors import ScenarioError
from robocosim.names import identifier

SAMPLES = 400
PERIOD = 4.0
SEED = 1
TURN = 0.1
NULL_GAIN = 1.0
#: The part of a joint's range kept clear at each end by the circle and the start.
LIMIT_MARGIN = 0.1
#: With joint ranges, q_c is the most central of the samples within this ratio of the best
#: sigma_min.
NEAR_BEST = 0.9


@dataclass(frozen=True)
class InitOptions:
    law: str = "controller1"
    rate: float = 5.0
    kinematic_error: float = 0.2
    offset: float = 0.03
    duration: float = 10.0


def ranges(model) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) the circle and the start keep each joint in: its range (the
    description's limits) less LIMIT_MARGIN of it at each end; -inf, inf without one."""
    lower = np.full(model.n, -np.inf)
    upper = np.full(model.n, np.inf)
    for i, (lo, hi) in enumerate(model.joint_limits or ()):
        if math.isfinite(lo) and math.isfinite(hi):
            lower[i], upper[i] = lo + LIMIT_MARGIN * (hi - lo), hi - LIMIT_MARGIN * (hi - lo)
    return lower, upper


def inside(q, bounds) -> bool:
    lower, upper = bounds
    return bool(np.all(q >= lower) and np.all(q <= upper))


def _sample_q(model, count: int, rng) -> np.ndarray:
    q = rng.uniform(-math.pi, math.pi, size=(count, model.n))
    for i in range(model.n):
        if model.joint_kind(i) == "prismatic":
            q[:, i] = rng.uniform(-0.5, 0.5, size=count)
    lower, upper = ranges(model)
    for i in np.flatnonzero(np.isfinite(lower) & np.isfinite(upper)):
        # the same draws, mapped onto the joint's range (within [-half, half] if it overlaps)
        half = 0.5 if model.joint_kind(i) == "prismatic" else math.pi
        lo, hi = max(lower[i], -half), min(upper[i], half)
        if lo > hi:
            lo, hi = lower[i], upper[i]
        q[:, i] = lo + (q[:, i] + half) / (2 * half) * (hi - lo)
    return q


def _sigma_min(model, q, a_k) -> float:
    return float(np.linalg.svd(model.jacobian(q, a_k), compute_uv=False)[-1])


def pose_error(model, q, a_k, x, R) -> np.ndarray:
    """[x - f(q), rotation vector of R R(q)^T] (the orientation rows for a pose task)."""
    err = np.asarray(x, float) - model.fkine(q, a_k)
    if model.orientation:
        err = np.concatenate([err, rotation_vector(R @ model.rotation(q).T)])
    return err


def solve(model, q, x, a_k, R=None, iterations: int = 60) -> np.ndarray:
    """q with f(q) = x (and orientation R) by Newton steps from ``q``; ScenarioError when
    they do not converge."""
    q = np.array(q, dtype=float)
    for _ in range(iterations):
        err = pose_error(model, q, a_k, x, R)
        if np.abs(err).max() < 1e-12:
            return q
        q = q + np.linalg.lstsq(model.jacobian(q, a_k), err, rcond=None)[0]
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
    """(q_c, centre, radius, R_c, q at the circle's points) as in the module docstring."""
    if model.m_pos < 2:
        raise ScenarioError(f"scenario init: the task of {model.name} has "
                            f"{model.m_pos} position component; a circle needs two")
    rng = np.random.default_rng(SEED)
    bounds = ranges(model)
    qs = _sample_q(model, SAMPLES, rng)
    scores = np.array([_sigma_min(model, q, a_k) for q in qs])
    best = float(scores.max())
    q_c = qs[int(np.argmax(scores))]
    lower, upper = bounds
    ranged = np.isfinite(lower) & np.isfinite(upper)
    if ranged.any():
        # among the near-best (within NEAR_BEST of the largest sigma_min), the one nearest
        # the middle of the ranges, so that the circle has room in every joint
        lo, hi = lower[ranged], upper[ranged]
        off = np.abs((qs[:, ranged] - 0.5 * (lo + hi)) / np.maximum(0.5 * (hi - lo), 1e-12))
        near = np.flatnonzero(scores >= NEAR_BEST * best)
        pick = near[int(np.argmin(off[near].max(axis=1)))]
        q_c, best = qs[pick], float(scores[pick])
    center = model.fkine(q_c, a_k)
    R_c = model.rotation(q_c) if model.orientation else None
    radius = 0.15 * best
    for _ in range(6):
        try:
            q, path = q_c, []
            for x in _circle_points(center, radius):
                q = solve(model, q, x, a_k, R_c)
                path.append(q)
            if (min(_sigma_min(model, q, a_k) for q in path) >= 0.5 * best
                    and all(inside(q, bounds) for q in path)):
                return q_c, center, radius, R_c, path
        except ScenarioError:
            pass
        radius *= 0.5
    raise ScenarioError(f"scenario init: no circle around f(q_c) of {model.name} stays away "
                        "from singularities and inside the joints' ranges; expected a "
                        "non-degenerate arm")


def path_states(model, path, radius, a_k):
    """(q, qd, qdd) at the circle's points, tracking it at one turn per PERIOD."""
    w = 2 * math.pi / PERIOD
    out = []
    for k, q in enumerate(path[:-1]):
        angle = 2 * math.pi * k / (len(path) - 1)
        xd = np.zeros(model.m)
        xdd = np.zeros(model.m)
        xd[:2] = radius * w * np.array([-math.sin(angle), math.cos(angle)])
        xdd[:2] = -radius * w * w * np.array([math.cos(angle), math.sin(angle)])
        J = model.jacobian(q, a_k)
        qd = np.linalg.lstsq(J, xd, rcond=None)[0]
        qdd = np.linalg.lstsq(J, xdd - model.jacobian_dot(q, qd, a_k) @ qd, rcond=None)[0]
        out.append((q, qd, qdd))
    return out


def _turn(R, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]) @ R


def scenario(model, robot_ref: str, plant_fmu: str, ports: str, options: InitOptions,
             level: int = 0) -> dict:
    """The scenario table (to be written as TOML); ``level`` as in
    :func:`cosim.scenario.gains.choose`."""
    from cosim.scenario import gains as design

    if options.law not in laws.LAWS:
        raise ScenarioError(f"--law: unknown law {options.law!r}; expected one of "
                            f"{sorted(laws.LAWS)}")
    spec = laws.get(options.law)
    a_d, a_k = model.true_parameters()
    q_c, center, radius, R_c, path = circle(model, a_k)
    offset = min(options.offset, 0.5 * radius)
    x0 = np.array(center, dtype=float)
    x0[0] += radius + offset
    R0 = _turn(R_c, TURN) if model.orientation else None
    q0 = solve(model, path[0], x0, a_k, R0)
    lower, upper = ranges(model)
    if not inside(q0, (lower, upper)):
        bad = int(np.flatnonzero((q0 < lower) | (q0 > upper))[0])
        raise ScenarioError(f"scenario init: the start pose puts joint "
                            f"{model.joint_names[bad]} at {q0[bad]:.4g}, outside "
                            f"[{lower[bad]:.4g}, {upper[bad]:.4g}] (its range less "
                            f"{100 * LIMIT_MARGIN:g} % at each end); expected a smaller "
                            "--offset")
    signs = np.array([1.0 if i % 2 == 0 else -1.0 for i in range(model.n_ak)])
    ahat_k = a_k * (1.0 + options.kinematic_error * signs)
    chosen = design.choose(spec, model, a_d, a_k, q0, path_states(model, path, radius, a_k),
                           options, level, ahat_k)
    law = {"name": spec.name, **chosen.gains}
    if model.redundant:
        law["null_space"] = {"kind": "posture", "gain": NULL_GAIN,
                             "posture": [float(v) for v in path[0]]}
    initial = {"q": q0.tolist(), "ahat_k": ahat_k.tolist()}
    if spec.adapts_dynamics:
        initial["ahat_d"] = ((1.0 - design.dynamic_mismatch(spec)) * a_d).tolist()
    trajectory = {"kind": "circle", "center": [float(v) for v in center],
                  "radius": float(radius), "omega": 2 * math.pi / PERIOD}
    if model.orientation:
        trajectory["orientation"] = [float(v) for v in quaternion(R_c)]
    turned = f", turned {TURN:g} rad" if model.orientation else ""
    mismatch = design.dynamic_mismatch(spec)
    dynamic = ("" if not spec.adapts_dynamics else ", ahat_d = 0" if mismatch == 1.0 else
               f", ahat_d = {1.0 - mismatch:g} a_d (a positive-definite M_hat)")
    return {
        "name": scenario_name(model.name, spec.name),
        "description": (f"{spec.title} on the derived robot {model.name}: a circle of "
                        f"{radius:.4g} m, start {offset:.3g} m off it{turned}, a_k off by "
                        f"+-{100 * options.kinematic_error:g} %{dynamic}, rate "
                        f"{options.rate:g} /s"
                        f"; {chosen.note}"),
        "robot": robot_ref, "duration": options.duration, "step": design.STEP,
        "plant": {"fmu": plant_fmu, "ports": ports},
        "law": law,
        "trajectory": trajectory,
        "initial": initial,
    }


def scenario_name(robot: str, law: str) -> str:
    """The scenario's name (it names the run folder): the robot's name as an identifier
    (:func:`robocosim.names.identifier`; any name a description may give), then the law,
    within the 100 characters of a plain name, starting with a letter or a digit."""
    stem = identifier(robot).lstrip("_") or "robot"
    return f"{stem[:99 - len(law)]}_{law}"
