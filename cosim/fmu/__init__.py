"""FMU access: the only part of robocosim that imports fmpy.

``read_info(path)`` reads an FMU's description without loading its binary;
``open_plant(info, inputs, outputs, parameters)`` instantiates and initialises it behind
fixed buffers (``plant.u``, ``plant.y``; ``read()``, ``write()``, ``step(t, h)``, ``close()``).
"""

from __future__ import annotations

from cosim.fmu.archive import FmuInfo, VariableInfo, read_info, sha256_of
from cosim.fmu.logger import MessageLog
from cosim.fmu.slave import CoSimPlant


def open_plant(info: FmuInfo, inputs, outputs, parameters=None, *, start_time: float = 0.0,
               log: MessageLog | None = None):
    """An initialised plant for ``info``: Co-Simulation when the FMU has it."""
    return CoSimPlant(info, inputs, outputs, parameters, start_time=start_time, log=log)


__all__ = ["FmuInfo", "VariableInfo", "MessageLog", "CoSimPlant", "open_plant", "read_info",
           "sha256_of"]
