"""Drive a built FMU through fmpy's low-level classes (FMU2Slave, FMU3Slave, FMU2Model...)
with a logger callback that records every message, for the tests of tests/fmus."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Slave
from fmpy.model_description import ModelDescription

OUTPUTS = ("q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2")


@dataclass(frozen=True)
class BuiltFmu:
    """An FMU built for the session, extracted once."""

    version: str
    path: Path
    unzipdir: Path
    description: ModelDescription

    def vr(self, name: str) -> int:
        for v in self.description.modelVariables:
            if v.name == name:
                return v.valueReference
        raise KeyError(name)


@dataclass
class Plant:
    """One Co-Simulation instance; ``log`` holds (status, message) of every logged message.

    ``reals`` and ``integers`` are set after instantiation (before initialisation).
    """

    fmu: BuiltFmu
    reals: dict = field(default_factory=dict)
    integers: dict = field(default_factory=dict)
    start_time: float = 0.0
    log: list = field(default_factory=list)
    instance_name: str = "plant"

    def __post_init__(self):
        md = self.fmu.description
        cls = FMU2Slave if self.fmu.version == "2.0" else FMU3Slave
        self.slave = cls(guid=md.guid, unzipDirectory=str(self.fmu.unzipdir),
                         modelIdentifier=md.coSimulation.modelIdentifier,
                         instanceName=self.instance_name)
        if self.fmu.version == "2.0":
            self._callbacks = fmi2CallbackFunctions()
            self._callbacks.logger = fmi2CallbackLoggerTYPE(self._log2)
            self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            self.slave.instantiate(callbacks=self._callbacks)
        else:
            self.slave.instantiate(logMessage=self._log3)
        self.set_reals(self.reals)
        self.set_integers(self.integers)

    def _log2(self, env, name, status, category, message):
        self.log.append((status, message.decode()))

    def _log3(self, env, status, category, message):
        self.log.append((status, message.decode()))

    @property
    def messages(self) -> str:
        return "\n".join(m for _, m in self.log)

    def initialize(self) -> "Plant":
        if self.fmu.version == "2.0":
            self.slave.setupExperiment(startTime=self.start_time)
            self.slave.enterInitializationMode()
        else:
            self.slave.enterInitializationMode(startTime=self.start_time)
        self.slave.exitInitializationMode()
        return self

    def _vrs(self, names):
        return [self.fmu.vr(n) for n in names]

    def set_reals(self, values: dict) -> None:
        if values:
            setter = self.slave.setReal if self.fmu.version == "2.0" else self.slave.setFloat64
            setter(self._vrs(values), list(values.values()))

    def set_integers(self, values: dict) -> None:
        if values:
            setter = self.slave.setInteger if self.fmu.version == "2.0" else self.slave.setInt32
            setter(self._vrs(values), list(values.values()))

    def get_reals(self, names) -> np.ndarray:
        getter = self.slave.getReal if self.fmu.version == "2.0" else self.slave.getFloat64
        return np.array(getter(self._vrs(names)))

    def outputs(self) -> np.ndarray:
        return self.get_reals(OUTPUTS)

    def step(self, t: float, h: float) -> None:
        self.slave.doStep(t, h)

    def free(self) -> None:
        self.slave.freeInstance()


def run(plant: Plant, inputs, h: float, n: int, t0: float = 0.0) -> np.ndarray:
    """Outputs at t0 + k h, k = 0..n, with ``inputs(t) -> dict`` set before each step."""
    rows = [plant.outputs()]
    for k in range(n):
        t = t0 + k * h
        plant.set_reals(inputs(t))
        plant.step(t, h)
        rows.append(plant.outputs())
    return np.array(rows)
