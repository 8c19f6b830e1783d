"""The FMU parameter values of a run, in the FMU's own units.

A scenario's ``plant.parameters`` are SI, like every value of a scenario. For a Real
parameter whose declared unit the FMU defines with a factor other than 1 (or an offset),
robocosim converts the value only when the port map says how, in
``[parameter_units.NAME]`` (SI = scale * FMU value + offset; the scale and offset are
checked against the FMU's definition, as a signal's are); without it the value is refused,
since passing it on unconverted would run another plant than the scenario says. Units that
the FMU does not define cannot be checked: the map's scale, if any, is taken as given. The
port map's own ``[parameters]`` and ``[modes]`` are written in the FMU's units by the
map's author and are passed on as they are.
"""

from __future__ import annotations

import math

from cosim.plant.portmap import ParameterUnit, PortMap
from robocosim.errors import PortMapError, ScenarioError

REAL_TYPES = ("Real", "Float64", "Float32")
INT_TYPES = ("Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64",
             "UInt64", "Enumeration")


def value_problem(var, value) -> str | None:
    """Why ``value`` cannot be set to the FMU variable ``var`` (its type), or None."""
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if var.type in REAL_TYPES:
        ok = number and math.isfinite(value)
        want = "a finite number"
    elif var.type in INT_TYPES:
        ok = number and math.isfinite(value) and float(value).is_integer()
        want = "an integer"
    elif var.type == "Boolean":
        ok, want = isinstance(value, bool), "true or false"
    else:
        return f"{var.name!r} is of type {var.type}, which robocosim does not set"
    return None if ok else f"{var.name!r} is {var.type}: expected {want}, got {value!r}"


def to_fmu(name: str, value, info, ports: PortMap, where: str):
    """The FMU's value for the SI ``value`` of parameter ``name`` (see the module).

    Raises
    ------
    ScenarioError
        A value in SI for a variable declared in other units, with no word from the map.
    PortMapError
        The map's [parameter_units] disagrees with the FMU's unit definition.
    """
    var, say = info.variables[name], ports.parameter_units.get(name)
    if isinstance(value, bool) or var.type not in REAL_TYPES:
        return value
    unit = info.units.get(var.unit) if var.unit else None
    if unit is None:
        return say.from_si(value) if say else value
    if say is None:
        if unit.factor == 1.0 and unit.offset == 0.0:
            return value
        si = unit.si
        offset = f" + {unit.offset!r}" if unit.offset else ""
        how = f"scale = {unit.factor!r}" + (f", offset = {unit.offset!r}" if offset else "")
        raise ScenarioError(
            f"{where}: plant.parameters.{name}: {value!r} is SI ({si}), but {info.name} "
            f"declares {name} in {var.unit!r} = {unit.factor!r} {si}{offset}; say in the port "
            f"map how to convert it ([parameter_units.\"{name}\"] {how}), or give the FMU's "
            f"own parameters in the port map's [parameters]")
    problem = unit_problem(ports, info, name, say)
    if problem:
        raise PortMapError(problem)
    return say.from_si(value)


def unit_problem(ports: PortMap, info, name: str, say: ParameterUnit) -> str | None:
    """What is wrong with the map's [parameter_units.NAME] for this FMU, or None."""
    where = f"{ports.source}: parameter_units.{name}"
    var = info.variables.get(name)
    if var is None or var.causality != "parameter":
        kind = "no such variable" if var is None else f"causality {var.causality!r}"
        return f"{where}: {info.name} has {kind}; expected a parameter"
    if say.unit is not None and (var.unit or "") != say.unit:
        return f"{where}.unit: expects {say.unit!r}, but {info.name} declares {var.unit!r}"
    unit = info.units.get(var.unit) if var.unit else None
    if unit is None:
        return None
    if not math.isclose(say.scale, unit.factor, rel_tol=1e-9):
        return (f"{where}.scale: {say.scale!r} for {name!r}, but {info.name} defines "
                f"{unit.name!r} as {unit.factor!r}; expected scale = {unit.factor!r}")
    if not math.isclose(say.offset, unit.offset, rel_tol=1e-9, abs_tol=1e-12):
        return (f"{where}.offset: {say.offset!r} for {name!r}, but {info.name} defines "
                f"{unit.name!r} with offset {unit.offset!r}; expected offset = {unit.offset!r}")
    return None
