"""Writing an SSP system: the SSD, one SSV parameter set per component, the zipped .ssp.

The SSD lists every component with its connectors (type and unit), the connections, the
units, and the default experiment; the fixed step goes into the Open Simulation Platform's
annotation of the default experiment, where libcosim reads it. Each component's parameter
values go into ``resources/<component>.ssv``, bound to it, with the definitions of the units
they use (SSP 1.0: a parameter's unit references a unit of the enclosing file). The archive
is deterministic (the same system and FMUs give the same bytes) and written as every archive
robocosim writes (:mod:`fmus.archive`: the same entry and file modes as the FMUs).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from cosim.ssp.model import (OSP, OSP_TYPE, ROBOCOSIM, ROBOCOSIM_TYPE, SSC, SSD, SSD_NAME, SSV,
                             Component, Connection, Parameter, System, Unit)
from fmus.archive import write_zip

__all__ = ["ssd_xml", "ssv_xml", "write_ssp"]

PREFIXES = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "osp": OSP, "rc": ROBOCOSIM}


def _q(prefix: str, tag: str) -> str:
    return f"{{{PREFIXES[prefix]}}}{tag}"


def _number(value: float) -> str:
    return repr(float(value))


def _value(p: Parameter) -> str:
    if p.type == "Real":
        return _number(p.value)
    if p.type == "Boolean":
        return "true" if p.value else "false"
    return str(int(p.value)) if p.type == "Integer" else str(p.value)


def _tostring(root: ET.Element) -> bytes:
    for prefix, uri in PREFIXES.items():
        ET.register_namespace(prefix, uri)
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def _units(parent: ET.Element, prefix: str, units) -> None:
    """An ``<prefix>:Units`` element defining ``units`` (ssc:Unit with its ssc:BaseUnit)."""
    element = ET.SubElement(parent, _q(prefix, "Units"))
    for unit in units:
        u = ET.SubElement(element, _q("ssc", "Unit"), {"name": unit.name})
        base = {k: str(v) for k, v in unit.exponents.items()}
        if unit.factor != 1.0:
            base["factor"] = _number(unit.factor)
        if unit.offset != 0.0:
            base["offset"] = _number(unit.offset)
        ET.SubElement(u, _q("ssc", "BaseUnit"), base)


def ssv_xml(component: Component, units: dict[str, Unit] | None = None) -> bytes:
    """The SSV parameter set of ``component``: its parameters, typed, with units, and the
    definitions (from ``units``) of the units they use.

    Raises
    ------
    ValueError
        A parameter's unit has no definition in ``units``.
    """
    root = ET.Element(_q("ssv", "ParameterSet"), {"version": "1.0", "name": component.name})
    parameters = ET.SubElement(root, _q("ssv", "Parameters"))
    used = []
    for p in component.parameters:
        element = ET.SubElement(parameters, _q("ssv", "Parameter"), {"name": p.name})
        attributes = {"value": _value(p)}
        if p.unit and p.type == "Real":
            attributes["unit"] = p.unit
            used += [] if p.unit in used else [p.unit]
        ET.SubElement(element, _q("ssv", p.type), attributes)
    missing = [u for u in used if u not in (units or {})]
    if missing:
        raise ValueError(f"parameter set of {component.name}: no definition of the units "
                         f"{missing}")
    if used:
        _units(root, "ssv", [units[u] for u in sorted(used)])
    return _tostring(root)


def _component(parent: ET.Element, c: Component) -> None:
    element = ET.SubElement(parent, _q("ssd", "Component"), {
        "name": c.name, "type": "application/x-fmu-sharedlibrary", "source": c.source})
    connectors = ET.SubElement(element, _q("ssd", "Connectors"))
    for conn in c.connectors:
        node = ET.SubElement(connectors, _q("ssd", "Connector"),
                             {"name": conn.name, "kind": conn.kind})
        ET.SubElement(node, _q("ssc", conn.type), {"unit": conn.unit} if conn.unit else {})
    if c.parameter_file:
        bindings = ET.SubElement(element, _q("ssd", "ParameterBindings"))
        ET.SubElement(bindings, _q("ssd", "ParameterBinding"), {
            "type": "application/x-ssp-parameter-set", "source": c.parameter_file})


def _connection(parent: ET.Element, c: Connection) -> None:
    element = ET.SubElement(parent, _q("ssd", "Connection"), {
        "startElement": c.start[0], "startConnector": c.start[1],
        "endElement": c.end[0], "endConnector": c.end[1]})
    if c.transformed:
        ET.SubElement(element, _q("ssc", "LinearTransformation"), {
            "factor": _number(1.0 if c.factor is None else c.factor),
            "offset": _number(0.0 if c.offset is None else c.offset)})


def _experiment(root: ET.Element, system: System) -> None:
    attributes = {"startTime": _number(system.start_time)}
    if system.stop_time is not None:
        attributes["stopTime"] = _number(system.stop_time)
    experiment = ET.SubElement(root, _q("ssd", "DefaultExperiment"), attributes)
    if system.step_size is not None:
        annotations = ET.SubElement(experiment, _q("ssd", "Annotations"))
        annotation = ET.SubElement(annotations, _q("ssc", "Annotation"), {"type": OSP_TYPE})
        algorithm = ET.SubElement(annotation, _q("osp", "Algorithm"))
        ET.SubElement(algorithm, _q("osp", "FixedStepAlgorithm"),
                      {"baseStepSize": _number(system.step_size)})


def ssd_xml(system: System) -> bytes:
    """The SystemStructure.ssd of ``system``."""
    root = ET.Element(_q("ssd", "SystemStructureDescription"),
                      {"name": system.name, "version": "1.0",
                       "generationTool": "robocosim cosim/ssp"})
    node = ET.SubElement(root, _q("ssd", "System"),
                         {"name": system.name, "description": system.description})
    elements = ET.SubElement(node, _q("ssd", "Elements"))
    for component in system.components:
        _component(elements, component)
    connections = ET.SubElement(node, _q("ssd", "Connections"))
    for connection in system.connections:
        _connection(connections, connection)
    if system.units:
        _units(root, "ssd", system.units.values())
    _experiment(root, system)
    if system.scenario is not None:
        annotations = ET.SubElement(root, _q("ssd", "Annotations"))
        annotation = ET.SubElement(annotations, _q("ssc", "Annotation"),
                                   {"type": ROBOCOSIM_TYPE})
        origin = {"scenario": system.scenario, **{k: v for k, v in (
            ("law", system.law), ("robot", system.robot)) if v}}
        if system.error_window is not None:
            origin["errorWindow"] = " ".join(_number(t) for t in system.error_window)
        ET.SubElement(annotation, _q("rc", "Origin"), origin)
    return _tostring(root)


def write_ssp(system: System, fmus: dict[str, Path], target: Path | str) -> Path:
    """Zip the SSD, the parameter sets and the FMUs (archive path -> file) into ``target``.

    The file is replaced atomically, so that a reader never sees half an archive.
    """
    entries = [(SSD_NAME, ssd_xml(system))]
    entries += [(c.parameter_file, ssv_xml(c, system.units)) for c in system.components
                if c.parameter_file]
    entries += [(name, Path(fmus[name]).read_bytes()) for name in sorted(fmus)]
    return write_zip(target, entries)
