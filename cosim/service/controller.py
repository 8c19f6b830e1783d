"""A scenario's controller as a step function: ``u = ctrl.step(t, y)``, holding the law's state.

>>> import cosim.api as rc
>>> ctrl = rc.controller(rc.load_scenario("controller1"))
>>> u = ctrl.step(0.0, y0)        # y = [q, qd, x, xd] in SI at t; u: tau (N.m) or qd_cmd (rad/s)
>>> ctrl.reset()                  # back to the scenario's initial estimates

One step is the master's own compiled step (:func:`cosim.master.cycle.cycle`) on a record
row of the run's layout, with the reference r(t) sampled as the master samples it. The
conversions are the port map's with scale 1 and offset 0, since y and u are SI here, and the
divergence limits are the run's (the task-error limit, relative by default, from the x of the
first y after a reset, as a run takes it from the plant at t_0). So a sequence of y gives the
commands ``robocosim run`` gives for it, to the bit. The law is reached through
:func:`bind_law` only: the one place to change its backend.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from controller.laws.base import sizes_of
from cosim.master import native_loop
from cosim.master import layout as record_layout
from cosim.master.limits import task_error_limit
from cosim.scenario import Scenario
from robocosim.errors import ControllerError, ControllerStopped

#: ``law(rec, row) -> status``: one step on row ``row`` of the record ``rec``.
Law = Callable[[np.ndarray, int], int]
#: Rows of the reference sampled at once on the scenario's grid t_0 + k h (a run samples it
#: in blocks too; each row is the same, however many are sampled together).
REFERENCE_ROWS = 512


def layout_of(scenario: Scenario) -> record_layout.Layout:
    """The record layout of the scenario's runs (:func:`cosim.master.layout.layout`)."""
    return record_layout.layout(sizes_of(scenario.model), scenario.theta0.size)


def sizes(scenario: Scenario) -> tuple[int, int, int]:
    """(entries of y, entries of u, columns of a record row), from the record layout of the
    scenario's model (y = [q, qd, x, xd]: 2 n joint values, then nx + m task values)."""
    lay = layout_of(scenario)
    return lay.r - lay.y, lay.theta - lay.u, lay.status + 1


def bind_law(scenario: Scenario, conv: np.ndarray, theta: np.ndarray, theta_next: np.ndarray,
             y: np.ndarray, u: np.ndarray, rec: np.ndarray) -> Law:
    """The law of ``scenario`` as ``law(rec, row) -> status`` over these buffers.

    This is where the controller reaches the law, and the only place: the master's cycle in
    C (:func:`cosim.master.native_loop.cycle_function`), or with ``ROBOCOSIM_KERNELS=numba``
    its numba reference (:func:`cosim.master.cycle.cycle`), compiled once for these argument
    types. It reads y (scaled by ``conv``), t and r from row ``row`` of ``rec``, writes the
    rest of the row and u, and advances ``theta`` on a successful step, exactly as in a run.
    """
    params, h = scenario.params, scenario.step
    step = native_loop.cycle_function(scenario, conv)
    if step is None:
        from controller._jit import compiled_for
        from cosim.master import cycle as cyc

        step = compiled_for(cyc.cycle, params, conv, theta.copy(), theta_next.copy(),
                            y.copy(), u.copy(), rec.copy(), 0, h)

    def law(record: np.ndarray, row: int) -> int:
        return int(step(params, conv, theta, theta_next, y, u, record, row, h))
    return law


class Controller:
    """The controller of ``scenario``: its law, gains, trajectory, limits and estimates.

    Parameters
    ----------
    scenario : Scenario
        A checked scenario (:func:`cosim.api.load_scenario`); its plant is not used.

    Attributes
    ----------
    n_y, n_u : int
        Sizes of y ([q (n), qd (n), x (nx), xd (m)], SI) and of u (n).
    theta : ndarray
        The estimates [ahat_d, ahat_k] the next step starts from.
    steps : int
        Steps taken since the last reset.
    """

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.n_y, self.n_u, width = sizes(scenario)
        self.layout = layout_of(scenario)
        self.n, self.m = scenario.model.n, scenario.model.m
        self.theta = np.empty(scenario.theta0.size)
        self._next = np.empty_like(self.theta)
        self._y = np.zeros(self.n_y)
        self._u = np.zeros(self.n_u)
        self._row = np.zeros((1, width))
        self._reference, self._reference_first = None, -1
        self._conv = self._conversions(np.inf)
        self._law = bind_law(scenario, self._conv, self.theta, self._next, self._y, self._u,
                             self._row)
        self.reset()

    def _conversions(self, max_task_error: float) -> np.ndarray:
        lim = self.scenario.data["limits"]
        return record_layout.conversions(np.ones(self.n_y), np.zeros(self.n_y), np.ones(self.n_u),
                               np.zeros(self.n_u), max_task_error,
                               lim["max_joint_speed_rad_s"], lim["max_abs_command"])

    def reset(self) -> None:
        """Back to the scenario's initial estimates; the next y starts the limits again."""
        self.theta[:] = self.scenario.theta0
        self.steps = 0
        self.stopped: ControllerStopped | None = None
        self.task_limit: tuple[float, str | None] | None = None

    @property
    def record(self) -> np.ndarray:
        """The record row of the last step (the run's time-series columns, without the
        timing ones): [step, t, y, r, u, theta (before the step), diagnostics, status]."""
        return self._row[0]

    def step(self, t: float, y) -> np.ndarray:
        """The command for [t, t + h] from the measurements ``y`` at ``t`` (SI); the
        estimates advance by one step h. Raises ControllerStopped when the law refuses
        (then it steps no more until :meth:`reset`) and ControllerError for a bad argument."""
        status = self.step_into(t, self.checked(t, y), self._row, 0)
        if status:
            raise self.stopped
        return self._u.copy()

    def checked(self, t: float, y) -> np.ndarray:
        """``y`` as an array of n_y finite numbers (and ``t`` finite), or ControllerError."""
        try:
            arr, t = np.asarray(y, dtype=float), float(t)
        except (TypeError, ValueError):
            raise ControllerError(f"expected a time t and {self.n_y} numbers y, got "
                                  f"{type(t).__name__} and {type(y).__name__}") from None
        if arr.shape != (self.n_y,):
            raise ControllerError(f"y: expected {self.n_y} numbers ([q, qd, x, xd] of "
                                  f"{self.scenario.model.name}), got shape {arr.shape}")
        if not np.isfinite(arr).all() or not np.isfinite(t):
            raise ControllerError(f"expected a finite t and y, got t = {t}, y = {arr.tolist()}")
        return arr

    def step_into(self, t: float, y: np.ndarray, rec: np.ndarray, row: int) -> int:
        """One step on row ``row`` of ``rec`` (the run's record layout, maybe more columns
        after it): the status (0 ok); u is :attr:`command`. ``y`` must be checked."""
        if self.stopped is not None:
            raise self.stopped
        if self.task_limit is None:
            self._set_limits(y)
        lay = self.layout
        out = rec[row]
        out[0] = self.steps
        out[1] = t
        out[lay.r:lay.u] = self.reference(t)
        self._y[:] = y
        status = self._law(rec, row)
        if status:
            self.stopped = ControllerStopped(
                f"{self.scenario.name}: the law refused the step at t = {t:.6g} s "
                f"({record_layout.STATUS_NAMES.get(status, status)}); the command was not given, and "
                f"the controller steps no more until reset()", status=status, time=t)
            return status
        self.steps += 1
        return 0

    def reference(self, t: float) -> np.ndarray:
        """r(t) = [x_d, xd_d, xdd_d], sampled as the master samples it: on the scenario's
        grid t_0 + k h from rows sampled :data:`REFERENCE_ROWS` at a time, elsewhere alone."""
        sc = self.scenario
        steps = (t - sc.start_time) / sc.step
        k = round(steps) if 0.0 <= steps < 2.0**52 else -1
        if k < 0 or sc.start_time + k * sc.step != t:
            with np.errstate(all="ignore"):         # a t of 1e308 gives nan, said by status
                return sc.trajectory.sample(np.array([t]))[0]
        first = k - k % REFERENCE_ROWS
        if first != self._reference_first:
            grid = sc.start_time + (first + np.arange(REFERENCE_ROWS)) * sc.step
            self._reference = sc.trajectory.sample(grid)
            self._reference_first = first
        return self._reference[k - first]

    @property
    def command(self) -> np.ndarray:
        """The command of the last step (a view, overwritten by the next one)."""
        return self._u

    def _set_limits(self, y: np.ndarray) -> None:
        x0 = y[2 * self.n:2 * self.n + self.scenario.model.m_pos]
        self.task_limit = task_error_limit(self.scenario, x0)
        self._conv[:] = self._conversions(self.task_limit[0])
