"""FMU access: the only part of robocosim that imports fmpy.

``read_info(path)`` reads an FMU's description without loading its binary;
``open_plant(info, inputs, outputs, parameters)`` instantiates and initialises it behind
fixed buffers (``plant.u``, ``plant.y``; ``read()``, ``write()``, ``step(t, h)``, ``close()``):
a Co-Simulation FMU steps itself, a Model Exchange one is integrated by fmpy's CVode, and
with ``isolate=True`` either runs in a worker process, so that a crash of its binary ends
the run with an error instead of ending the host.
"""

from __future__ import annotations

from cosim.fmu.archive import FmuInfo, UnitInfo, VariableInfo, read_info, sha256_of, validate
from cosim.fmu.interfaces import (INTERFACES, SCHEDULED_UNSUPPORTED, choose_interface,
                                  interfaces_text, open_in_process)
from cosim.fmu.logger import MessageLog


def open_plant(info: FmuInfo, inputs, outputs, parameters=None, *, start_time: float = 0.0,
               log: MessageLog | None = None, interface: str = "auto", isolate: bool = False,
               timeout: float = 60.0):
    """An initialised plant for ``info`` (see the module docstring).

    Parameters
    ----------
    info : FmuInfo
        From :func:`read_info`.
    inputs, outputs : sequence of str
        The Real/Float64 variables behind ``plant.u`` and ``plant.y``.
    parameters : mapping, optional
        Start values set before initialisation.
    start_time : float
        The first communication point (s).
    log : MessageLog, optional
        Receives what the FMU logs.
    interface : {"auto", "CoSimulation", "ModelExchange"}
        "auto" takes Co-Simulation when the FMU has it.
    isolate : bool
        Run the FMU in a worker process (:class:`cosim.fmu.isolated.IsolatedPlant`).
    timeout : float
        With ``isolate``, the longest wait for one call (s): the worker is killed beyond it.
    """
    chosen = choose_interface(info, interface)
    if isolate:
        from cosim.fmu.isolated import IsolatedPlant

        return IsolatedPlant(info, inputs, outputs, parameters, start_time=start_time,
                             log=log, interface=chosen, timeout=timeout)
    return open_in_process(info, inputs, outputs, parameters, start_time=start_time, log=log,
                           interface=chosen)


def __getattr__(name):
    if name == "CoSimPlant":   # kept importable from here, loaded on first use
        from cosim.fmu.slave import CoSimPlant

        return CoSimPlant
    raise AttributeError(name)


__all__ = ["FmuInfo", "VariableInfo", "UnitInfo", "MessageLog", "CoSimPlant", "open_plant",
           "read_info", "sha256_of", "validate", "choose_interface", "interfaces_text",
           "INTERFACES", "SCHEDULED_UNSUPPORTED"]
