"""An SSP system as robocosim reads and writes it (SSP 1.0, one level of components).

A :class:`System` holds components (each an FMU with its connectors and the parameter values
bound to it), connections from an output connector to an input connector (optionally through
a linear transformation), the units the connectors use, the default experiment (start and
stop time, the fixed communication step) and, for systems exported by robocosim, where they
come from: the scenario, its law, its robot model and its error window (metadata in an SSP
annotation; the values themselves are the FMUs' and the parameter sets').
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: XML namespaces of SSP 1.0 and of the Open Simulation Platform's annotations (libcosim reads
#: its fixed step from those).
SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"
ROBOCOSIM = "https://robocosim.org/SSP/annotations"
OSP_TYPE = "com.opensimulationplatform"
ROBOCOSIM_TYPE = "org.robocosim"
SSD_NAME = "SystemStructure.ssd"
TYPES = ("Real", "Integer", "Boolean", "String")
KINDS = ("input", "output", "parameter", "calculatedParameter", "inout")
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@dataclass(frozen=True)
class Unit:
    """A unit: SI value = factor * value + offset, with its SI base-unit exponents."""

    name: str
    exponents: dict[str, int]
    factor: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Connector:
    """One connector of a component: an FMU variable by name."""

    name: str
    kind: str
    type: str = "Real"
    unit: str | None = None


@dataclass(frozen=True)
class Parameter:
    """A value bound to a component's variable by a parameter set (``source`` says where)."""

    name: str
    type: str
    value: float | int | bool | str
    source: str = ""
    unit: str | None = None


@dataclass(frozen=True)
class Component:
    """An FMU of the system: ``source`` is its path inside the SSP archive."""

    name: str
    source: str
    connectors: tuple[Connector, ...]
    parameters: tuple[Parameter, ...] = ()
    parameter_file: str | None = None     # where the writer puts the parameter set

    def connector(self, name: str) -> Connector | None:
        return next((c for c in self.connectors if c.name == name), None)


@dataclass(frozen=True)
class Connection:
    """start (component, connector) -> end (component, connector); with ``factor`` or
    ``offset`` the end receives factor * value + offset (SSP's LinearTransformation)."""

    start: tuple[str, str]
    end: tuple[str, str]
    factor: float | None = None
    offset: float | None = None

    @property
    def transformed(self) -> bool:
        return self.factor is not None or self.offset is not None

    def label(self) -> str:
        return f"{'.'.join(self.start)} -> {'.'.join(self.end)}"


@dataclass(frozen=True)
class System:
    """A whole SSP system (see the module docstring)."""

    name: str
    components: tuple[Component, ...]
    connections: tuple[Connection, ...]
    units: dict[str, Unit] = field(default_factory=dict)
    description: str = ""
    start_time: float = 0.0
    stop_time: float | None = None
    step_size: float | None = None
    scenario: str | None = None
    error_window: tuple[float, float] | None = None
    law: str | None = None
    robot: str | None = None

    def component(self, name: str) -> Component | None:
        return next((c for c in self.components if c.name == name), None)
