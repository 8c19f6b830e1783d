"""Which FMI interface of an FMU a run uses, and opening a plant in this process by it.

Both the façade (:func:`cosim.fmu.open_plant`) and the worker process that holds an
isolated FMU (:mod:`cosim.fmu.worker`) open plants through :func:`open_in_process`, so
neither depends on the other.
"""

from __future__ import annotations

from cosim.fmu.archive import FmuInfo
from cosim.fmu.logger import MessageLog
from robocosim.errors import FmuOpenError

INTERFACES = ("auto", "CoSimulation", "ModelExchange")
#: Why an FMU with only FMI 3.0's Scheduled Execution interface cannot run here.
SCHEDULED_UNSUPPORTED = ("not supported: robocosim steps an FMU at fixed communication "
                         "points; a Scheduled Execution FMU is run by an external scheduler's "
                         "clock ticks")


def interfaces_text(info: FmuInfo) -> str:
    """The interfaces ``info`` declares, the unsupported one with why: for inspect."""
    names = list(info.interfaces)
    if info.scheduled_execution:
        names.append(f"ScheduledExecution ({SCHEDULED_UNSUPPORTED})")
    return ", ".join(names) or "none"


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
        if not info.interfaces and info.scheduled_execution:
            raise FmuOpenError(f"declares only the Scheduled Execution interface "
                               f"({SCHEDULED_UNSUPPORTED}); expected Co-Simulation or Model "
                               f"Exchange", fmu=info.name)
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


def open_in_process(info: FmuInfo, inputs, outputs, parameters=None, *,
                    start_time: float = 0.0, log: MessageLog | None = None,
                    interface: str = "auto"):
    """An initialised plant for ``info`` in this process: Co-Simulation
    (:class:`cosim.fmu.slave.CoSimPlant`) or Model Exchange
    (:class:`cosim.fmu.model_exchange.MEPlant`), as :func:`choose_interface` decides.

    Parameters are those of :func:`cosim.fmu.open_plant` without ``isolate`` and
    ``timeout``.
    """
    chosen = choose_interface(info, interface)
    if chosen == "ModelExchange":
        from cosim.fmu.model_exchange import MEPlant

        return MEPlant(info, inputs, outputs, parameters, start_time=start_time, log=log)
    from cosim.fmu.slave import CoSimPlant

    return CoSimPlant(info, inputs, outputs, parameters, start_time=start_time, log=log)
