"""A Co-Simulation FMU (FMI 2.0 or 3.0) behind fixed input and output buffers.

The hot path (:meth:`CoSimPlant.read`, :meth:`write`, :meth:`step`) calls fmpy's loaded
FMI functions directly on ctypes buffers allocated once; ``u`` and ``y`` are numpy views of
those buffers. Every status worse than warning raises :class:`~robocosim.errors.FmuError` naming
the FMU, the function, the time and what the FMU last logged.
"""

from __future__ import annotations

import ctypes

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from cosim.fmu import logger
from cosim.fmu.instance import WARNING, PlantInstance
from robocosim.errors import FmuError, FmuOpenError


class CoSimPlant(PlantInstance):
    """One instance of a Co-Simulation FMU, initialised and ready to step.

    Parameters
    ----------
    info : FmuInfo
        From :func:`cosim.fmu.read_info`.
    inputs, outputs : sequence of str
        Names of the Real/Float64 variables set before and read after each step.
    parameters : mapping
        Start values to set before initialisation (name -> number or bool).
    start_time : float
        Time of the first communication point (s).
    log : MessageLog, optional
        Where the FMU's messages go.
    """

    interface = "CoSimulation"

    def _fmpy_class(self):
        return FMU3Slave if self.fmi3 else FMU2Slave

    def _open(self) -> None:
        try:
            if self.fmi3:
                self._fmu.instantiate(logMessage=logger.fmi3_log_message(self, self.log))
                logger.keep_alive(self, self._fmu.logMessage, self._fmu.intermediateUpdate)
            else:
                self._fmu.instantiate(callbacks=logger.fmi2_callbacks(self, self.log))
        except Exception:
            raise self.fail(f"{self.prefix}Instantiate", None, None, FmuOpenError) from None
        self._do = getattr(self._fmu.dll, f"{self.prefix}DoStep")
        if self.fmi3:
            self._flags = [ctypes.c_bool() for _ in range(3)]
            self._last = ctypes.c_double()
            self._do_extra = tuple(ctypes.byref(f) for f in self._flags) + (
                ctypes.byref(self._last),)

    def _initialise(self, start_time: float) -> None:
        f = self._fmu
        try:
            if self.fmi3:
                f.enterInitializationMode(startTime=start_time)
            else:
                f.setupExperiment(startTime=start_time)
                f.enterInitializationMode()
            f.exitInitializationMode()
        except FMICallException as exc:
            raise self.fail(exc.function, exc.status, start_time, FmuOpenError) from None

    def step(self, t: float, h: float) -> None:
        """Advance from communication point ``t`` by ``h`` (s)."""
        if self.fmi3:
            status = self._do(self._comp, t, h, True, *self._do_extra)
            if status <= WARNING and self._flags[1].value:
                raise FmuError("asked to terminate the simulation", fmu=self.info.name,
                               function="fmi3DoStep", time=t)
        else:
            status = self._do(self._comp, t, h, 1)
        if status > WARNING:
            raise self.fail(f"{self.prefix}DoStep", status, t)
        self.time = t + h
