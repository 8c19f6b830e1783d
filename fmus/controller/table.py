"""The controller FMU's variable table, written from a law's parameters and a trajectory.

Every gain, initial estimate and trajectory field becomes a parameter whose start value is
the one given, so that the FMU reproduces its scenario with no value set. Matrices become
one parameter per entry (``K[1,2]``, FMI's structured naming, 1-based); the C side stores
them row-major (``gains.K[1]``). Inputs are the measurement y = [q, qd, x, xd] (and the
reference r = [x_d, xd_d, xdd_d] when it comes from outside), starting at the values given
(the plant's initial outputs, so that a master that steps before it first sets the inputs
still gives the law a state a plant can have), or 0; outputs are the command, the
estimates theta_k, dx, dx', s, det J_hat, the projection bits and the law's status (and the
reference when it is computed inside). Each output declares the inputs it depends on
directly (``depends_on``): the command, s and the diagnostics depend on the inputs of the
same step, the estimates and the internal reference on none.
"""

from __future__ import annotations

import math
import sys
from typing import Mapping

import numpy as np

from controller.laws.gains import Matrix, ProjectionTable
from controller.laws.spec import LawSpec
from controller.trajectories import Circle, PointToPoint
from robocosim.errors import BuildError
from robocosim.keys import Number

#: The C spelling of an unbounded side of the projection's box (fmus/controller/c/model.c).
NO_BOUND = sys.float_info.max


#: The laws that have a C implementation: ``<name>_step`` in ``c/law.h``.
C_LAWS = ("controller1", "controller2", "estimated_inertia", "transpose_jacobian",
          "velocity_controller1", "velocity_controller2")

UNITS = {
    "rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1}, "m": {"m": 1}, "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2}, "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1}, "N.s/m": {"kg": 1, "s": -1},
    "1/s": {"s": -1}, "s": {"s": 1},
}

_SIGNALS_Y = (("q", "rad", "Joint angle"), ("qd", "rad/s", "Joint velocity"),
              ("x", "m", "Task-space position (sensor)"),
              ("xd", "m/s", "Task-space velocity (sensor)"))
_SIGNALS_R = (("x_d", "m", "Desired task-space position"),
              ("xd_d", "m/s", "Desired task-space velocity"),
              ("xdd_d", "m/s2", "Desired task-space acceleration"))


def _row(name, causality, field, description, unit=None, **extra) -> dict:
    row = {"name": name, "causality": causality, "c_field": field, "description": description}
    if unit is not None:
        row["unit"] = unit
    row.update(extra)
    return row


def measurement_names(n: int) -> list[str]:
    """The names of the inputs y = [q, qd, x, xd]: q1..qn, qd1..qdn, x1..xn, xd1..xdn."""
    return [f"{sig}{i}" for sig, _, _ in _SIGNALS_Y for i in range(1, n + 1)]


def reference_names(n: int) -> list[str]:
    """The names of r = [x_d, xd_d, xdd_d]: x_d1..x_dn, xd_d1.., xdd_d1.."""
    return [f"{sig}{i}" for sig, _, _ in _SIGNALS_R for i in range(1, n + 1)]


def command_names(n: int, command: str) -> list[str]:
    """tau1..taun (torque laws) or qd1_cmd..qdn_cmd (velocity laws)."""
    return [f"tau{i}" if command == "torque" else f"qd{i}_cmd" for i in range(1, n + 1)]


def inputs(n: int, reference_inputs: bool,
           starts: Mapping[str, float] | None = None) -> list[dict]:
    """y (and r when it comes from outside), each starting at ``starts[name]`` or 0.

    Raises
    ------
    BuildError
        ``starts`` names something other than an input, or a value that is not finite.
    """
    rows, starts = [], dict(starts or {})
    groups = [("y", _SIGNALS_Y)] + ([("r", _SIGNALS_R)] if reference_inputs else [])
    for array, signals in groups:
        for s, (sig, unit, text) in enumerate(signals):
            rows += [_row(f"{sig}{i}", "input", f"{array}[{s * n + i - 1}]",
                          f"{text} {i}", unit, start=0.0) for i in range(1, n + 1)]
    unknown = sorted(set(starts) - {row["name"] for row in rows})
    if unknown:
        raise BuildError(f"input start values for {unknown}: the controller has no such "
                         f"inputs; expected some of {[row['name'] for row in rows]}")
    for row in rows:
        value = starts.get(row["name"], 0.0)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise BuildError(f"input start value {row['name']} = {value!r}: expected a "
                             "finite number")
        row["start"] = float(value)
    return rows


def outputs(n: int, n_ad: int, n_ak: int, command: str, adapts_dynamics: bool,
            reference_inputs: bool) -> list[dict]:
    """The command, the estimates, the diagnostics, the status (and the reference)."""
    y = measurement_names(n)
    every = y + (reference_names(n) if reference_inputs else [])
    unit, what = ("N.m", "Joint torque") if command == "torque" else (
        "rad/s", "Joint-velocity command")
    rows = [_row(name, "output", f"u[{i}]", f"{what} {i + 1}: u_k, held over [t_k, t_k + h]",
                 unit, depends_on=every) for i, name in enumerate(command_names(n, command))]
    offset = n_ad if adapts_dynamics else 0
    if adapts_dynamics:
        rows += [_row(f"ahat_d{i}", "output", f"theta[{i - 1}]",
                      f"Dynamic estimate {i} at t_k (before this step's update)", depends_on=[])
                 for i in range(1, n_ad + 1)]
    rows += [_row(f"ahat_k{i}", "output", f"theta[{offset + i - 1}]",
                  f"Kinematic estimate {i} at t_k (before this step's update)", depends_on=[])
             for i in range(1, n_ak + 1)]
    for s, (sig, unit_, text, deps) in enumerate((
            ("dx", "m", "Task-space error x - x_d", ("x", "x_d")),
            ("dxd", "m/s", "Task-space velocity error xd - xd_d", ("xd", "xd_d")),
            ("s", "rad/s", "Sliding vector s = qd - qr_d (8)", None))):
        for i in range(1, n + 1):
            own = every if deps is None else [d for d in (f"{deps[0]}{i}", f"{deps[1]}{i}")
                                              if d in every]
            rows.append(_row(f"{sig}{i}", "output", f"diag[{s * n + i - 1}]", f"{text}, {i}",
                             unit_, depends_on=own))
    rows.append(_row("det_J_hat", "output", f"diag[{3 * n}]", "det J(q, ahat_k)",
                     depends_on=y[:n]))
    rows.append(_row("projected", "output", "projected", "Projection bits this step: 1 box, "
                     "2 det floor (Remark 4)", type="Int32", depends_on=every))
    rows.append(_row("status", "output", "status", "Law status: 0 ok, 1 non-finite command or "
                     "estimate, 2 near-singular J_hat", type="Int32", depends_on=every))
    if not reference_inputs:
        rows += [_row(f"{sig}{i}", "output", f"r[{s * n + i - 1}]", f"{text} {i}, r(t_k)",
                      unit_, depends_on=[])
                 for s, (sig, unit_, text) in enumerate(_SIGNALS_R) for i in range(1, n + 1)]
    return rows


def _matrix(name: str, value: np.ndarray, field: str, text: str, unit=None) -> list[dict]:
    rows = value.shape[0]
    return [_row(f"{name}[{i + 1},{j + 1}]", "parameter", f"{field}[{i * rows + j}]",
                 f"{text}, entry ({i + 1}, {j + 1})", unit, start=float(value[i, j]))
            for i in range(rows) for j in range(rows)]


def gains(spec: LawSpec, params) -> list[dict]:
    """The law's gains (``spec.gains``) as parameters: a number with its bounds and unit, a
    matrix one entry each (row-major in C), the projection as :func:`projection`."""
    rows = []
    for key in spec.gains:
        value, field = getattr(params, key.name), f"gains.{key.name}"
        if isinstance(key.kind, Matrix):
            rows += _matrix(key.name, value, field, key.meaning, key.unit or None)
        elif isinstance(key.kind, ProjectionTable):
            rows += projection(value)
        elif isinstance(key.kind, Number):
            bounds = {k: v for k, v in (("min", key.kind.minimum), ("max", key.kind.maximum))
                      if v is not None}
            rows.append(_row(key.name, "parameter", field, key.meaning, key.unit or None,
                             start=float(value), positive=key.kind.positive, **bounds))
        else:
            raise BuildError(f"gain {key.name} of {spec.name}: expected a number, a matrix "
                             f"or the projection, got {type(key.kind).__name__}")
    return rows


def projection(proj) -> list[dict]:
    """Remark 4's projection: on/off, the det floor and the box (+-DBL_MAX: no bound)."""
    rows = [_row("projection.enabled", "parameter", "gains.projection.enabled",
                 "Remark 4 projection of ahat_k: 0 off, 1 on", type="Int32",
                 start=int(bool(proj.enabled)), min=0, max=1),
            _row("projection.det_floor", "parameter", "gains.projection.det_floor",
                 "Smallest |det J_hat| the adaptation may reach", start=float(proj.det_floor),
                 min=0.0)]
    for side, values in (("lower", proj.lower), ("upper", proj.upper)):
        for i, v in enumerate(values, start=1):
            start = float(v) if math.isfinite(v) else math.copysign(NO_BOUND, v)
            rows.append(_row(f"projection.{side}[{i}]", "parameter",
                             f"projection_{side}[{i - 1}]",
                             f"Box of ahat_k{i}, {side} side (+-1.7976931348623157e308: none)",
                             start=start))
    return rows


def initial(theta0: np.ndarray, n_ad: int, adapts_dynamics: bool) -> list[dict]:
    """theta_0 = [ahat_d(0), ahat_k(0)] as ``initial.ahat_d[i]`` and ``initial.ahat_k[i]``."""
    d = n_ad if adapts_dynamics else 0
    rows = [_row(f"initial.ahat_d[{i + 1}]", "parameter", f"theta_start[{i}]",
                 f"Initial dynamic estimate {i + 1}", start=float(theta0[i])) for i in range(d)]
    rows += [_row(f"initial.ahat_k[{i + 1}]", "parameter", f"theta_start[{d + i}]",
                  f"Initial kinematic estimate {i + 1}", start=float(theta0[d + i]))
             for i in range(theta0.size - d)]
    return rows


def trajectory(traj: Circle | PointToPoint) -> list[dict]:
    """The trajectory's fields as parameters ``trajectory.center[1]``, ``trajectory.radius``..."""
    if isinstance(traj, Circle):
        rows = [_row(f"trajectory.center[{i + 1}]", "parameter", f"circle.center[{i}]",
                     f"Centre of the circle, coordinate {i + 1}", "m", start=float(c))
                for i, c in enumerate(traj.center)]
        return rows + [
            _row("trajectory.radius", "parameter", "circle.radius", "Radius of the circle",
                 "m", start=float(traj.radius)),
            _row("trajectory.omega", "parameter", "circle.omega", "Angular rate on the circle",
                 "rad/s", start=float(traj.omega)),
            _row("trajectory.phase", "parameter", "circle.phase", "Angle at t = 0", "rad",
                 start=float(traj.phase))]
    rows = []
    for side, values in (("start", traj.start), ("goal", traj.goal)):
        rows += [_row(f"trajectory.{side}[{i + 1}]", "parameter",
                      f"point_to_point.{side}[{i}]", f"Move's {side}, coordinate {i + 1}",
                      "m", start=float(v)) for i, v in enumerate(values)]
    return rows + [
        _row("trajectory.duration", "parameter", "point_to_point.duration",
             "Duration of the minimum-jerk move", "s", start=float(traj.duration),
             positive=True),
        _row("trajectory.t0", "parameter", "point_to_point.t0", "Start of the move", "s",
             start=float(traj.t0))]


def sample_period(step: float) -> dict:
    return _row("sample_period", "parameter", "sample_period", "Sampling period h: the law's "
                "Euler step; a communication step is a whole number of them", "s",
                start=float(step), positive=True)


def units_of(rows: list[dict]) -> dict[str, dict[str, int]]:
    """The [units] table for the units the rows use."""
    used = {row["unit"] for row in rows if "unit" in row}
    return {name: exponents for name, exponents in UNITS.items() if name in used}
