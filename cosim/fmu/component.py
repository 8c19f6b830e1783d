"""A Co-Simulation FMU as one component of a system: its inputs and outputs in groups, each
set or read with one FMI call on buffers the caller may share between components.

An SSP system's step sets some inputs of a component, reads some outputs, sets others (the
order comes from the connections and the declared feedthrough). Each group is one FMI call:
:meth:`SystemComponent.set_call` and :meth:`get_calls` give the function and its arguments,
so that the master's loop calls them without further Python in between. A Real group may
live in a caller's float64 array (a view): the outputs of one component are then read
straight into the inputs of the next, without a copy.
"""

from __future__ import annotations

import ctypes
from typing import Mapping, Sequence

import numpy as np

from cosim.fmu.archive import FmuInfo
from cosim.fmu.instance import INT_TYPES, REAL_TYPES
from cosim.fmu.logger import MessageLog
from cosim.fmu.slave import CoSimPlant
from robocosim.errors import FmuOpenError

__all__ = ["SystemComponent", "FmiCall"]

#: (function, arguments, its FMI name): ``function(*arguments)`` returns the FMI status.
FmiCall = tuple


class SystemComponent(CoSimPlant):
    """An initialised Co-Simulation instance with grouped inputs and outputs.

    Parameters
    ----------
    info : FmuInfo
        From :func:`cosim.fmu.read_info`.
    inputs : sequence of (names, buffer)
        Groups of Real inputs; ``buffer`` is a contiguous float64 array of their values
        (set before the call) or None for one of the instance's own (``input_values[i]``).
    outputs : sequence of (names, buffer)
        Groups of outputs, the Real ones first, then the Integer ones; the Real values are
        read into ``buffer`` (float64, or None), the Integer ones into ``integer_values[i]``.
    parameters : mapping
        Start values set before initialisation.
    start_time : float
        The first communication point (s).
    log : MessageLog, optional
        Receives what the FMU logs.
    name : str
        The instance name (the component's name).
    """

    def __init__(self, info: FmuInfo, inputs: Sequence[tuple[Sequence[str], object]],
                 outputs: Sequence[tuple[Sequence[str], object]],
                 parameters: Mapping[str, object] | None = None, *, start_time: float = 0.0,
                 log: MessageLog | None = None, name: str = "component"):
        self._groups_in = [(tuple(n), b) for n, b in inputs]
        self._groups_out = [(tuple(n), b) for n, b in outputs]
        super().__init__(info, (), (), parameters, start_time=start_time, log=log,
                         instance_name=name)

    def _vrs_of(self, names, types, role: str) -> list[int]:
        out = []
        for name in names:
            var = self.info.variables.get(name)
            if var is None or var.type not in types:
                raise FmuOpenError(f"has no {role} {name!r}", fmu=self.info.name)
            out.append(var.value_reference)
        return out

    def _array(self, vrs, ctype, buffer=None):
        """(value references, values) as ctypes arrays; the values in ``buffer`` if given."""
        vr_t = ctypes.c_uint32 if self.fmi3 else ctypes.c_uint
        n = len(vrs)
        values = (ctype * n).from_buffer(buffer) if buffer is not None else (ctype * n)()
        return (vr_t * n)(*vrs), values

    def _bind(self, inputs, outputs) -> None:
        super()._bind(inputs, outputs)
        int_t = ctypes.c_int32 if self.fmi3 else ctypes.c_int
        self._in = [self._array(self._vrs_of(n, REAL_TYPES, "Real input"), ctypes.c_double, b)
                    for n, b in self._groups_in]
        self.input_values = [np.ctypeslib.as_array(v) if len(v) else np.zeros(0)
                             for _, v in self._in]
        self._out = []
        for names, buffer in self._groups_out:
            reals = [n for n in names if self.info.variables[n].type in REAL_TYPES]
            ints = names[len(reals):]
            self._out.append((
                self._array(self._vrs_of(reals, REAL_TYPES, "Real output"), ctypes.c_double,
                            buffer),
                self._array(self._vrs_of(ints, INT_TYPES, "Integer output"), int_t)))
        self.integer_values = [np.ctypeslib.as_array(i[1]) if len(i[1]) else np.zeros(0)
                               for _, i in self._out]
        self._get_int = getattr(self._fmu.dll, "fmi3GetInt32" if self.fmi3 else "fmi2GetInteger")

    def _call(self, function, name: str, arrays) -> FmiCall | None:
        vrs, values = arrays
        if not len(vrs):
            return None
        args = (self._comp, vrs, len(vrs), values) + ((len(vrs),) if self.fmi3 else ())
        return function, args, name

    def set_call(self, i: int) -> FmiCall | None:
        """The FMI call that sets input group ``i`` (None if it is empty)."""
        return self._call(self._set, "fmi3SetFloat64" if self.fmi3 else "fmi2SetReal",
                          self._in[i])

    def get_calls(self, i: int) -> tuple[FmiCall | None, FmiCall | None]:
        """The FMI calls that read output group ``i``: its Real and its Integer outputs."""
        reals, ints = self._out[i]
        return (self._call(self._get, "fmi3GetFloat64" if self.fmi3 else "fmi2GetReal", reals),
                self._call(self._get_int, "fmi3GetInt32" if self.fmi3 else "fmi2GetInteger",
                           ints))
