"""What every plant instance shares, whatever its interface: loading the binary, binding the
input and output variables to fixed ctypes buffers, setting parameters, reading, writing,
failing with a precise message, and freeing.

:class:`~cosim.fmu.slave.CoSimPlant` and :class:`~cosim.fmu.model_exchange.MEPlant` add
instantiation, initialisation and ``step(t, h)`` for their interface.
"""

from __future__ import annotations

import ctypes
import os
from abc import ABC, abstractmethod
from typing import Mapping, Sequence

import numpy as np
from fmpy.fmi1 import FMICallException

from cosim.fmu import logger
from cosim.fmu.archive import FmuInfo, remove, unpack
from robocosim.errors import FmuError, FmuOpenError

WARNING, ERROR, FATAL = 1, 3, 4
REAL_TYPES = {"Real", "Float64", "Float32"}
INT_TYPES = {"Integer", "Int32", "Int64", "Int16", "Int8", "UInt32", "UInt16", "UInt8",
             "Enumeration"}
NAMES = {"CoSimulation": "Co-Simulation", "ModelExchange": "Model Exchange"}


class PlantInstance(ABC):
    """Base of the plants: one FMU instance behind buffers ``u`` (inputs) and ``y`` (outputs).

    Subclasses set :attr:`interface` and implement ``_open``, ``_initialise`` and ``step``.

    Attributes
    ----------
    u, y : ndarray
        Input and output buffers, in the FMU's own units.
    time : float
        The current communication point (s).
    """

    interface = ""

    def __init__(self, info: FmuInfo, inputs: Sequence[str], outputs: Sequence[str],
                 parameters: Mapping[str, object] | None = None, start_time: float = 0.0,
                 log: logger.MessageLog | None = None, instance_name: str = "plant"):
        if not info.identifier(self.interface):
            raise FmuOpenError(f"has no {NAMES[self.interface]} interface (it has "
                               f"{', '.join(info.interfaces) or 'none'})", fmu=info.name)
        self.info, self.log = info, log or logger.MessageLog()
        self.time = start_time
        self.fmi3 = info.fmi_version.startswith("3")
        self.prefix = "fmi3" if self.fmi3 else "fmi2"
        self._fmu, self._fatal, self._error = None, False, False
        self._mark = 0                  # log lines before the current call (MessageLog.count)
        self._ports, self._parameters = (tuple(inputs), tuple(outputs)), dict(parameters or {})
        self._dir, self._owns_dir = unpack(info)
        try:
            self._load(instance_name)
            self._start(start_time)
        except BaseException:
            self.close()
            raise

    def _start(self, start_time: float) -> None:
        self._mark = self.log.count
        self._open()
        self._bind(*self._ports)
        self._set_parameters(self._parameters, start_time)
        self._initialise(start_time)

    def restart(self, start_time: float = 0.0) -> None:
        """Free the instance and instantiate and initialise a new one from the same loaded
        binary (as an importer running several experiments in one process does)."""
        self._release_solver()
        if self._fatal:
            raise FmuError("returned FATAL before: no further call is allowed",
                           fmu=self.info.name, function=f"{self.prefix}FreeInstance")
        if self._error:
            raise FmuError(f"returned ERROR before: only {self.prefix}FreeInstance is allowed "
                           f"on this instance", fmu=self.info.name,
                           function=f"{self.prefix}Terminate")
        self._mark = self.log.count
        try:
            self._fmu.terminate()
        except FMICallException as exc:
            raise self.fail(exc.function, exc.status, self.time) from None
        # fmpy's freeInstance() also unloads the binary: call the FMI function alone
        getattr(self._fmu, f"{self.prefix}FreeInstance")(self._fmu.component)
        self._fmu.component = None
        self.time = start_time
        try:
            self._start(start_time)
        except BaseException:
            self.close()
            raise

    # -- set-up ---------------------------------------------------------------------------

    def fail(self, function: str, status: int | None, time: float | None,
             kind: type[FmuError] = FmuError, mark: int | None = None) -> FmuError:
        """The exception for ``function`` having returned ``status`` at ``time``, quoting
        what the FMU logged during that call (the lines after ``mark``, a
        :attr:`MessageLog.count <cosim.fmu.logger.MessageLog.count>` taken before it; by
        default the one this instance took); after ERROR (or FATAL) the instance may only be
        freed (or not even that)."""
        self._fatal = self._fatal or status == FATAL
        self._error = self._error or (status is not None and status >= ERROR)
        label = logger._label(status) if status is not None else "failed"
        detail = self.log.since(self._mark if mark is None else mark)
        return kind(f"returned {label}" + (f"; the FMU logged: {detail}" if detail else ""),
                    fmu=self.info.name, function=function, time=time)

    @abstractmethod
    def _fmpy_class(self):
        """fmpy's class for this interface and FMI version (FMU2Slave, FMU3Model, ...)."""

    @abstractmethod
    def _open(self) -> None:
        """Instantiate (the loaded binary is ``self._fmu``), keeping its callbacks alive."""

    @abstractmethod
    def _initialise(self, start_time: float) -> None:
        """Initialisation mode in and out, after the parameters were set."""

    @abstractmethod
    def step(self, t: float, h: float) -> None:
        """Advance from communication point ``t`` by ``h`` (s), inputs held."""

    def _load(self, instance_name: str) -> None:
        cls, cwd = self._fmpy_class(), os.getcwd()
        try:
            self._fmu = cls(guid=self.info.guid, unzipDirectory=str(self._dir),
                            modelIdentifier=self.info.identifier(self.interface),
                            instanceName=instance_name)
        except Exception as exc:  # fmpy raises plain exceptions for a missing or bad binary
            os.chdir(cwd)         # fmpy leaves the process in the binary's folder then
            raise FmuOpenError(f"cannot load its binary {self.info.binary(self.interface)!r} "
                               f"for this platform: {exc}", fmu=self.info.name) from None

    def _vrs(self, names: Sequence[str], role: str) -> list[int]:
        out = []
        for name in names:
            var = self.info.variables.get(name)
            if var is None:
                raise FmuOpenError(f"has no variable {name!r} (needed as {role})",
                                   fmu=self.info.name)
            if var.type not in REAL_TYPES:
                raise FmuOpenError(f"variable {name!r} is {var.type}, expected one of "
                                   f"{sorted(REAL_TYPES)} for {role}", fmu=self.info.name)
            if var.dimensions:
                raise FmuOpenError(f"variable {name!r} is an array of size "
                                   f"{' x '.join(var.dimensions)}; expected a scalar for {role}",
                                   fmu=self.info.name)
            out.append(var.value_reference)
        return out

    def _bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        vr_t = ctypes.c_uint32 if self.fmi3 else ctypes.c_uint
        vin, vout = self._vrs(inputs, "an input"), self._vrs(outputs, "an output")
        self._vr_in, self._vr_out = (vr_t * len(vin))(*vin), (vr_t * len(vout))(*vout)
        self._u_c, self._y_c = (ctypes.c_double * len(vin))(), (ctypes.c_double * len(vout))()
        self.u = np.ctypeslib.as_array(self._u_c) if vin else np.zeros(0)
        self.y = np.ctypeslib.as_array(self._y_c) if vout else np.zeros(0)
        dll = self._fmu.dll
        self._get = getattr(dll, "fmi3GetFloat64" if self.fmi3 else "fmi2GetReal")
        self._set = getattr(dll, "fmi3SetFloat64" if self.fmi3 else "fmi2SetReal")
        self._comp = self._fmu.component

    def _set_parameter(self, name: str, value) -> None:
        var = self.info.variables.get(name)
        if var is None:
            raise FmuOpenError(f"has no parameter {name!r} to set", fmu=self.info.name)
        vr, f = [var.value_reference], self._fmu
        if var.type in REAL_TYPES:
            (f.setFloat64 if self.fmi3 else f.setReal)(vr, [float(value)])
        elif var.type in INT_TYPES:
            (f.setInt32 if self.fmi3 else f.setInteger)(vr, [int(value)])
        elif var.type == "Boolean":
            f.setBoolean(vr, [bool(value)])
        else:
            raise FmuOpenError(f"cannot set {name!r} of type {var.type}", fmu=self.info.name)

    def _set_parameters(self, parameters: Mapping[str, object], start_time: float) -> None:
        for name, value in parameters.items():
            try:
                self._set_parameter(name, value)
            except FMICallException as exc:
                raise self.fail(f"{exc.function} ({name}={value!r})", exc.status, start_time,
                                FmuOpenError) from None

    # -- the hot path ---------------------------------------------------------------------

    def read(self) -> None:
        """Fill ``y`` with the outputs at the current communication point."""
        self._mark = self.log.count
        n = len(self._y_c)
        if self.fmi3:
            status = self._get(self._comp, self._vr_out, n, self._y_c, n)
        else:
            status = self._get(self._comp, self._vr_out, n, self._y_c)
        if status > WARNING:
            raise self.fail("fmi3GetFloat64" if self.fmi3 else "fmi2GetReal", status, self.time)

    def write(self) -> None:
        """Send ``u`` to the FMU's inputs."""
        self._mark = self.log.count
        n = len(self._u_c)
        if self.fmi3:
            status = self._set(self._comp, self._vr_in, n, self._u_c, n)
        else:
            status = self._set(self._comp, self._vr_in, n, self._u_c)
        if status > WARNING:
            raise self.fail("fmi3SetFloat64" if self.fmi3 else "fmi2SetReal", status, self.time)

    # -- tear-down ------------------------------------------------------------------------

    def _release_solver(self) -> None:
        """Free what the interface adds (the Model Exchange solver); nothing by default."""

    def close(self) -> None:
        """Terminate and free the instance, remove its folder unless it is a
        :func:`cosim.fmu.reuse.scope`'s (idempotent).

        After an error status the instance is only freed, not terminated; after a fatal one
        the FMI standard allows no further call, not even a free: the instance is then leaked
        on purpose, with its callbacks kept alive.
        """
        self._release_solver()
        f, self._fmu = self._fmu, None
        if f is not None and f.component and self._fatal:
            logger.keep_alive(self, f)
            f = None
        if f is not None and f.component:
            calls = (f.freeInstance,) if self._error else (f.terminate, f.freeInstance)
            for call in calls:
                try:
                    call()
                except Exception:
                    pass
        if not self._fatal:
            logger.release(self)
        if self._dir is not None and self._owns_dir:
            remove(self._dir)
        self._dir = None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
