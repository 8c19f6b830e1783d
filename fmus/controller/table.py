"""The controller FMU's variable table, written from a law's parameters and a trajectory.

Every gain, initial estimate and trajectory field becomes a parameter whose start value is
the one given, so that the FMU reproduces its scenario with no value set. Matrices become
one parameter per entry (``K[1,2]``, FMI's structured naming, 1-based); the C side stores
them row-major (``gains.K[1]``). Inputs are the measurement y = [q, qd, x, xd] (and the
reference r = [x_d, xd_d, xdd_d] when it comes from outside) in the layout of
:mod:`controller.laws.base`: x holds the task's position components, then the tip's unit
quaternion (qw, qx, qy, qz) for a task with an orientation, and xd their rates, then the
angular velocity (wx, wy, wz), as the plant FMU names them. Inputs start at the values given
(the plant's initial outputs, so that a master that steps before it first sets the inputs
still gives the law a state a plant can have), or 0. Outputs are the command, the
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

from controller.laws.base import Sizes
from controller.laws.gains import Matrix, NullSpaceTable, ProjectionTable
from controller.laws.spec import LawSpec
from controller.trajectories import Circle, PointToPoint
from robocosim.errors import BuildError
from robocosim.keys import Number

#: The C spelling of an unbounded side of the projection's box (fmus/controller/c/model.c).
NO_BOUND = sys.float_info.max


#: The laws that have a C implementation -> their code in controller/native/c/laws.h.
C_LAWS = {"controller1": "RC_CONTROLLER1", "controller2": "RC_CONTROLLER2",
          "estimated_inertia": "RC_ESTIMATED_INERTIA",
          "transpose_jacobian": "RC_TRANSPOSE_JACOBIAN",
          "velocity_controller1": "RC_VELOCITY_CONTROLLER1",
          "velocity_controller2": "RC_VELOCITY_CONTROLLER2"}

UNITS = {
    "rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1}, "m": {"m": 1}, "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2}, "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1}, "N.s/m": {"kg": 1, "s": -1},
    "1/s": {"s": -1}, "s": {"s": 1}, "1": {}, "rad/s2": {"rad": 1, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2}, "m2": {"m": 2}, "m3": {"m": 3},
}
#: Units of a joint's q, qd and command (torque, velocity) by its kind.
JOINT_UNITS = {"revolute": ("rad", "rad/s", "N.m", "rad/s"),
               "prismatic": ("m", "m/s", "N", "m/s")}

def _row(name, causality, field, description, unit=None, **extra) -> dict:
    row = {"name": name, "causality": causality, "c_field": field, "description": description}
    if unit is not None:
        row["unit"] = unit
    row.update(extra)
    return row


def _sizes(sizes: Sizes | int) -> Sizes:
    """``sizes``, or for a number n the planar task of n joints (n positions)."""
    return Sizes(sizes, sizes, sizes, 0) if isinstance(sizes, int) else sizes


def _task(sizes: Sizes) -> dict[str, list[tuple[str, str]]]:
    """(name, unit) of the entries of x, xd, x_d, xd_d and xdd_d (the plant FMU's names:
    x1.., qw.. qz, xd1.., wx.. wz; the reference's with _d)."""
    pos = range(1, sizes.m_pos + 1)
    quat = ["qw", "qx", "qy", "qz"] if sizes.orient else []
    omega = ["wx", "wy", "wz"] if sizes.orient else []
    return {
        "x": [(f"x{i}", "m") for i in pos] + [(c, "1") for c in quat],
        "xd": [(f"xd{i}", "m/s") for i in pos] + [(c, "rad/s") for c in omega],
        "x_d": [(f"x_d{i}", "m") for i in pos] + [(f"{c}_d", "1") for c in quat],
        "xd_d": [(f"xd_d{i}", "m/s") for i in pos] + [(f"{c}_d", "rad/s") for c in omega],
        "xdd_d": [(f"xdd_d{i}", "m/s2") for i in pos] + [(f"{c}dot_d", "rad/s2")
                                                          for c in omega],
    }


_TEXT = {"x": "Task-space position (sensor)", "xd": "Task-space velocity (sensor)",
         "x_d": "Desired task-space position", "xd_d": "Desired task-space velocity",
         "xdd_d": "Desired task-space acceleration"}


def _signals_y(sizes: Sizes, joints) -> list[tuple[str, str, str]]:
    """(name, unit, description) of y = [q, qd, x, xd]."""
    n = sizes.n
    units = [JOINT_UNITS[j] for j in (joints or ["revolute"] * n)]
    out = [(f"q{i + 1}", units[i][0], f"Joint position {i + 1}") for i in range(n)]
    out += [(f"qd{i + 1}", units[i][1], f"Joint velocity {i + 1}") for i in range(n)]
    task = _task(sizes)
    for sig in ("x", "xd"):
        out += [(name, unit, f"{_TEXT[sig]}, {name}") for name, unit in task[sig]]
    return out


def _signals_r(sizes: Sizes) -> list[tuple[str, str, str]]:
    task = _task(sizes)
    return [(name, unit, f"{_TEXT[sig]}, {name}") for sig in ("x_d", "xd_d", "xdd_d")
            for name, unit in task[sig]]


def measurement_names(sizes: Sizes | int) -> list[str]:
    """The names of the inputs y = [q, qd, x, xd] (a number n: a planar task of n joints)."""
    return [name for name, _, _ in _signals_y(_sizes(sizes), None)]


def reference_names(sizes: Sizes | int) -> list[str]:
    """The names of r = [x_d, xd_d, xdd_d]: x_d1.., qw_d.., xd_d1.., wx_d.., xdd_d1.."""
    return [name for name, _, _ in _signals_r(_sizes(sizes))]


def command_names(n: int, command: str) -> list[str]:
    """tau1..taun (torque laws) or qd1_cmd..qdn_cmd (velocity laws)."""
    return [f"tau{i}" if command == "torque" else f"qd{i}_cmd" for i in range(1, n + 1)]


def inputs(sizes: Sizes | int, reference_inputs: bool,
           starts: Mapping[str, float] | None = None, joints=None) -> list[dict]:
    """y (and r when it comes from outside), each starting at ``starts[name]`` or 0;
    ``joints`` the joints' kinds ("revolute", "prismatic"; default revolute) for the units.

    Raises
    ------
    BuildError
        ``starts`` names something other than an input, or a value that is not finite.
    """
    sizes, starts = _sizes(sizes), dict(starts or {})
    groups = [("y", _signals_y(sizes, joints))]
    if reference_inputs:
        groups.append(("r", _signals_r(sizes)))
    rows = [_row(name, "input", f"{array}[{k}]", text, unit, start=0.0)
            for array, signals in groups for k, (name, unit, text) in enumerate(signals)]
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


def outputs(sizes: Sizes | int, n_ad: int, n_ak: int, command: str, adapts_dynamics: bool,
            reference_inputs: bool, joints=None) -> list[dict]:
    """The command, the estimates, the diagnostics, the status (and the reference)."""
    sz = _sizes(sizes)
    n, m = sz.n, sz.m
    units = [JOINT_UNITS[j] for j in (joints or ["revolute"] * n)]
    y = measurement_names(sz)
    every = y + (reference_names(sz) if reference_inputs else [])
    what = "Joint torque" if command == "torque" else "Joint-velocity command"
    rows = [_row(name, "output", f"u[{i}]", f"{what} {i + 1}: u_k, held over [t_k, t_k + h]",
                 units[i][2 if command == "torque" else 3], depends_on=every)
            for i, name in enumerate(command_names(n, command))]
    offset = n_ad if adapts_dynamics else 0
    if adapts_dynamics:
        rows += [_row(f"ahat_d{i}", "output", f"theta[{i - 1}]",
                      f"Dynamic estimate {i} at t_k (before this step's update)", depends_on=[])
                 for i in range(1, n_ad + 1)]
    rows += [_row(f"ahat_k{i}", "output", f"theta[{offset + i - 1}]",
                  f"Kinematic estimate {i} at t_k (before this step's update)", depends_on=[])
             for i in range(1, n_ak + 1)]
    task = _task(sz)
    x, xd = [n for n, _ in task["x"]], [n for n, _ in task["xd"]]
    x_d, xd_d = [n for n, _ in task["x_d"]], [n for n, _ in task["xd_d"]]
    for i in range(m):
        # a position row's error is its component's; an orientation row's the quaternions'
        own = [x[i], x_d[i]] if i < sz.m_pos else x[sz.m_pos:] + x_d[sz.m_pos:]
        unit = "m" if i < sz.m_pos else "rad"
        rows.append(_row(f"dx{i + 1}", "output", f"diag[{i}]", f"Task-space error "
                         f"x - x_d (the rotation vector of R R_d^T for an orientation row), "
                         f"{i + 1}", unit, depends_on=[d for d in own if d in every]))
    for i in range(m):
        unit = "m/s" if i < sz.m_pos else "rad/s"
        rows.append(_row(f"dxd{i + 1}", "output", f"diag[{m + i}]", f"Task-space velocity "
                         f"error xd - xd_d, {i + 1}", unit,
                         depends_on=[d for d in (xd[i], xd_d[i]) if d in every]))
    rows += [_row(f"s{i + 1}", "output", f"diag[{2 * m + i}]",
                  f"Sliding vector s = qd - qr_d (8), {i + 1}", units[i][1], depends_on=every)
             for i in range(n)]
    rows.append(_row("det_J_hat", "output", f"diag[{2 * m + n}]",
                     "det J(q, ahat_k) (sqrt(det(J J^T)) for a redundant arm)",
                     {1: "m", 2: "m2", 3: "m3"}.get(sz.m_pos), depends_on=y[:n]))
    rows.append(_row("projected", "output", "projected", "Projection bits this step: 1 box, "
                     "2 det floor (Remark 4)", type="Int32", depends_on=every))
    rows.append(_row("status", "output", "status", "Law status: 0 ok, 1 non-finite command or "
                     "estimate, 2 near-singular J_hat", type="Int32", depends_on=every))
    if not reference_inputs:
        rows += [_row(name, "output", f"r[{k}]", f"{text}, r(t_k)", unit, depends_on=[])
                 for k, (name, unit, text) in enumerate(_signals_r(sz))]
    return rows


def _matrix(name: str, value: np.ndarray, field: str, text: str, unit=None) -> list[dict]:
    rows = value.shape[0]
    return [_row(f"{name}[{i + 1},{j + 1}]", "parameter", f"{field}[{i * rows + j}]",
                 f"{text}, entry ({i + 1}, {j + 1})", unit, start=float(value[i, j]))
            for i in range(rows) for j in range(rows)]


def gains(spec: LawSpec, params) -> list[dict]:
    """The law's gains (``spec.gains``) as parameters: a number with its bounds and unit, a
    matrix one entry each (row-major in C), the projection as :func:`projection`, a
    redundant arm's null-space term as :func:`null_space` (and K_null, the baseline's
    null-space damping, only on a redundant arm)."""
    rows = []
    for key in spec.gains:
        value, field = getattr(params, key.name), f"gains.{key.name}"
        if key.name == "K_null" and not params.null_space.enabled:
            continue  # a square task: no null space, no term (the law does not read it)
        if isinstance(key.kind, Matrix):
            rows += _matrix(key.name, value, field, key.meaning, key.unit or None)
        elif isinstance(key.kind, ProjectionTable):
            rows += projection(value)
        elif isinstance(key.kind, NullSpaceTable):
            rows += null_space(value)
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


def null_space(red) -> list[dict]:
    """A redundant arm's null-space term (none for a square task, whose law does not read
    it): its kind, the posture gain and posture, and the damped pseudo-inverse's floor and
    damping (controller.laws.base.Redundancy)."""
    if not red.enabled:
        return []
    rows = [_row("null_space.kind", "parameter", "gains.null_space.kind", "Null-space term: "
                 "0 damping (no self-motion in qr_d), 1 posture (nu = -gain (q - posture))",
                 type="Int32", start=int(red.posture), min=0, max=1),
            _row("null_space.gain", "parameter", "gains.null_space.gain", "Gain of the posture "
                 "term (kind 1)", "1/s", start=float(red.k_null), min=0.0)]
    rows += [_row(f"null_space.posture[{i + 1}]", "parameter",
                  f"gains.null_space.posture[{i}]", f"Posture of joint {i + 1} (kind 1)",
                  start=float(v)) for i, v in enumerate(red.q_posture)]
    return rows + [
        _row("null_space.floor", "parameter", "gains.null_space.floor", "Measure r = sqrt("
             "det(J J^T) / prod |J_i|^2) below which the pseudo-inverse is damped",
             start=float(red.floor), positive=True, max=1.0),
        _row("null_space.damping", "parameter", "gains.null_space.damping", "Largest damping "
             "of the pseudo-inverse, relative to |J|", start=float(red.damping), min=0.0)]


def initial(theta0: np.ndarray, n_ad: int, adapts_dynamics: bool) -> list[dict]:
    """theta_0 = [ahat_d(0), ahat_k(0)] as ``initial.ahat_d[i]`` and ``initial.ahat_k[i]``."""
    d = n_ad if adapts_dynamics else 0
    rows = [_row(f"initial.ahat_d[{i + 1}]", "parameter", f"theta_start[{i}]",
                 f"Initial dynamic estimate {i + 1}", start=float(theta0[i])) for i in range(d)]
    rows += [_row(f"initial.ahat_k[{i + 1}]", "parameter", f"theta_start[{d + i}]",
                  f"Initial kinematic estimate {i + 1}", start=float(theta0[d + i]))
             for i in range(theta0.size - d)]
    return rows


def _orientation(traj: Circle | PointToPoint, struct: str) -> list[dict]:
    """The held orientation (w, x, y, z) of a task with one."""
    if traj.orientation is None:
        return []
    return [_row(f"trajectory.orientation[{i + 1}]", "parameter", f"{struct}.orientation[{i}]",
                 f"Held orientation of the tip, quaternion component {c}", "1", start=float(v))
            for i, (c, v) in enumerate(zip("wxyz", traj.orientation))]


def trajectory(traj: Circle | PointToPoint) -> list[dict]:
    """The trajectory's fields as parameters ``trajectory.center[1]``, ``trajectory.radius``..."""
    if isinstance(traj, Circle):
        rows = [_row(f"trajectory.center[{i + 1}]", "parameter", f"circle.center[{i}]",
                     f"Centre of the circle, coordinate {i + 1}", "m", start=float(c))
                for i, c in enumerate(traj.center)]
        return rows + _orientation(traj, "circle") + [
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
    return rows + _orientation(traj, "point_to_point") + [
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
