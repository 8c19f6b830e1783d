"""modelDescription.xml for FMI 2.0 and FMI 3.0, from a model's variable table.

One function per FMI version; both take the same :class:`~fmus.variables.ModelTable`, so
the value references, names, units and start values in the XML are those that the C glue
was generated from (``modelDescription.h``).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from fmus.variables import ModelTable, Variable

__all__ = ["model_description"]

GENERATION_TOOL = "robocosim fmus/build.py"
LOG_CATEGORIES = {"logEvents": "Instance life cycle (when logging is on)",
                  "logStatusError": "Errors: refused calls and values, divergence"}


def model_description(model: ModelTable, fmi_version: str, token: str, *,
                      source_files: tuple[str, ...] = (),
                      fixed_internal_step: float | None = None) -> bytes:
    """The modelDescription.xml of ``model`` for ``fmi_version`` ("2.0" or "3.0").

    Parameters
    ----------
    model : ModelTable
        The model's variable table and capabilities.
    fmi_version : {"2.0", "3.0"}
        FMI version of the XML.
    token : str
        The GUID (FMI 2.0) or instantiation token (FMI 3.0) compiled into the binary.
    source_files : tuple of str
        The C files of ``sources/`` to compile: FMI 2.0 lists them in ``<SourceFiles>`` of
        each interface (FMI 3.0 in ``sources/buildDescription.xml``, not here).
    fixed_internal_step : float, optional
        The fixed internal step (s) of Co-Simulation: FMI 3.0's ``fixedInternalStepSize``.

    Every Co-Simulation interface declares ``canHandleVariableCommunicationStepSize="false"``:
    the glue accepts only whole numbers of its fixed step, so a master keeps one step size.
    """
    if fmi_version == "2.0":
        root = _fmi2(model, token, source_files)
    elif fmi_version == "3.0":
        root = _fmi3(model, token, fixed_internal_step)
    else:
        raise ValueError(f"FMI version {fmi_version!r}: expected '2.0' or '3.0'")
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"


def _number(value: float | int) -> str:
    return repr(value) if isinstance(value, int) else repr(float(value))


def _root(model: ModelTable, fmi_version: str, token_name: str, token: str) -> ET.Element:
    return ET.Element("fmiModelDescription", {
        "fmiVersion": fmi_version, "modelName": model.identifier, token_name: token,
        "description": model.description, "generationTool": GENERATION_TOOL,
        "variableNamingConvention": "structured"})


def _interfaces(root: ET.Element, model: ModelTable, extra: dict[str, dict[str, str]],
                source_files: tuple[str, ...] = ()):
    names = {"MODEL_EXCHANGE": "ModelExchange", "CO_SIMULATION": "CoSimulation"}
    for capability in ("MODEL_EXCHANGE", "CO_SIMULATION"):
        if capability in model.capabilities:
            element = ET.SubElement(root, names[capability], {
                "modelIdentifier": model.identifier, **extra[capability]})
            if source_files:
                files = ET.SubElement(element, "SourceFiles")
                for name in source_files:
                    ET.SubElement(files, "File", {"name": name})


def _units_and_categories(root: ET.Element, model: ModelTable) -> None:
    units = ET.SubElement(root, "UnitDefinitions")
    for name, exponents in model.units.items():
        unit = ET.SubElement(units, "Unit", {"name": name})
        ET.SubElement(unit, "BaseUnit", {k: str(v) for k, v in exponents.items()})
    categories = ET.SubElement(root, "LogCategories")
    for name, description in LOG_CATEGORIES.items():
        ET.SubElement(categories, "Category", {"name": name, "description": description})
    experiment = {"start_time": "startTime", "stop_time": "stopTime", "step_size": "stepSize"}
    ET.SubElement(root, "DefaultExperiment", {
        experiment[k]: _number(v) for k, v in model.experiment.items() if k in experiment})


def _attributes(v: Variable) -> dict[str, str]:
    """Attributes that both versions write on the variable itself."""
    attributes = {"name": v.name, "valueReference": str(v.value_reference),
                  "description": v.description, "causality": v.causality,
                  "variability": v.variability}
    if v.causality in ("output", "local"):
        attributes["initial"] = "calculated"
    return attributes


def _type_attributes(v: Variable) -> dict[str, str]:
    """start, min, max and unit (on the type element in FMI 2.0, the variable in 3.0)."""
    attributes = {}
    if v.start is not None:
        attributes["start"] = _number(v.start)
    lower = 0.0 if v.positive and v.min is None else v.min
    if lower is not None:
        attributes["min"] = _number(int(lower) if v.type == "Int32" else lower)
    if v.max is not None:
        attributes["max"] = _number(int(v.max) if v.type == "Int32" else v.max)
    if v.unit is not None:
        attributes["unit"] = v.unit
    return attributes


def _initial_unknowns(model: ModelTable) -> list[Variable]:
    """Outputs, states and derivatives, all calculated at initialisation."""
    states = {v.name for pair in model.states for v in pair}
    return [v for v in model.variables if v.causality == "output" or v.name in states]


def _dependencies(v: Variable, number: dict[str, int]) -> dict[str, str]:
    """The ``dependencies`` attribute of an output: the knowns (inputs, continuous states) it
    depends on directly, by index (FMI 2.0) or value reference (FMI 3.0), in increasing
    order. None declared means no attribute: FMI reads that as depending on every known."""
    if v.depends_on is None:
        return {}
    return {"dependencies": " ".join(str(i) for i in sorted(number[n] for n in v.depends_on))}


def _fmi2(model: ModelTable, token: str, source_files: tuple[str, ...]) -> ET.Element:
    root = _root(model, "2.0", "guid", token)
    root.set("numberOfEventIndicators", "0")
    flags = {"canNotUseMemoryManagementFunctions": "true"}
    _interfaces(root, model, {"MODEL_EXCHANGE": flags, "CO_SIMULATION": {
        **flags, "canHandleVariableCommunicationStepSize": "false"}}, source_files)
    _units_and_categories(root, model)
    variables = ET.SubElement(root, "ModelVariables")
    index = {v.name: i for i, v in enumerate(model.variables, start=1)}
    for v in model.variables:
        element = ET.SubElement(variables, "ScalarVariable", _attributes(v))
        typed = _type_attributes(v)
        if v.derivative_of is not None:
            typed["derivative"] = str(index[v.derivative_of])
        ET.SubElement(element, "Real" if v.type == "Float64" else "Integer", typed)
    structure = ET.SubElement(root, "ModelStructure")
    for name, unknowns in (("Outputs", model.with_causality("output")),
                           ("Derivatives", [d for _, d in model.states]),
                           ("InitialUnknowns", _initial_unknowns(model))):
        if unknowns:
            group = ET.SubElement(structure, name)
            for v in unknowns:
                ET.SubElement(group, "Unknown", {
                    "index": str(index[v.name]),
                    **(_dependencies(v, index) if name == "Outputs" else {})})
    return root


def _fmi3(model: ModelTable, token: str, fixed_internal_step: float | None) -> ET.Element:
    root = _root(model, "3.0", "instantiationToken", token)
    step = {} if fixed_internal_step is None else {
        "fixedInternalStepSize": _number(fixed_internal_step)}
    _interfaces(root, model, {
        "MODEL_EXCHANGE": {"canGetAndSetFMUState": "false"},
        "CO_SIMULATION": {"canHandleVariableCommunicationStepSize": "false",
                          "canGetAndSetFMUState": "false", "hasEventMode": "false", **step}})
    _units_and_categories(root, model)
    variables = ET.SubElement(root, "ModelVariables")
    time = {"name": "time", "valueReference": "0", "causality": "independent",
            "variability": "continuous", "description": "Simulation time"}
    ET.SubElement(variables, "Float64", {**time, **({"unit": "s"} if "s" in model.units else {})})
    vr = {v.name: v.value_reference for v in model.variables}
    for v in model.variables:
        attributes = {**_attributes(v), **_type_attributes(v)}
        if v.derivative_of is not None:
            attributes["derivative"] = str(vr[v.derivative_of])
        ET.SubElement(variables, v.type, attributes)
    structure = ET.SubElement(root, "ModelStructure")
    for name, unknowns in (("Output", model.with_causality("output")),
                           ("ContinuousStateDerivative", [d for _, d in model.states]),
                           ("InitialUnknown", _initial_unknowns(model))):
        for v in unknowns:
            ET.SubElement(structure, name, {
                "valueReference": str(v.value_reference),
                **(_dependencies(v, vr) if name == "Output" else {})})
    return root
