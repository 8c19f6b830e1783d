"""Binding an SSP system to its FMUs, checked before anything is instantiated.

Each component's FMU must be in the archive and have a Co-Simulation interface; each
connector must be a variable of that FMU with the same causality, type and unit; each
connection must join an output connector to an input connector of known components, with
units of the same dimension (converted where their factors differ) unless it carries its own
linear transformation; each parameter value must name an input or parameter of the FMU and
have its type. Every failure is an :class:`~robocosim.errors.SspError` naming the element.
"""

from __future__ import annotations

import math

from dataclasses import dataclass

from cosim import fmu as fmu_access
from cosim.fmu.archive import FmuInfo, UnitInfo
from cosim.ssp.model import Component, Connection, Connector, Parameter, System, Unit
from cosim.ssp.read import SspArchive
from robocosim.errors import FmuOpenError, SspError

__all__ = ["BoundComponent", "BoundSystem", "Link", "bind"]

FMI_TYPES = {"Real": {"Real", "Float64", "Float32"},
             "Integer": {"Integer", "Int32", "Int64", "Int16", "Int8", "UInt32", "UInt16",
                         "UInt8", "Enumeration"},
             "Boolean": {"Boolean"}, "String": {"String"}}
CAUSALITY = {"input": "input", "output": "output", "parameter": "parameter",
             "calculatedParameter": "calculatedParameter"}


@dataclass(frozen=True)
class BoundComponent:
    """A component, its FMU's description and the parameter values to set (typed)."""

    component: Component
    info: FmuInfo
    parameters: dict[str, object]

    @property
    def name(self) -> str:
        return self.component.name


@dataclass(frozen=True)
class Link:
    """A checked connection: the end receives ``factor * start + offset``."""

    connection: Connection
    factor: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class BoundSystem:
    """A system whose every element was checked against its FMUs."""

    archive: SspArchive
    system: System
    components: dict[str, BoundComponent]
    links: tuple[Link, ...]


def _fmi_type(ssp_type: str, var) -> bool:
    return var.type in FMI_TYPES.get(ssp_type, ())


def _ssp_type(var) -> str:
    return next((k for k, v in FMI_TYPES.items() if var.type in v), var.type)


def _open(archive: SspArchive, c: Component) -> FmuInfo:
    where = f"component {c.name!r}"
    source = c.source.removeprefix("./")
    if source not in archive.members:
        fmus = sorted(m for m in archive.members if m.endswith(".fmu"))
        raise SspError(f"{where}: its FMU {c.source!r} is not in {archive.path.name}; the "
                       f"archive holds {fmus or 'no FMU'}")
    try:
        info = fmu_access.read_info(archive.path_of(source))
    except FmuOpenError as exc:
        raise SspError(f"{where}: {exc}") from None
    if not info.co_simulation:
        raise SspError(f"{where}: {info.name} has no Co-Simulation interface; expected a "
                       "Co-Simulation FMU")
    return info


def _check_connector(c: Component, conn: Connector, info: FmuInfo) -> None:
    where = f"component {c.name!r}: connector {conn.name!r}"
    var = info.variables.get(conn.name)
    if var is None:
        ports = sorted(n for n, v in info.variables.items()
                       if v.causality in ("input", "output"))
        raise SspError(f"{where}: {info.name} has no variable of that name; expected one of "
                       f"its inputs and outputs {ports}")
    if CAUSALITY.get(conn.kind) != var.causality:
        raise SspError(f"{where}: kind {conn.kind!r}, but {info.name} declares it as "
                       f"{var.causality!r}")
    if not _fmi_type(conn.type, var):
        raise SspError(f"{where}: type {conn.type}, but {info.name} declares it as {var.type}")
    if conn.unit and var.unit and conn.unit != var.unit:
        raise SspError(f"{where}: unit {conn.unit!r}, but {info.name} declares {var.unit!r}")


def _typed(p: Parameter, var, info: FmuInfo, component: str):
    where = (f"parameter {p.name!r} of component {component!r}"
             + (f" (in {p.source})" if p.source else ""))
    if var is None:
        raise SspError(f"{where}: {info.name} has no variable of that name")
    if var.causality not in ("parameter", "input"):
        raise SspError(f"{where}: {info.name} declares it as {var.causality!r}; expected a "
                       "parameter or an input")
    if not _fmi_type(p.type, var):
        raise SspError(f"{where}: expected an ssv:{_ssp_type(var)} value ({info.name} "
                       f"declares {p.name} as {var.type}), got ssv:{p.type}")
    text = str(p.value).strip()
    number = None
    try:
        if p.type == "Real":
            number = float(text)
        elif p.type == "Integer":
            number = int(text)
    except ValueError:
        pass
    if p.type == "Real" and number is not None:
        if not math.isfinite(number):
            raise SspError(f"{where}: value {text!r}: expected a finite Real")
        return number
    if p.type == "Integer" and number is not None:
        if not -2**31 <= number < 2**31:        # fmi2Integer, FMI 3.0's Int32: 32 bits
            raise SspError(f"{where}: value {text!r} does not fit a 32-bit Integer "
                           f"(expected -2147483648 to 2147483647)")
        return number
    if p.type == "Boolean" and text in ("true", "false", "1", "0"):
        return text in ("true", "1")
    if p.type == "String":
        return text
    raise SspError(f"{where}: value {text!r} is not a valid {p.type}")


def _unit(name: str | None, system: System, info: FmuInfo) -> Unit | UnitInfo | None:
    if name is None:
        return None
    return system.units.get(name) or info.units.get(name)


def _link(connection: Connection, bound: dict[str, BoundComponent], system: System) -> Link:
    where = f"connection {connection.label()}"
    ends = []
    for (name, connector), kind in ((connection.start, "output"), (connection.end, "input")):
        b = bound.get(name)
        if b is None:
            raise SspError(f"{where}: no component {name!r}; expected one of {sorted(bound)}")
        conn = b.component.connector(connector)
        if conn is None:
            names = [c.name for c in b.component.connectors]
            raise SspError(f"{where}: component {name!r} has no connector {connector!r}; "
                           f"expected one of {names}")
        if conn.kind != kind:
            raise SspError(f"{where}: {name}.{connector} is an {conn.kind}; a connection goes "
                           "from an output to an input")
        var = b.info.variables[connector]
        unit_name = conn.unit or var.unit
        ends.append((unit_name, _unit(unit_name, system, b.info), var.type))
    (su_name, su, _), (eu_name, eu, _) = ends
    if connection.transformed:
        return Link(connection, 1.0 if connection.factor is None else connection.factor,
                    0.0 if connection.offset is None else connection.offset)
    if su_name is None or eu_name is None or su_name == eu_name:
        return Link(connection)
    if su is None or eu is None or su.exponents != eu.exponents:
        raise SspError(f"{where}: unit mismatch: {su_name!r} against {eu_name!r} (different "
                       "quantities, or a unit without a definition); expected the same unit "
                       "or a LinearTransformation")
    return Link(connection, su.factor / eu.factor, (su.offset - eu.offset) / eu.factor)


def bind(archive: SspArchive) -> BoundSystem:
    """Check ``archive``'s system against its FMUs (read, not loaded)."""
    system, bound = archive.system, {}
    for c in system.components:
        info = _open(archive, c)
        for conn in c.connectors:
            _check_connector(c, conn, info)
        params = {p.name: _typed(p, info.variables.get(p.name), info, c.name)
                  for p in c.parameters}
        bound[c.name] = BoundComponent(c, info, params)
    links = tuple(_link(conn, bound, system) for conn in system.connections)
    fed: dict[tuple[str, str], str] = {}
    for link in links:
        end = link.connection.end
        if end in fed:
            raise SspError(f"connection {link.connection.label()}: {'.'.join(end)} is already "
                           f"fed by {fed[end]}; an input takes one connection")
        fed[end] = ".".join(link.connection.start)
    return BoundSystem(archive, system, bound, links)
