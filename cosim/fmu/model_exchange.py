"""A Model Exchange FMU (FMI 2.0 or 3.0) behind the same interface as a Co-Simulation one.

``step(t, h)`` integrates the FMU's continuous states from ``t`` to ``t + h`` with fmpy's
CVode solver (:class:`fmpy.sundials.CVodeSolver`, BDF, relative tolerance :data:`RTOL`),
the inputs held at the values last written (zero-order hold). The inputs change at every
communication point, so the solver restarts there; state, step and time events inside a
step are handled as fmpy's own Model Exchange loop does (event mode, discrete-state
iteration, restart).

The solver calls the FMU from inside ctypes callbacks, where an exception would be lost:
those callbacks record the first failing call instead (and hand CVode NaN derivatives, so
that it stops), and ``step`` raises it as :class:`~robocosim.errors.FmuError` afterwards.
"""

from __future__ import annotations

import math

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

from cosim.fmu import logger
from cosim.fmu.instance import WARNING, PlantInstance
from robocosim.errors import FmuError, FmuOpenError

#: CVode's relative tolerance (its absolute tolerance is RTOL times each state's nominal).
RTOL = 1e-10
#: A communication point this close (relative) to the plant's time is the same point.
TIME_TOLERANCE = 1e-9


class _HeldInputs:
    """fmpy's solvers re-apply inputs in their root function: ours are held, so nothing."""

    def apply(self, time, continuous=True, discrete=True, after_event=False):
        return None


class MEPlant(PlantInstance):
    """One instance of a Model Exchange FMU, initialised, stepped by CVode.

    Parameters are those of :class:`~cosim.fmu.slave.CoSimPlant`.
    """

    interface = "ModelExchange"

    def _fmpy_class(self):
        return FMU3Model if self.fmi3 else FMU2Model

    def _open(self) -> None:
        try:
            if self.fmi3:
                self._fmu.instantiate(logMessage=logger.fmi3_log_message(self, self.log))
                logger.keep_alive(self, self._fmu.logMessage)
            else:
                self._fmu.instantiate(callbacks=logger.fmi2_callbacks(self, self.log))
        except Exception:
            raise self.fail(f"{self.prefix}Instantiate", None, None, FmuOpenError) from None
        self.solver, self._pending = None, None
        dll, p = self._fmu.dll, self.prefix
        self._raw = {name: getattr(dll, f"{p}{name}") for name in (
            "SetTime", "SetContinuousStates", "GetContinuousStates", "GetEventIndicators",
            "GetNominalsOfContinuousStates")}
        self._raw["GetDerivatives"] = getattr(
            dll, "fmi3GetContinuousStateDerivatives" if self.fmi3 else "fmi2GetDerivatives")

    # -- initialisation ---------------------------------------------------------------------

    def _initialise(self, start_time: float) -> None:
        f = self._fmu
        self._next_event = None
        try:
            if self.fmi3:
                f.enterInitializationMode(startTime=start_time)
            else:
                f.setupExperiment(startTime=start_time)
                f.enterInitializationMode()
            f.exitInitializationMode()
            self._discrete_iteration(start_time)
            f.enterContinuousTimeMode()
        except FMICallException as exc:
            raise self.fail(exc.function, exc.status, start_time, FmuOpenError) from None
        self._make_solver(start_time)
        self._raise_pending(start_time, FmuOpenError)

    def _sizes(self) -> tuple[int, int]:
        if self.fmi3:
            return (self._fmu.getNumberOfContinuousStates(),
                    self._fmu.getNumberOfEventIndicators())
        return self.info.n_states, self.info.n_event_indicators

    def _make_solver(self, start_time: float) -> None:
        from fmpy.sundials import CVodeSolver

        nx, nz = self._sizes()
        self.solver = CVodeSolver(
            nx=nx, nz=nz, get_x=self._call_get("GetContinuousStates"),
            set_x=self._call_set_x, get_dx=self._call_get_dx,
            get_z=self._call_get("GetEventIndicators"),
            get_nominals=self._call_get("GetNominalsOfContinuousStates"),
            set_time=self._call_set_time, input=_HeldInputs(), startTime=start_time,
            relativeTolerance=RTOL)

    def _discrete_iteration(self, time: float) -> None:
        """Update the discrete states until they settle (event mode must be on)."""
        update = self._fmu.updateDiscreteStates if self.fmi3 else self._fmu.newDiscreteStates
        needed = True
        while needed:
            needed, terminate, _, _, defined, next_time = update()
            if terminate:
                raise FmuError("asked to terminate the simulation", fmu=self.info.name,
                               function=f"{self.prefix}{'Update' if self.fmi3 else 'New'}"
                                        f"DiscreteStates", time=time)
        self._next_event = next_time if defined else None

    # -- the solver's callbacks (never raise: record the first failure) ---------------------

    def _record(self, name: str, status: int) -> None:
        if self._pending is None:
            self._pending = (f"{self.prefix}{name}", status)

    def _call_get(self, name: str):
        raw = self._raw[name]

        def call(pointer, n):
            status = raw(self._comp, pointer, n)
            if status > WARNING:
                self._record(name, status)
        return call

    def _call_set_x(self, pointer, n) -> None:
        status = self._raw["SetContinuousStates"](self._comp, pointer, n)
        if status > WARNING:
            self._record("SetContinuousStates", status)

    def _call_get_dx(self, pointer, n) -> None:
        status = self._raw["GetDerivatives"](self._comp, pointer, n)
        if status > WARNING or self._pending is not None:
            self._record("GetDerivatives", status)
            for i in range(n):
                pointer[i] = math.nan

    def _call_set_time(self, time: float) -> None:
        status = self._raw["SetTime"](self._comp, time)
        if status > WARNING:
            self._record("SetTime", status)

    # -- stepping -------------------------------------------------------------------------

    def step(self, t: float, h: float) -> None:
        """Integrate from communication point ``t`` to ``t + h`` (s), inputs held."""
        if abs(t - self.time) > TIME_TOLERANCE * max(1.0, abs(t)):
            raise FmuError(f"unexpected communication point {t!r} s: expected {self.time!r} s, "
                           f"the end of the previous step", fmu=self.info.name,
                           function="step", time=t)
        t_end, time = t + h, t
        self.solver.reset(t)            # the inputs changed at t: restart from the held state
        try:
            while t_end - time > TIME_TOLERANCE * max(1.0, abs(t_end)):
                target = t_end
                if self._next_event is not None and time < self._next_event < t_end:
                    target = self._next_event
                time = self._advance(time, target)
        except FMICallException as exc:
            raise self.fail(exc.function, exc.status, time) from None
        self.time = t_end

    def _advance(self, time: float, target: float) -> float:
        """One solver call towards ``target``; handle an event there; return the time."""
        try:
            state_event, _, reached = self.solver.step(time, target)
        except RuntimeError as exc:
            self._raise_pending(time)
            raise FmuError(f"the Model Exchange solver (CVode) failed: {exc}",
                           fmu=self.info.name, function="CVode", time=time) from None
        self._raise_pending(time)
        self._fmu.setTime(reached)
        step_event, terminate = self._fmu.completedIntegratorStep()
        if terminate:
            raise FmuError("asked to terminate the simulation", fmu=self.info.name,
                           function=f"{self.prefix}CompletedIntegratorStep", time=reached)
        time_event = self._next_event is not None and abs(reached - self._next_event) <= (
            TIME_TOLERANCE * max(1.0, abs(reached)))
        if state_event or step_event or time_event:
            self._fmu.enterEventMode()
            self._discrete_iteration(reached)
            self._fmu.enterContinuousTimeMode()
            self.solver.reset(reached)
        return reached

    def _raise_pending(self, time: float, kind: type[FmuError] = FmuError) -> None:
        if self._pending is not None:
            function, status = self._pending
            self._pending = None
            raise self.fail(function, status, time, kind)

    def _release_solver(self) -> None:
        self.solver = None
