"""A port map against an FMU's description (no binary loaded).

:func:`check_against`: every mapped variable exists with the causality, type and
variability of its role, is a scalar (not an FMI 3.0 array), is not a discrete input of a
Model Exchange FMU (which can be set only in event mode), and where the FMU defines a
variable's unit (``<Unit><BaseUnit factor=.../>``) it has the signal's dimension and its
factor is the map's ``scale``, so that degrees mapped with scale 1 are refused. A datum
offset (an encoder zero) is the map's own ``offset``. The [start] parameters take their
signal's units.
"""

from __future__ import annotations

import numpy as np

from cosim.plant.portmap import INPUTS, Y_ORDER, PortMap
from robocosim.errors import PortMapError

#: Each SI unit of a signal as exponents of the SI base units (FMI BaseUnit), radians aside.
SI_DIMENSIONS = {"N.m": {"kg": 1, "m": 2, "s": -2}, "N": {"kg": 1, "m": 1, "s": -2},
                 "rad/s": {"s": -1}, "rad": {}, "m": {"m": 1}, "m/s": {"m": 1, "s": -1},
                 "1": {}}
#: Allowed (causalities, variabilities) of what a port map names.
ROLES = {"input": (("input",), ("continuous", "discrete")),
         "output": (("output", "local"), ("continuous", "discrete")),
         "start": (("parameter",), ("fixed", "tunable"))}
HINT = ("write a port map for this FMU (the bundled plant's, "
        "cosim/plant/portmaps/planar2r.toml, is the documented example) and pass it with "
        "--ports or plant.ports")
#: The truth about setting a structural parameter here.
#: What helps with an array (robocosim does not map arrays).
ARRAYS = ("robocosim maps scalar variables only: an FMU whose signals are arrays needs a "
          "build (or a wrapper FMU) that declares them as scalars, one per joint")
STRUCTURAL = ("structural parameters can be set only in FMI 3.0's configuration mode, which "
              "robocosim does not use: remove it and leave the FMU's start value")


def groups(portmap: PortMap) -> list[tuple[str, str, tuple[str, ...]]]:
    """(where, role, variables) of everything the map names: signals, then start values."""
    out = [(f"signals.{name}", "input", portmap.signals[name].variables)
           for name in INPUTS if name in portmap.signals]
    out += [(f"signals.{name}", "output", portmap.signals[name].variables) for name in Y_ORDER
            if name in portmap.signals]
    out += [(f"start.{key}", "start", names) for key, names in portmap.start.items()]
    return out


def variable_problems(portmap: PortMap, info, where: str, role: str,
                      names: tuple[str, ...]) -> list[str]:
    """What is wrong with the FMU variables of one group (empty: nothing)."""
    causalities, variabilities = ROLES[role]
    problems = []
    for name in names:
        var = info.variables.get(name)
        if var is None:
            problems.append(f"{portmap.source}: {where} maps {name!r}, but {info.name} has no "
                            f"such variable")
        elif var.dimensions:
            problems.append(f"{portmap.source}: {where} maps {name!r}, an array of size "
                            f"{' x '.join(var.dimensions)} (FMI 3.0 <Dimension>); a port map "
                            f"maps one scalar variable per joint, not an array or its elements")
        elif var.causality not in causalities:
            problems.append(f"{portmap.source}: {where} maps {name!r}, which has causality "
                            f"{var.causality!r} in {info.name}; expected "
                            f"{' or '.join(causalities)}"
                            + (f" ({STRUCTURAL})" if var.causality == "structuralParameter"
                               else ""))
        elif var.type not in ("Real", "Float64"):
            problems.append(f"{portmap.source}: {where} maps {name!r} of type {var.type}; "
                            f"expected Real (FMI 2.0) or Float64 (FMI 3.0)")
        elif var.variability not in variabilities:
            problems.append(f"{portmap.source}: {where} maps {name!r}, which has variability "
                            f"{var.variability!r} in {info.name}; expected "
                            f"{' or '.join(variabilities)}")
    return problems


def model_exchange_problems(portmap: PortMap, info, interface: str) -> list[str]:
    """Discrete inputs mapped for a Model Exchange run: they can be set only in event mode,
    and robocosim sets inputs at every communication point in continuous-time mode."""
    if interface != "ModelExchange":
        return []
    problems = []
    for name in INPUTS:
        for var_name in portmap.signals[name].variables if name in portmap.signals else ():
            var = info.variables.get(var_name)
            if var is not None and var.causality == "input" and var.variability == "discrete":
                problems.append(f"{portmap.source}: signals.{name}: {var_name!r} is a discrete "
                                f"input: under Model Exchange it can be set only in event "
                                f"mode, and robocosim sets inputs in continuous-time mode")
    return problems


def model_exchange_hint(info) -> str:
    """What helps with :func:`model_exchange_problems` (only what the FMU offers)."""
    if info.co_simulation:
        return ("use its Co-Simulation interface (--interface CoSimulation), where inputs are "
                "set between steps")
    return "map continuous inputs, or get a Co-Simulation build of it"


def unit_problems(portmap: PortMap, info, signal: str, group: str | None = None) -> list[str]:
    """Where the units the FMU declares disagree with the map's ``unit`` and ``scale``.

    The FMU's unit definition (SI = factor * value + offset) must have the dimension of the
    signal and ``factor`` equal to the map's scale; a datum offset is the map's business.
    ``group`` "start.q" checks the [start] parameters of ``signal`` instead of its
    variables: they take the signal's values, scale and offset.
    """
    port, problems = portmap.signals[signal], []
    names = portmap.start.get(signal, ()) if group else port.variables
    where = f"{portmap.source}: {group or f'signals.{signal}'}"
    for i, name in enumerate(names):
        var = info.variables.get(name)
        if var is None:
            continue
        if port.unit is not None and (var.unit or "") != port.unit:
            problems.append(f"{where} expects {name!r} in {port.unit!r}, but {info.name} "
                            f"declares {var.unit!r}")
        unit = info.units.get(var.unit) if var.unit else None
        if unit is None:
            continue
        dims = {k: v for k, v in unit.exponents.items() if k != "rad"}
        si = portmap.si_unit(signal, i)
        if dims != SI_DIMENSIONS[si]:
            joint = (f" (joint {i + 1} is {portmap.joint_kind(i)}: the port map's joints key)"
                     if signal in ("tau", "qd_cmd", "q", "qd") else "")
            problems.append(f"{where}: {name!r} is in {unit.name!r}, which {info.name} defines "
                            f"as {unit.exponents or 'dimensionless'}; {signal} needs {si}"
                            f"{joint}")
        elif not np.isclose(port.scale[i], unit.factor, rtol=1e-9, atol=0.0):
            problems.append(f"{where}.scale: {float(port.scale[i])!r} for {name!r}, but "
                            f"{info.name} defines {unit.name!r} as {unit.factor!r} "
                            f"{si}; expected scale = {unit.factor!r}")
    return problems


def check_against(portmap: PortMap, info, command: str,
                  interface: str = "CoSimulation") -> None:
    """Check that ``info`` (an FmuInfo) has every mapped variable, in the right role and unit.

    Inputs must be causality ``input``, outputs ``output`` (or ``local``), start values
    ``parameter``; all scalar Real/Float64; no discrete input under Model Exchange
    (:func:`model_exchange_problems`); units as :func:`unit_problems` checks them.

    Raises
    ------
    PortMapError
        The first problem found, naming the map, the key, the variable and what was expected.
    """
    for where, role, names in groups(portmap):
        problems = variable_problems(portmap, info, where, role, names)
        if problems:
            missing = "has no such variable" in problems[0]
            raise PortMapError(problems[0] + (f"; {HINT}" if missing else ""))
    problems = model_exchange_problems(portmap, info, interface)
    if problems:
        raise PortMapError(f"{problems[0]}; {model_exchange_hint(info)}")
    for name in portmap.signals:
        problems = unit_problems(portmap, info, name)
        if problems:
            raise PortMapError(problems[0])
    for name in portmap.start:
        problems = unit_problems(portmap, info, name, f"start.{name}")
        if problems:
            raise PortMapError(problems[0])
    portmap.input_for(command)
