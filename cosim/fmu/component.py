"""A Co-Simulation FMU as one component of a system: its inputs and outputs in groups, each
set or read with one FMI call on buffers allocated once.

An SSP system's step sets some inputs of a component, reads some outputs, sets others (the
order comes from the connections and the declared feedthrough); each such group is one
``write_inputs(i)`` or ``read_outputs(i)``. Outputs may be Real or Integer (read as float).
"""

from __future__ import annotations

import ctypes
from typing import Mapping, Sequence

import numpy as np

from cosim.fmu.archive import FmuInfo
from cosim.fmu.instance import INT_TYPES, REAL_TYPES, WARNING
from cosim.fmu.logger import MessageLog
from cosim.fmu.slave import CoSimPlant
from robocosim.errors import FmuOpenError

__all__ = ["SystemComponent"]


class _Group:
    """The value references and buffer of one group of variables of one type."""

    def __init__(self, vrs: list[int], vr_t, value_t):
        self.n = len(vrs)
        self.vr = (vr_t * self.n)(*vrs)
        self.buffer = (value_t * self.n)()
        self.values = np.ctypeslib.as_array(self.buffer) if self.n else np.zeros(0)


class SystemComponent(CoSimPlant):
    """An initialised Co-Simulation instance with grouped inputs and outputs.

    Parameters
    ----------
    info : FmuInfo
        From :func:`cosim.fmu.read_info`.
    input_groups : sequence of sequences of str
        Real inputs, one FMI set call per group (``write_inputs(i)`` from ``inputs[i]``).
    output_groups : sequence of sequences of str
        Real or Integer outputs, read by ``read_outputs(i)`` into ``outputs[i]`` (float).
    parameters : mapping
        Start values set before initialisation.
    start_time : float
        The first communication point (s).
    log : MessageLog, optional
        Receives what the FMU logs.
    name : str
        The instance name (the component's name).
    """

    def __init__(self, info: FmuInfo, input_groups: Sequence[Sequence[str]],
                 output_groups: Sequence[Sequence[str]],
                 parameters: Mapping[str, object] | None = None, *, start_time: float = 0.0,
                 log: MessageLog | None = None, name: str = "component"):
        self._input_names = [tuple(g) for g in input_groups]
        self._output_names = [tuple(g) for g in output_groups]
        super().__init__(info, (), (), parameters, start_time=start_time, log=log,
                         instance_name=name)

    def _typed_vrs(self, names, types, role) -> list[int]:
        out = []
        for name in names:
            var = self.info.variables.get(name)
            if var is None or var.type not in types:
                raise FmuOpenError(f"has no {role} {name!r} of type {sorted(types)[0]}",
                                   fmu=self.info.name)
            out.append(var.value_reference)
        return out

    def _bind(self, inputs, outputs) -> None:
        super()._bind(inputs, outputs)
        vr_t = ctypes.c_uint32 if self.fmi3 else ctypes.c_uint
        int_t = ctypes.c_int32 if self.fmi3 else ctypes.c_int
        self._in = [_Group(self._typed_vrs(g, REAL_TYPES, "Real input"), vr_t, ctypes.c_double)
                    for g in self._input_names]
        self.inputs = [g.values for g in self._in]
        self._out = []
        for names in self._output_names:
            kinds = ["real" if self.info.variables[n].type in REAL_TYPES else "int"
                     for n in names if n in self.info.variables]
            reals = [n for n, k in zip(names, kinds) if k == "real"]
            ints = [n for n, k in zip(names, kinds) if k == "int"]
            self._out.append((_Group(self._typed_vrs(reals, REAL_TYPES, "Real output"), vr_t,
                                     ctypes.c_double),
                              _Group(self._typed_vrs(ints, INT_TYPES, "Integer output"), vr_t,
                                     int_t),
                              np.array([i for i, k in enumerate(kinds) if k == "real"]),
                              np.array([i for i, k in enumerate(kinds) if k == "int"])))
        # a group of Real outputs only is read straight into its buffer, without a copy
        self.outputs = [g[0].values if not g[1].n else np.zeros(len(names))
                        for g, names in zip(self._out, self._output_names)]
        dll = self._fmu.dll
        self._get_int = getattr(dll, "fmi3GetInt32" if self.fmi3 else "fmi2GetInteger")

    def _call(self, function, name: str, group: _Group) -> None:
        if not group.n:
            return
        args = (self._comp, group.vr, group.n, group.buffer)
        status = function(*args, group.n) if self.fmi3 else function(*args)
        if status > WARNING:
            raise self.fail(name, status, self.time)

    def write_inputs(self, i: int) -> None:
        """Set input group ``i`` from ``inputs[i]``."""
        self._call(self._set, "fmi3SetFloat64" if self.fmi3 else "fmi2SetReal", self._in[i])

    def read_outputs(self, i: int) -> np.ndarray:
        """Read output group ``i`` into ``outputs[i]`` and return it."""
        reals, ints, real_at, int_at = self._out[i]
        out = self.outputs[i]
        self._call(self._get, "fmi3GetFloat64" if self.fmi3 else "fmi2GetReal", reals)
        if not ints.n:
            return out
        if reals.n:
            out[real_at] = reals.values
        if ints.n:
            self._call(self._get_int, "fmi3GetInt32" if self.fmi3 else "fmi2GetInteger", ints)
            out[int_at] = ints.values
        return out
