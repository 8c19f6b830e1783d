"""Desired task-space trajectories with analytic first and second derivatives.

A trajectory maps an array of times (s) to an (N, nx + 2m) array of rows [x_d, xd_d, xdd_d]:
the layout of the laws' reference input ``r`` (:mod:`controller.laws.base`). The path moves
the task's position components (m, m/s, m/s2); a task with an orientation holds the tip's
``orientation`` (a unit quaternion w, x, y, z) with zero angular velocity and acceleration.
Evaluation is vectorised, so that the co-simulation master samples a whole block of steps in
one call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from robocosim.keys import Fail, Key, Number, Numbers, Text, read_all


@dataclass(frozen=True)
class Circle:
    """x_d(t) = center + radius [cos(omega t + phase), sin(omega t + phase)] (planar).

    The paper's Sec. V trajectory is ``Circle((1.6754, 3.9950), 0.3, pi)``. For n > 2 the
    circle lies in the plane of the first two task coordinates and the others stay at
    ``center``.
    """

    center: tuple[float, ...]
    radius: float
    omega: float
    phase: float = 0.0
    orientation: tuple[float, float, float, float] | None = None

    def __post_init__(self):
        if len(self.center) < 2:
            raise ValueError(f"circle: expected a center with at least 2 coordinates, "
                             f"got {len(self.center)}")
        for name in ("radius", "omega", "phase"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"circle: expected a finite {name}, got {getattr(self, name)}")
        _check_orientation(self.orientation)

    @property
    def n(self) -> int:
        """Position coordinates."""
        return len(self.center)

    def extent(self) -> float:
        """The largest distance between two points of the path: the diameter (m)."""
        return 2.0 * abs(self.radius)

    def sample(self, t) -> np.ndarray:
        """Rows [x_d, xd_d, xdd_d] at the times ``t`` (s)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        n, w, rho = self.n, self.omega, self.radius
        ang = w * t + self.phase
        c, s = np.cos(ang), np.sin(ang)
        out = np.zeros((t.size, 3 * n))
        out[:, :n] = self.center
        out[:, 0] += rho * c
        out[:, 1] += rho * s
        out[:, n] = -rho * w * s
        out[:, n + 1] = rho * w * c
        out[:, 2 * n] = -rho * w * w * c
        out[:, 2 * n + 1] = -rho * w * w * s
        return with_orientation(out, n, self.orientation)


@dataclass(frozen=True)
class PointToPoint:
    """Minimum-jerk move from ``start`` to ``goal`` over [t0, t0 + duration], then hold.

    x_d = start + (goal - start) p(tau), tau = (t - t0) / duration clipped to [0, 1],
    p(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5: velocity and acceleration are zero at both ends,
    so the reference is twice continuously differentiable. Powers are written as products,
    whose rounding is the same everywhere (numpy's ``tau**3`` is not libm's ``pow``): the
    controller FMU's C trajectory gives the same bits.
    """

    start: tuple[float, ...]
    goal: tuple[float, ...]
    duration: float
    t0: float = 0.0
    orientation: tuple[float, float, float, float] | None = None

    def __post_init__(self):
        if len(self.start) != len(self.goal):
            raise ValueError(f"point_to_point: start has {len(self.start)} coordinates, "
                             f"goal {len(self.goal)}")
        if not self.duration > 0:
            raise ValueError(f"point_to_point: expected a positive duration, "
                             f"got {self.duration}")
        _check_orientation(self.orientation)

    @property
    def n(self) -> int:
        return len(self.start)

    def extent(self) -> float:
        """The largest distance between two points of the path: |goal - start| (m)."""
        return float(np.linalg.norm(np.subtract(self.goal, self.start)))

    def sample(self, t) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        T = self.duration
        tau = np.clip((t - self.t0) / T, 0.0, 1.0)
        moving = (t > self.t0) & (t < self.t0 + T)
        p = tau * tau * tau * (10 - 15 * tau + 6 * (tau * tau))
        dp = np.where(moving, 30 * (tau * tau) * ((1 - tau) * (1 - tau)) / T, 0.0)
        ddp = np.where(moving, 60 * tau * (1 - tau) * (1 - 2 * tau) / (T * T), 0.0)
        delta = np.subtract(self.goal, self.start)
        rows = np.hstack([self.start + np.outer(p, delta), np.outer(dp, delta),
                          np.outer(ddp, delta)])
        return with_orientation(rows, self.n, self.orientation)


def _check_orientation(q) -> None:
    if q is None:
        return
    if len(q) != 4 or not all(math.isfinite(v) for v in q):
        raise ValueError(f"orientation: expected 4 finite numbers (w, x, y, z), got {q}")
    norm = math.sqrt(sum(v * v for v in q))
    if abs(norm - 1.0) > 1e-6:
        raise ValueError(f"orientation: expected a unit quaternion, got norm {norm:.6g}")


def with_orientation(rows: np.ndarray, n: int, orientation) -> np.ndarray:
    """Position rows [x_d (n), xd_d (n), xdd_d (n)] with a held orientation inserted:
    [x_d, quaternion, xd_d, 0 0 0, xdd_d, 0 0 0]."""
    if orientation is None:
        return rows
    N = rows.shape[0]
    zeros = np.zeros((N, 3))
    quat = np.tile(np.asarray(orientation, float), (N, 1))
    return np.hstack([rows[:, :n], quat, rows[:, n:2 * n], zeros, rows[:, 2 * n:], zeros])


KINDS = {"circle": Circle, "point_to_point": PointToPoint}

#: The keys of a scenario's [trajectory] table: ``kind``, then the fields of that kind.
KIND = Key("kind", Text(tuple(KINDS)), "the shape of the desired trajectory x_d(t)")
ORIENTATION = Key("orientation", Numbers(4), "the tip's orientation, held, as a unit "
                  "quaternion (w, x, y, z) in the base frame: required for a task with rx, "
                  "ry, rz, refused otherwise", default=None, default_text="none")
FIELDS: dict[str, tuple[Key, ...]] = {
    "circle": (
        Key("center", Numbers("n"), "centre (the task's position components); a circle in "
            "the plane of the first two, the others held at their centre value", "m"),
        Key("radius", Number(positive=True), "radius", "m"),
        Key("omega", Number(), "angular rate (negative: clockwise)", "rad/s"),
        Key("phase", Number(), "angle at t = 0, from the first task axis", "rad",
            default=0.0),
        ORIENTATION,
    ),
    "point_to_point": (
        Key("start", Numbers("n"), "where the move starts (the task's position components)",
            "m"),
        Key("goal", Numbers("n"), "where it ends and holds", "m"),
        Key("duration", Number(positive=True), "length of the minimum-jerk move", "s"),
        Key("t0", Number(), "when the move starts", "s", default=0.0),
        ORIENTATION,
    ),
}


def _value_error(key: str, message: str):
    raise ValueError(f"trajectory.{key}: {message}")


def from_mapping(spec: Mapping, n: int | None = None, fail: Fail = _value_error,
                 orientation: bool | None = None):
    """A trajectory from a scenario table ``{"kind": "circle", "center": [...], ...}``.

    ``n`` is the number of position coordinates the vectors must have (None: any, at least
    1); ``orientation`` whether the task has one (None: either); ``fail(key, message)`` is
    called (and raises) for an unknown kind or a bad field.

    Raises
    ------
    ValueError
        From the default ``fail``, naming ``trajectory.<key>``.
    """
    kind = KIND.read(spec, fail)
    fields = FIELDS[kind]
    ctx = {"n": n} if n is not None else {}
    values = read_all({k: v for k, v in spec.items() if k != "kind"}, fields, fail, "", ctx)
    if kind == "circle" and len(values["center"]) < 2:
        fail("center", f"expected at least 2 coordinates, got {len(values['center'])}")
    if kind == "point_to_point" and len(values["start"]) != len(values["goal"]):
        fail("goal", f"expected {len(values['start'])} coordinates like start, got "
                     f"{len(values['goal'])}")
    if orientation is not None and orientation != (values["orientation"] is not None):
        fail("orientation", "expected a held orientation (a unit quaternion w, x, y, z) for "
                            "a task with rx, ry, rz" if orientation else
                            "the task has no orientation (rx, ry, rz); remove it")
    try:
        return KINDS[kind](**{k: tuple(v) if isinstance(v, list) else v
                              for k, v in values.items()})
    except ValueError as exc:
        fail("orientation", str(exc).split(": ", 1)[-1])
