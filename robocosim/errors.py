"""Every error robocosim raises on purpose, in one place.

Each subclasses a builtin so that callers may catch either; each message says what was
wrong, where, and what was expected. The CLI prints ``error: <message>`` and exits with
:attr:`RobocosimError.exit_code`.
"""

from __future__ import annotations


class RobocosimError(Exception):
    """Base class. ``exit_code`` is what the CLI returns for it."""

    exit_code = 2


class ScenarioError(RobocosimError, ValueError):
    """A scenario (file, key or value) is malformed; the message names file and key."""


class SweepError(ScenarioError):
    """A sweep file is malformed; the message names the file and the key."""


class PortMapError(RobocosimError, ValueError):
    """A port map does not fit the FMU it is applied to."""


class FmuError(RobocosimError, RuntimeError):
    """An FMU could not be opened, or an FMI call failed.

    Attributes
    ----------
    fmu : str
        The FMU's file name (or model name).
    function : str or None
        The FMI function that failed, e.g. ``fmi2DoStep``.
    time : float or None
        The simulation time of the failing call (s).
    """

    exit_code = 1

    def __init__(self, message: str, *, fmu: str = "", function: str | None = None,
                 time: float | None = None):
        where = [fmu] if fmu else []
        if function:
            where.append(function)
        if time is not None:
            where.append(f"t={time:.6g} s")
        super().__init__(f"{': '.join(where)}: {message}" if where else message)
        self.fmu, self.function, self.time = fmu, function, time


class FmuOpenError(FmuError):
    """The FMU could not be read, instantiated or initialised: bad input, before any run."""

    exit_code = 2


class BuildError(RobocosimError, RuntimeError):
    """The bundled FMUs could not be compiled (missing compiler, compiler error)."""


class ClusterError(RobocosimError, RuntimeError):
    """The Dask cluster could not be started or reached."""


class DescriptionError(RobocosimError, ValueError):
    """A robot description (URDF or robot TOML) or one of its options is malformed; the
    message names the file and the element (joint, link, key) and says what was expected."""


class RunFolderError(RobocosimError, ValueError):
    """A run folder is missing files or holds something unreadable."""


class SspError(RobocosimError, ValueError):
    """An SSP system (its archive, SSD, parameter sets or the FMUs it wires) is malformed or
    cannot be run; the message names the element (component, connector, connection or
    parameter) and what was expected."""


class ControllerError(RobocosimError, ValueError):
    """A call of the controller step function (:mod:`cosim.service.controller`) with a bad
    argument: a measurement vector of the wrong size, a non-finite time or value."""


class ControllerStopped(RobocosimError, RuntimeError):
    """The law refused a step (a non-finite command or estimate, a near-singular J_hat, a
    divergence limit): the command is not given, and the controller steps no more until
    reset, as a run ends there as diverged.

    Attributes
    ----------
    status : int
        The record status code (docs/step-contract.md; :data:`cosim.master.cycle.STATUS_NAMES`).
    time : float
        The time of the refused step (s).
    """

    exit_code = 1

    def __init__(self, message: str, *, status: int, time: float):
        super().__init__(message)
        self.status, self.time = status, time


class ServiceError(RobocosimError, OSError):
    """The controller service cannot start: a malformed HOST:PORT, an address in use or one
    this process may not bind."""
