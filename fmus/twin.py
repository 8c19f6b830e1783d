"""The plant FMU's Python twin: the same plant, parameters, checks and integrator.

:class:`Planar2RTwin` advances M(q) qdd + C(q, qd) qd = tau - diag(damping) qd with the
FMU's fixed-step RK4 at ``solver_step``, inputs held over each communication step, in
torque mode (``input_mode = 0``) or velocity-servo mode (``input_mode = 1``). M, C, f and J
come from the robot model (:mod:`controller.robots.planar2r`) with the true (a_d, a_k) of
the physical parameters; the parameter names, defaults and checks come from the FMU's own
variable table (``fmus/Planar2R/variables.toml``), so that the twin and the FMU cannot
drift apart. The twin agrees with the FMU to rounding (about 1e-13 rad over 10 s).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping

import numpy as np

from controller.robots import coriolis, fkine, inertia, jacobian, planar2r
from fmus.variables import ModelTable, load_model

__all__ = ["Planar2RTwin", "OUTPUTS", "MODEL_DIR"]

MODEL_DIR = Path(__file__).resolve().parent / "Planar2R"
#: The order of :meth:`Planar2RTwin.outputs`.
OUTPUTS = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")
#: Same tolerance as the FMU's doStep (fmus/common/solver.c), in solver steps.
TIME_TOLERANCE = 1e-6

_TABLE: ModelTable | None = None


def _table() -> ModelTable:
    global _TABLE
    if _TABLE is None:
        _TABLE = load_model(MODEL_DIR)
    return _TABLE


class Planar2RTwin:
    """The plant of the Planar2R FMU, in Python.

    Parameters
    ----------
    parameters : mapping, optional
        FMU parameter values by name (``m1``, ``tool_angle``, ``input_mode``, ``solver_step``,
        ...); missing ones take the FMU's start values. SI units.
    start_time : float
        Time of the initial state (s).

    Raises
    ------
    KeyError
        A name is not a parameter of the FMU.
    ValueError
        A value the FMU would refuse (non-finite, non-positive mass, length, inertia or step,
        negative damping or servo gain, input_mode not 0 or 1); the message names it.

    Examples
    --------
    >>> twin = Planar2RTwin({"damping1": 0.1})
    >>> twin.set_inputs(tau=[1.0, 0.0])
    >>> twin.do_step(0.0, 0.005)
    >>> twin.outputs().shape
    (8,)
    """

    def __init__(self, parameters: Mapping[str, float] | None = None, start_time: float = 0.0):
        table = _table()
        values = dict(table.defaults)
        for name, value in (parameters or {}).items():
            if name not in values:
                raise KeyError(f"{name!r} is not a parameter of the plant FMU; expected one "
                               f"of {sorted(values)}")
            table.variable(name).check(value)
            values[name] = value
        self.parameters = values
        physical = {k: float(values[k]) for k in planar2r.PHYSICAL_DEFAULTS}
        self._a_d, self._a_k = planar2r.MODEL.true_parameters(physical)
        self._token = planar2r.MODEL.token
        self._servo = int(values["input_mode"]) == 1
        self._dt = float(values["solver_step"])
        self._start, self._steps = float(start_time), 0
        self._x = np.array([values["q1_start"], values["q2_start"], values["qd1_start"],
                            values["qd2_start"], 0.0, 0.0], dtype=float)
        self._tau = (0.0, 0.0)
        self._qd_cmd = (0.0, 0.0)

    @property
    def time(self) -> float:
        """start_time + n * solver_step (s), n the number of solver steps taken."""
        return self._start + self._steps * self._dt

    @property
    def state(self) -> np.ndarray:
        """[q1, q2, qd1, qd2, servo_integral1, servo_integral2] (a copy)."""
        return self._x.copy()

    def set_inputs(self, tau=None, qd_cmd=None) -> None:
        """Hold joint torques ``tau`` (N.m) and/or velocity commands ``qd_cmd`` (rad/s).

        In torque mode ``qd_cmd`` is ignored, in velocity-servo mode ``tau``, as in the FMU.
        """
        names = {"tau": ("tau1", "tau2"), "qd_cmd": ("qd1_cmd", "qd2_cmd")}
        for key, value in (("tau", tau), ("qd_cmd", qd_cmd)):
            if value is None:
                continue
            value = np.asarray(value, dtype=float)
            if value.shape != (2,):
                raise ValueError(f"{key}: expected 2 values, got shape {value.shape}")
            for name, v in zip(names[key], value.tolist()):
                _table().variable(name).check(v)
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
        """[q1, q2, qd1, qd2, x1, x2, xd1, xd2]: x = f(q), xd = J(q) qd (true kinematics)."""
        q, qd = self._x[0:2], self._x[2:4]
        x = fkine(self._token, q, self._a_k)
        J = jacobian(self._token, q, self._a_k)
        xd = (J[0, 0] * qd[0] + J[0, 1] * qd[1], J[1, 0] * qd[0] + J[1, 1] * qd[1])
        return np.array([*q, *qd, x[0], x[1], *xd])

    def kinetic_energy(self) -> float:
        """1/2 qd^T M(q) qd (J)."""
        M = inertia(self._token, self._x[0:2], self._a_d)
        qd = self._x[2:4]
        return 0.5 * float(qd @ M @ qd)

    def derivatives(self, x: np.ndarray) -> np.ndarray:
        """d/dt of the state ``x`` under the held inputs (the FMU's calculateDerivatives)."""
        q, qd = x[0:2], x[2:4]
        M = inertia(self._token, q, self._a_d)
        C = coriolis(self._token, q, qd, self._a_d)
        w1, w2 = float(qd[0]), float(qd[1])
        Cqd = (C[0, 0] * w1 + C[0, 1] * w2, C[1, 0] * w1 + C[1, 1] * w2)
        M11, M12, M22 = M[0, 0], M[0, 1], M[1, 1]
        tau, de = self._tau, (0.0, 0.0)
        if self._servo:
            p = self.parameters
            v1 = p["servo_kv"] * (self._qd_cmd[0] - w1) + p["servo_ki"] * x[4]
            v2 = p["servo_kv"] * (self._qd_cmd[1] - w2) + p["servo_ki"] * x[5]
            tau = ((M11 * v1 + M12 * v2) + Cqd[0], (M12 * v1 + M22 * v2) + Cqd[1])
            de = (self._qd_cmd[0] - w1, self._qd_cmd[1] - w2)
        r1 = tau[0] - Cqd[0] - self.parameters["damping1"] * w1
        r2 = tau[1] - Cqd[1] - self.parameters["damping2"] * w2
        det = M11 * M22 - M12 * M12
        return np.array([w1, w2, (M22 * r1 - M12 * r2) / det, (M11 * r2 - M12 * r1) / det,
                         de[0], de[1]])

    def _rk4(self, x0: np.ndarray, h: float) -> np.ndarray:
        """x0 + h/6 (k1 + 2 k2 + 2 k3 + k4), in the FMU's order of operations."""
        k1 = self.derivatives(x0)
        k2 = self.derivatives(x0 + (0.5 * h) * k1)
        k3 = self.derivatives(x0 + (0.5 * h) * k2)
        k4 = self.derivatives(x0 + (1.0 * h) * k3)
        return x0 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
