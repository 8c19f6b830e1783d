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
from cosim.fmu.logger import MessageLog
from robocosim.errors import FmuOpenError

INTERFACES = ("auto", "CoSimulation", "ModelExchange")


def choose_interface(info: FmuInfo, requested: str = "auto") -> str:
    """The interface to use: the one ``requested``, or Co-Simulation when there is one.

    Raises
    ------
    FmuOpenError
        ``requested`` is unknown, or the FMU does not have it.
    """
    if requested not in INTERFACES:
        raise FmuOpenError(f"interface {requested!r}: expected one of {list(INTERFACES)}",
                           fmu=info.name)
    if requested == "auto":
        if not info.interfaces:
            raise FmuOpenError("declares neither a Co-Simulation nor a Model Exchange "
                               "interface", fmu=info.name)
        return info.interfaces[0]
    if requested not in info.interfaces:
        raise FmuOpenError(f"has no {requested} interface (it has "
                           f"{', '.join(info.interfaces) or 'none'}); ask for "
                           f"{' or '.join(repr(i) for i in info.interfaces + ['auto'])}",
                           fmu=info.name)
    return requested


def open_plant(info: FmuInfo, inputs, outputs, parameters=None, *, start_time: float = 0.0,
               log: MessageLog | None = None, interface: str = "auto", isolate: bool = False):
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
    """
    chosen = choose_interface(info, interface)
    if isolate:
        from cosim.fmu.isolated import IsolatedPlant

        return IsolatedPlant(info, inputs, outputs, parameters, start_time=start_time,
                             log=log, interface=chosen)
    if chosen == "ModelExchange":
        from cosim.fmu.model_exchange import MEPlant

        return MEPlant(info, inputs, outputs, parameters, start_time=start_time, log=log)
    from cosim.fmu.slave import CoSimPlant

    return CoSimPlant(info, inputs, outputs, parameters, start_time=start_time, log=log)


def __getattr__(name):
    if name == "CoSimPlant":   # kept importable from here, loaded on first use
        from cosim.fmu.slave import CoSimPlant

        return CoSimPlant
    raise AttributeError(name)


__all__ = ["FmuInfo", "VariableInfo", "UnitInfo", "MessageLog", "CoSimPlant", "open_plant",
           "read_info", "sha256_of", "validate", "choose_interface", "INTERFACES"]
