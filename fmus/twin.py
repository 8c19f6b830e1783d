"""The plant FMU's Python twin: the same plant, parameters, checks and integrator.

:class:`PlantTwin` advances M(q) qdd + C(q, qd) qd + g(q) = tau - diag(damping) qd of a
generated plant FMU (:mod:`fmus.generate`) with the FMU's fixed-step RK4 at ``solver_step``,
inputs held over each communication step, in torque mode (``input_mode = 0``) or
velocity-servo mode (``input_mode = 1``). M, C, g, f and J come from the derived robot
model (its numba kernels, which the tests hold equal to the FMU's C kernels to the bit) with the true
(a_d, a_k) of the physical parameters; the parameter names, defaults and checks come from
the FMU's own variable table (``variables.toml``), so that the twin and the FMU cannot drift
apart. The order of every sum and of the Cholesky solve is the C model's
(``fmus/plant/model.c``), so the two agree to rounding. :class:`Planar2RTwin` is the
twin of the bundled plant.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping

import numpy as np

from controller import robots
from controller.robots import RobotModel, description
from controller.robots import kernels as K
from controller.robots.physical import body_parameters, mu
from fmus.variables import ModelTable, load_model

__all__ = ["PlantTwin", "Planar2RTwin", "OUTPUTS", "model_dir"]


def model_dir() -> Path:
    """The bundled plant's model folder (generated: :func:`fmus.build.bundled_model_dir`)."""
    from fmus.bundled import bundled_model_dir

    return bundled_model_dir("Planar2R")

#: The order of :meth:`Planar2RTwin.outputs`.
OUTPUTS = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")
#: Same tolerance as the FMU's doStep (fmus/common/solver.c), in solver steps.
TIME_TOLERANCE = 1e-6

_TABLES: dict[Path, ModelTable] = {}


def _table(model_dir: Path) -> ModelTable:
    if model_dir not in _TABLES:
        _TABLES[model_dir] = load_model(model_dir)
    return _TABLES[model_dir]


def solve_spd(M: np.ndarray, b) -> list[float]:
    """M^-1 b by Cholesky, loop for loop as the C model's solveSpd."""
    n = len(b)
    L = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = float(M[i, j])
            for k in range(j):
                s -= L[i][k] * L[j][k]
            L[i][j] = math.sqrt(s) if i == j else s / L[j][j]
    y = [0.0] * n
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i][k] * y[k]
        y[i] = s / L[i][i]
    x = [0.0] * n
    for i in reversed(range(n)):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k][i] * x[k]
        x[i] = s / L[i][i]
    return x


def _check_inertias(robot: RobotModel, values: Mapping[str, float]) -> None:
    """The FMU's checkParameters: each moving link's inertia tensor positive definite."""
    chain = description.read(Path(robot.folder) / "description.toml")
    for link in chain.links:
        if link.inertial is None or all(s is None for s in link.inertial.inertia):
            continue  # a massless frame, or a point mass
        e = [float(values[s]) if s else 0.0 for s in link.inertial.inertia]
        tensor = np.array([[e[0], e[1], e[2]], [e[1], e[3], e[4]], [e[2], e[4], e[5]]])
        if not np.linalg.eigvalsh(tensor).min() > 0:
            raise ValueError(f"link {link.name}: the inertia tensor (ixx ixy ixz iyy iyz izz "
                             f"= {' '.join(f'{v:g}' for v in e)}) is not positive definite; "
                             "expected one (or none: a point mass)")


class PlantTwin:
    """The plant of a generated plant FMU, in Python.

    Parameters
    ----------
    model_dir : path
        The FMU's model folder (its ``variables.toml``).
    robot : RobotModel
        The derived robot model the plant was generated from.
    parameters : mapping, optional
        FMU parameter values by name; missing ones take the FMU's start values. SI units.
    start_time : float
        Time of the initial state (s).

    Raises
    ------
    KeyError
        A name is not a parameter of the FMU.
    ValueError
        A value the FMU would refuse (non-finite, non-positive mass or step, negative damping
        or servo gain, input_mode not 0 or 1, an inertia tensor that is not positive
        definite); the message names it.
    """

    def __init__(self, model_dir: Path | str, robot: RobotModel,
                 parameters: Mapping[str, float] | None = None, start_time: float = 0.0):
        self._dir = Path(model_dir).resolve()
        table = _table(self._dir)
        values = dict(table.defaults)
        for name, value in (parameters or {}).items():
            if name not in values:
                raise KeyError(f"{name!r} is not a parameter of the plant FMU; expected one "
                               f"of {sorted(values)}")
            table.variable(name).check(value)
            values[name] = value
        self.parameters = values
        _check_inertias(robot, values)
        self.n = robot.n
        self._robot = robot
        physical = robot.physical_vector({k: float(values[k]) for k in robot.physical_defaults})
        self._a_d, self._a_k = robot.true_parameters(dict(zip(robot.physical_defaults,
                                                             physical)))
        self._data = robot.data
        self._mu = mu(robot.data, physical)
        self._body = body_parameters(robot.data, physical)
        self._servo = int(values["input_mode"]) == 1
        self._dt = float(values["solver_step"])
        self._start, self._steps = float(start_time), 0
        idx = range(1, self.n + 1)
        self._damping = [float(values[f"damping{i}"]) for i in idx]
        self._x = np.array([values[f"q{i}_start"] for i in idx]
                           + [values[f"qd{i}_start"] for i in idx] + [0.0] * self.n, float)
        self._tau = (0.0,) * self.n
        self._qd_cmd = (0.0,) * self.n

    @property
    def output_names(self) -> tuple[str, ...]:
        """The outputs in the order of y: q, qd, x (+ qw qx qy qz), xd (+ wx wy wz)."""
        idx = range(1, self.n + 1)
        pos = range(1, self._data.m_pos + 1)
        quat = ["qw", "qx", "qy", "qz"] if self._data.orient else []
        omega = ["wx", "wy", "wz"] if self._data.orient else []
        return tuple([f"q{i}" for i in idx] + [f"qd{i}" for i in idx]
                     + [f"x{i}" for i in pos] + quat + [f"xd{i}" for i in pos] + omega)

    @property
    def time(self) -> float:
        """start_time + n * solver_step (s), n the number of solver steps taken."""
        return self._start + self._steps * self._dt

    @property
    def state(self) -> np.ndarray:
        """[q, qd, servo_integral] (a copy)."""
        return self._x.copy()

    def set_inputs(self, tau=None, qd_cmd=None) -> None:
        """Hold joint torques ``tau`` and/or velocity commands ``qd_cmd`` (SI).

        In torque mode ``qd_cmd`` is ignored, in velocity-servo mode ``tau``, as in the FMU.
        """
        for key, prefix, value in (("tau", "tau{}", tau), ("qd_cmd", "qd{}_cmd", qd_cmd)):
            if value is None:
                continue
            value = np.asarray(value, dtype=float)
            if value.shape != (self.n,):
                raise ValueError(f"{key}: expected {self.n} values, got shape {value.shape}")
            for i, v in enumerate(value.tolist(), start=1):
                _table(self._dir).variable(prefix.format(i)).check(v)
            setattr(self, f"_{key}", tuple(value.tolist()))

    def do_step(self, t: float, h: float) -> None:
        """Advance from communication point ``t`` by ``h`` (s), inputs held.

        Raises
        ------
        ValueError
            ``t`` is not the current time, or ``h`` is not a positive integer multiple of
            ``solver_step`` (the FMU refuses the same calls).
        """
        dt = self._dt
        if abs(t - self.time) > TIME_TOLERANCE * dt:
            raise ValueError(f"unexpected communication point {t:.15g} s: expected "
                             f"{self.time:.15g} s, the end of the previous step")
        n = h / dt if h > 0 and math.isfinite(h) else -1.0
        if n < 0 or abs(n - round(n)) > TIME_TOLERANCE or round(n) < 1:
            raise ValueError(f"communication step size {h:.15g} s is not a positive integer "
                             f"multiple of the solver step {dt:.15g} s")
        for _ in range(round(n)):
            self._x = self._rk4(self._x, dt)
            self._steps += 1

    def outputs(self) -> np.ndarray:
        """[q, qd, x, xd]: what the task-space sensor reads (true kinematics)."""
        n = self.n
        q, qd = self._x[:n].copy(), self._x[n:2 * n].copy()
        x, xd = K.sensor(self._data, self._mu, q, qd)
        return np.array([*q, *qd, *x, *xd])

    def kinetic_energy(self) -> float:
        """1/2 qd^T M(q) qd (J)."""
        n = self.n
        M = K.mass_matrix(self._data, self._mu, self._body, self._x[:n].copy())
        qd = self._x[n:2 * n]
        return 0.5 * float(qd @ M @ qd)

    def derivatives(self, x: np.ndarray) -> np.ndarray:
        """d/dt of the state ``x`` under the held inputs (the FMU's calculateDerivatives)."""
        n = self.n
        q, qd, integral = x[:n].copy(), x[n:2 * n].copy(), x[2 * n:]
        M = K.mass_matrix(self._data, self._mu, self._body, q)
        bias = [float(v) for v in K.bias(self._data, self._mu, self._body, q, qd)]
        w = [float(v) for v in qd]
        p = self.parameters
        rhs, de = [], [0.0] * n
        for i in range(n):
            if self._servo:
                s = 0.0
                for j in range(n):
                    s += M[i, j] * (p["servo_kv"] * (self._qd_cmd[j] - w[j])
                                    + p["servo_ki"] * integral[j])
                tau = s + bias[i]
                de[i] = self._qd_cmd[i] - w[i]
            else:
                tau = self._tau[i]
            rhs.append(tau - bias[i] - self._damping[i] * w[i])
        return np.array([*w, *solve_spd(M, rhs), *de])

    def _rk4(self, x0: np.ndarray, h: float) -> np.ndarray:
        """x0 + h/6 (k1 + 2 k2 + 2 k3 + k4), in the FMU's order of operations."""
        k1 = self.derivatives(x0)
        k2 = self.derivatives(x0 + (0.5 * h) * k1)
        k3 = self.derivatives(x0 + (0.5 * h) * k2)
        k4 = self.derivatives(x0 + (1.0 * h) * k3)
        return x0 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


class Planar2RTwin(PlantTwin):
    """The twin of the bundled plant (``fmus/Planar2R``, the robot ``planar2r``).

    Examples
    --------
    >>> twin = Planar2RTwin({"damping1": 0.1})
    >>> twin.set_inputs(tau=[1.0, 0.0])
    >>> twin.do_step(0.0, 0.005)
    >>> twin.outputs().shape
    (8,)
    """

    def __init__(self, parameters: Mapping[str, float] | None = None, start_time: float = 0.0):
        super().__init__(model_dir(), robots.get("planar2r"), parameters, start_time)
