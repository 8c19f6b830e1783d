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
from cosim.plant import fit
from cosim.plant.parameters import value_problem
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
    _variables(info, ports, interface, rows)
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
        todo = (f"choose an interface the FMU has (--interface "
                f"{' or '.join(info.interfaces)})" if info.interfaces else
                "ask the FMU's vendor for a Co-Simulation or Model Exchange build of it "
                "(robocosim drives no other interface)")
        rows.append(Row("interface", FAIL, str(exc), todo))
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
        rows.append(Row("port map", FAIL, str(exc), f"fix the port map; {fit.HINT}"))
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


def _variables(info, ports: portmaps.PortMap, interface: str, rows: list[Row]) -> None:
    exchange: dict[str, list[str]] = {}
    for problem in fit.model_exchange_problems(ports, info, interface):
        _, where, text = problem.split(": ", 2)
        exchange.setdefault(where, []).append(text)
    for where, role, names in fit.groups(ports):
        missing = [n for n in names if n not in info.variables]
        present = tuple(n for n in names if n in info.variables)
        problems = [p.split(": ", 1)[1] for p in
                    fit.variable_problems(ports, info, where, role, present)]
        if missing:
            problems.insert(0, f"{info.name} has no variable {', '.join(map(repr, missing))} "
                               f"(mapped by {Path(ports.source).name})")
        todo = []
        arrays = [p for p in problems if "(FMI 3.0 <Dimension>)" in p]
        if arrays:
            todo.append(fit.ARRAYS)
        if len(arrays) < len(problems):
            todo.append("use the names `robocosim inspect FMU` lists, with the causality this "
                        "signal needs" + (f"; {fit.HINT}" if missing else ""))
        if where in exchange:
            problems += exchange[where]
            todo.append(fit.model_exchange_hint(info))
        if problems:
            rows.append(Row(f"variables {where}", FAIL, "; ".join(problems), "; ".join(todo)))
        else:
            rows.append(Row(f"variables {where}", PASS, f"{', '.join(names)}: {role}"))


def _unit_detail(info, port: portmaps.Port, si: str, names=None) -> str:
    var = info.variables[(names or port.variables)[0]]
    unit = info.units.get(var.unit) if var.unit else None
    if var.unit is None:
        return f"no unit declared; the map's scale {port.scale.tolist()} is taken as given"
    if unit is None:
        return f"{var.unit!r} (no unit definition to check the scale against)"
    offset = f", offset {port.offset.tolist()}" if port.offset.any() else ""
    return (f"{var.unit!r} = {unit.factor:.10g} {si} = the map's "
            f"scale{offset}")


def _units(info, ports: portmaps.PortMap, rows: list[Row]) -> None:
    for signal, port in ports.signals.items():
        if any(v not in info.variables for v in port.variables):
            rows.append(Row(f"units {signal}", SKIP, "not checked: a variable is missing"))
            continue
        problems = fit.unit_problems(ports, info, signal)
        if problems:
            rows.append(Row(f"units {signal}", FAIL, "; ".join(problems),
                            "make the map's unit and scale those the FMU declares (SI = scale "
                            "* FMU value + offset)"))
        else:
            rows.append(Row(f"units {signal}", PASS,
                            _unit_detail(info, port, ports.si_unit(signal, 0))))
    for signal, names in ports.start.items():
        if any(v not in info.variables for v in names):
            rows.append(Row(f"units start.{signal}", SKIP, "not checked: a variable is "
                                                           "missing"))
            continue
        problems = fit.unit_problems(ports, info, signal, f"start.{signal}")
        detail = _unit_detail(info, ports.signals[signal], ports.si_unit(signal, 0), names)
        rows.append(Row(f"units start.{signal}", FAIL, "; ".join(problems),
                        f"[start] {signal} parameters take the values, unit and scale of "
                        f"signals.{signal}: map parameters the FMU declares in that unit")
                    if problems else Row(f"units start.{signal}", PASS, f"like signals.{signal}: "
                                                                        f"{detail}"))


def _parameters(info, ports: portmaps.PortMap, command: str, rows: list[Row]) -> dict | None:
    values, bad, todo = ports.parameters_for(command), [], []
    for name in values:
        var = info.variables.get(name)
        if var is None:
            bad.append(f"{name!r} (no such variable)")
            todo.append("remove them from [parameters] / [modes] or fix their names")
        elif var.causality == "structuralParameter":
            bad.append(f"{name!r} (a structural parameter)")
            todo.append(fit.STRUCTURAL)
        elif var.causality != "parameter":
            bad.append(f"{name!r} (causality {var.causality!r})")
            todo.append("remove them from [parameters] / [modes]: only parameters are set")
        elif value_problem(var, values[name]):
            bad.append(value_problem(var, values[name]))
            todo.append("give each parameter a value of its type")
    if bad:
        rows.append(Row("parameters", FAIL, f"the map sets {', '.join(bad)}; expected "
                                            f"parameters of the FMU",
                        "; ".join(dict.fromkeys(todo))))
        return None
    shown = ", ".join(f"{k} = {v!r}" for k, v in values.items()) or "none"
    rows.append(Row("parameters", PASS, f"overrides for {command}: {shown}"))
    return values
