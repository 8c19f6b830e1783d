"""A Co-Simulation FMU (FMI 2.0 or 3.0) behind fixed input and output buffers.

The hot path (:meth:`CoSimPlant.read`, :meth:`write`, :meth:`step`) calls fmpy's loaded
FMI functions directly on ctypes buffers allocated once; ``u`` and ``y`` are numpy views of
those buffers. Every status worse than warning raises :class:`~cosim.errors.FmuError` naming
the FMU, the function, the time and the FMU's last logged problem.
"""

from __future__ import annotations

import ctypes
from typing import Mapping, Sequence

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from cosim.errors import FmuError, FmuOpenError
from cosim.fmu import logger
from cosim.fmu.archive import FmuInfo, extract, remove

WARNING, FATAL = 1, 4
_REAL_TYPES = {"Real", "Float64", "Float32"}
_INT_TYPES = {"Integer", "Int32", "Int64", "Int16", "Int8", "UInt32", "UInt16", "UInt8",
              "Enumeration"}


class CoSimPlant:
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

    Attributes
    ----------
    u, y : ndarray
        Input and output buffers in the FMU's own units.
    """

    def __init__(self, info: FmuInfo, inputs: Sequence[str], outputs: Sequence[str],
                 parameters: Mapping[str, object] | None = None, start_time: float = 0.0,
                 log: logger.MessageLog | None = None, instance_name: str = "plant"):
        if not info.co_simulation:
            raise FmuOpenError("has no Co-Simulation interface (use the Model Exchange plant)",
                               fmu=info.name)
        self.info, self.log = info, log or logger.MessageLog()
        self.time = start_time
        self._fmi3 = info.fmi_version.startswith("3")
        self._fmu, self._fatal = None, False
        self._dir = extract(info)
        try:
            self._open(instance_name)
            self._bind(inputs, outputs)
            self._initialise(parameters or {}, start_time)
        except BaseException:
            self.close()
            raise

    # -- set-up ---------------------------------------------------------------------------

    def _fail(self, function: str, status: int | None, time: float | None,
              kind: type[FmuError] = FmuError) -> FmuError:
        self._fatal = self._fatal or status == FATAL
        label = logger._label(status) if status is not None else "failed"
        detail = self.log.last_problem()
        return kind(f"returned {label}" + (f"; the FMU logged: {detail}" if detail else ""),
                    fmu=self.info.name, function=function, time=time)

    def _open(self, instance_name: str) -> None:
        cls = FMU3Slave if self._fmi3 else FMU2Slave
        self._fmu = cls(guid=self.info.guid, unzipDirectory=str(self._dir),
                        modelIdentifier=self.info.co_simulation, instanceName=instance_name)
        prefix = "fmi3" if self._fmi3 else "fmi2"
        try:
            if self._fmi3:
                self._fmu.instantiate(logMessage=logger.fmi3_log_message(self, self.log))
                logger.keep_alive(self, self._fmu.logMessage, self._fmu.intermediateUpdate)
            else:
                self._fmu.instantiate(callbacks=logger.fmi2_callbacks(self, self.log))
        except Exception:
            raise self._fail(f"{prefix}Instantiate", None, None, FmuOpenError) from None

    def _vrs(self, names: Sequence[str], kinds: set[str], role: str) -> list[int]:
        out = []
        for name in names:
            var = self.info.variables.get(name)
            if var is None:
                raise FmuOpenError(f"has no variable {name!r} (needed as {role})",
                                   fmu=self.info.name)
            if var.type not in kinds:
                raise FmuOpenError(f"variable {name!r} is {var.type}, expected one of "
                               f"{sorted(kinds)} for {role}", fmu=self.info.name)
            out.append(var.value_reference)
        return out

    def _bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        vr_t = ctypes.c_uint32 if self._fmi3 else ctypes.c_uint
        vin = self._vrs(inputs, _REAL_TYPES, "an input")
        vout = self._vrs(outputs, _REAL_TYPES, "an output")
        self._vr_in, self._vr_out = (vr_t * len(vin))(*vin), (vr_t * len(vout))(*vout)
        self._u_c, self._y_c = (ctypes.c_double * len(vin))(), (ctypes.c_double * len(vout))()
        self.u = np.ctypeslib.as_array(self._u_c) if vin else np.zeros(0)
        self.y = np.ctypeslib.as_array(self._y_c) if vout else np.zeros(0)
        dll, p = self._fmu.dll, "fmi3" if self._fmi3 else "fmi2"
        self._get = getattr(dll, f"{p}GetFloat64" if self._fmi3 else "fmi2GetReal")
        self._set = getattr(dll, f"{p}SetFloat64" if self._fmi3 else "fmi2SetReal")
        self._do = getattr(dll, f"{p}DoStep")
        self._comp = self._fmu.component
        if self._fmi3:
            self._flags = [ctypes.c_bool() for _ in range(3)]
            self._last = ctypes.c_double()
            self._do_extra = tuple(ctypes.byref(f) for f in self._flags) + (
                ctypes.byref(self._last),)

    def _set_parameter(self, name: str, value) -> None:
        var = self.info.variables.get(name)
        if var is None:
            raise FmuOpenError(f"has no parameter {name!r} to set", fmu=self.info.name)
        vr, f = [var.value_reference], self._fmu
        if var.type in _REAL_TYPES:
            setter = f.setFloat64 if self._fmi3 else f.setReal
            setter(vr, [float(value)])
        elif var.type in _INT_TYPES:
            setter = f.setInt32 if self._fmi3 else f.setInteger
            setter(vr, [int(value)])
        elif var.type == "Boolean":
            f.setBoolean(vr, [bool(value)])
        else:
            raise FmuOpenError(f"cannot set {name!r} of type {var.type}", fmu=self.info.name)

    def _initialise(self, parameters: Mapping[str, object], start_time: float) -> None:
        f = self._fmu
        for name, value in parameters.items():
            try:
                self._set_parameter(name, value)
            except FMICallException as exc:
                raise self._fail(f"{exc.function} ({name}={value!r})", exc.status, start_time,
                                 FmuOpenError) from None
        try:
            if self._fmi3:
                f.enterInitializationMode(startTime=start_time)
                f.exitInitializationMode()
            else:
                f.setupExperiment(startTime=start_time)
                f.enterInitializationMode()
                f.exitInitializationMode()
        except FMICallException as exc:
            raise self._fail(exc.function, exc.status, start_time, FmuOpenError) from None

    # -- the hot path ---------------------------------------------------------------------

    def read(self) -> None:
        """Fill ``y`` with the outputs at the current communication point."""
        if self._fmi3:
            status = self._get(self._comp, self._vr_out, len(self._y_c), self._y_c, len(self._y_c))
        else:
            status = self._get(self._comp, self._vr_out, len(self._y_c), self._y_c)
        if status > WARNING:
            raise self._fail("fmi3GetFloat64" if self._fmi3 else "fmi2GetReal", status, self.time)

    def write(self) -> None:
        """Send ``u`` to the FMU's inputs."""
        if self._fmi3:
            status = self._set(self._comp, self._vr_in, len(self._u_c), self._u_c, len(self._u_c))
        else:
            status = self._set(self._comp, self._vr_in, len(self._u_c), self._u_c)
        if status > WARNING:
            raise self._fail("fmi3SetFloat64" if self._fmi3 else "fmi2SetReal", status, self.time)

    def step(self, t: float, h: float) -> None:
        """Advance from communication point ``t`` by ``h`` (s)."""
        if self._fmi3:
            status = self._do(self._comp, t, h, True, *self._do_extra)
            if status <= WARNING and self._flags[1].value:
                raise FmuError("asked to terminate the simulation", fmu=self.info.name,
                               function="fmi3DoStep", time=t)
        else:
            status = self._do(self._comp, t, h, 1)
        if status > WARNING:
            raise self._fail("fmi3DoStep" if self._fmi3 else "fmi2DoStep", status, t)
        self.time = t + h

    # -- tear-down ------------------------------------------------------------------------

    def close(self) -> None:
        """Terminate and free the instance, unload it, remove its folder (idempotent)."""
        f, self._fmu = self._fmu, None
        if f is not None and f.component and self._fatal:
            # after fatal the FMI standard allows no further call, not even a free: leak it
            logger.keep_alive(self, f)
            f = None
        if f is not None and f.component:
            try:
                f.terminate()
            except Exception:
                pass
            try:
                f.freeInstance()
            except Exception:
                pass
        if not self._fatal:
            logger.release(self)
        if self._dir is not None:
            remove(self._dir)
            self._dir = None

    def __enter__(self) -> "CoSimPlant":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
