"""The static half of ``robocosim check``.

The static checks read the archive and its modelDescription.xml only (the binary is not
loaded): the archive is safe to open, fmpy's validation, the interface, a binary for this
platform, the port map, every mapped variable (existence, causality, type, variability),
the units each one declares against the map's ``unit`` and ``scale``, the map's parameter
overrides.
"""

from __future__ import annotations

from pathlib import Path

from cosim import fmu as fmu_access
from cosim.doctor.rows import FAIL, PASS, SKIP, Options, Row, Target
from cosim.plant import portmap as portmaps
from cosim.plant.setup import check_binary
from robocosim.errors import FmuOpenError, PortMapError

#: Static checks whose failure still lets the binary be tried.
NOT_ESSENTIAL = {"fmpy validation"}
DEFAULT_STEP = 0.005


TODO_ARCHIVE = ("not a usable FMU: get an intact copy from its vendor (archives with unsafe or "
                "corrupt entries are refused, never extracted)")
TODO_VALIDATION = ("its modelDescription.xml breaks the FMI standard: report it to the FMU's "
                   "vendor; the checks below show whether it runs regardless")


def checks(path: Path, opt: Options, rows: list[Row]) -> Target | None:
    try:
        info = fmu_access.read_info(path)
    except FmuOpenError as exc:
        rows.append(Row("archive", FAIL, str(exc), TODO_ARCHIVE))
        return None
    rows.append(Row("archive", PASS, f"model {info.model_name!r}, FMI {info.fmi_version}, "
                                     f"{len(info.members)} entries, none unsafe"))
    problems = fmu_access.validate(info)
    more = f" (+{len(problems) - 3} more)" if len(problems) > 3 else ""
    rows.append(Row("fmpy validation", FAIL, "; ".join(problems[:3]) + more, TODO_VALIDATION)
                if problems else Row("fmpy validation", PASS, "no problems"))
    interface = _interface(info, opt, rows)
    ports = _ports(opt, rows)
    if interface is None or ports is None:
        return None
    command = _command(ports, opt, rows)
    _variables(info, ports, rows)
    _units(info, ports, rows)
    parameters = _parameters(info, ports, command, rows) if command else None
    if command is None or parameters is None:
        return None
    step = opt.step or info.default_step or DEFAULT_STEP
    return Target(info, interface, ports, command, ports.input_for(command).variables,
                  tuple(ports.output_variables()), parameters, step)


def _interface(info, opt: Options, rows: list[Row]) -> str | None:
    try:
        chosen = fmu_access.choose_interface(info, opt.interface)
    except FmuOpenError as exc:
        rows.append(Row("interface", FAIL, str(exc),
                        "choose an interface the FMU has (--interface), or get a Co-Simulation "
                        "or Model Exchange build of it"))
        return None
    how = ("steps itself" if chosen == "CoSimulation" else
           "integrated by fmpy's CVode at the communication step")
    rows.append(Row("interface", PASS, f"{chosen} ({how}); the FMU has "
                                       f"{', '.join(info.interfaces)}"))
    try:
        check_binary(info, chosen)
    except FmuOpenError as exc:
        rows.append(Row("binary", FAIL, str(exc),
                        "ask the vendor for a build for this platform"))
        return None
    rows.append(Row("binary", PASS, f"{info.binary(chosen)} (not loaded yet)"))
    return chosen


def _ports(opt: Options, rows: list[Row]) -> portmaps.PortMap | None:
    try:
        ports = portmaps.load(opt.ports)
    except PortMapError as exc:
        rows.append(Row("port map", FAIL, str(exc), f"fix the port map; {portmaps.HINT}"))
        return None
    which = "the bundled plant's" if opt.ports is None else "given"
    rows.append(Row("port map", PASS, f"{ports.source} ({which}): {ports.description}"))
    return ports


def _command(ports: portmaps.PortMap, opt: Options, rows: list[Row]) -> str | None:
    mode = opt.mode or ("torque" if "tau" in ports.signals else "velocity")
    try:
        port = ports.input_for(mode)
    except PortMapError as exc:
        rows.append(Row("command", FAIL, str(exc), "map the input of that command "
                                                   "([signals.tau] or [signals.qd_cmd])"))
        return None
    rows.append(Row("command", PASS, f"{mode}: {', '.join(port.variables)}"))
    return mode


def _variables(info, ports: portmaps.PortMap, rows: list[Row]) -> None:
    for where, role, names in portmaps.groups(ports):
        missing = [n for n in names if n not in info.variables]
        present = tuple(n for n in names if n in info.variables)
        problems = [p.split(": ", 1)[1] for p in
                    portmaps.variable_problems(ports, info, where, role, present)]
        if missing:
            problems.insert(0, f"{info.name} has no variable {', '.join(map(repr, missing))} "
                               f"(mapped by {Path(ports.source).name})")
        if problems:
            todo = ("use the names `robocosim inspect FMU` lists, with the causality this "
                    "signal needs" + (f"; {portmaps.HINT}" if missing else ""))
            rows.append(Row(f"variables {where}", FAIL, "; ".join(problems), todo))
        else:
            rows.append(Row(f"variables {where}", PASS, f"{', '.join(names)}: {role}"))


def _unit_detail(info, port: portmaps.Port, signal: str) -> str:
    var = info.variables[port.variables[0]]
    unit = info.units.get(var.unit) if var.unit else None
    if var.unit is None:
        return f"no unit declared; the map's scale {port.scale.tolist()} is taken as given"
    if unit is None:
        return f"{var.unit!r} (no unit definition to check the scale against)"
    offset = f", offset {port.offset.tolist()}" if port.offset.any() else ""
    return (f"{var.unit!r} = {unit.factor:.10g} {portmaps.SI_UNITS[signal]} = the map's "
            f"scale{offset}")


def _units(info, ports: portmaps.PortMap, rows: list[Row]) -> None:
    for signal, port in ports.signals.items():
        if any(v not in info.variables for v in port.variables):
            rows.append(Row(f"units {signal}", SKIP, "not checked: a variable is missing"))
            continue
        problems = portmaps.unit_problems(ports, info, signal)
        if problems:
            rows.append(Row(f"units {signal}", FAIL, "; ".join(problems),
                            "make the map's unit and scale those the FMU declares (SI = scale "
                            "* FMU value + offset)"))
        else:
            rows.append(Row(f"units {signal}", PASS, _unit_detail(info, port, signal)))


def _parameters(info, ports: portmaps.PortMap, command: str, rows: list[Row]) -> dict | None:
    values, bad = ports.parameters_for(command), []
    for name in values:
        var = info.variables.get(name)
        if var is None:
            bad.append(f"{name!r} (no such variable)")
        elif var.causality != "parameter":
            bad.append(f"{name!r} (causality {var.causality!r})")
    if bad:
        rows.append(Row("parameters", FAIL, f"the map sets {', '.join(bad)}; expected "
                                            f"parameters of the FMU",
                        "remove them from [parameters] / [modes] or fix their names"))
        return None
    shown = ", ".join(f"{k} = {v!r}" for k, v in values.items()) or "none"
    rows.append(Row("parameters", PASS, f"overrides for {command}: {shown}"))
    return values
