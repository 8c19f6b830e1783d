"""From a scenario's [plant] table to an FMU, a checked port map and its parameters."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cosim import fmu as fmu_access
from cosim.plant import fit
from cosim.plant import parameters as plant_parameters
from cosim.plant import portmap as portmaps
from cosim.scenario import Scenario
from cosim.scenario.resolve import origin_of
from robocosim.errors import FmuOpenError, PortMapError, ScenarioError


@dataclass(frozen=True)
class PlantSetup:
    """Everything needed to open the plant for a scenario, checked."""

    info: fmu_access.FmuInfo
    ports: portmaps.PortMap
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    parameters: dict[str, object]
    true_parameters: dict | None   # {"a_d": [...], "a_k": [...]} when the FMU tells them
    interface: str = "CoSimulation"   # the one used: CoSimulation or ModelExchange
    isolate: bool = False             # the FMU runs in a worker process
    isolate_reason: str = ""          # why (plant.isolate, or what "auto" found)
    step_timeout: float = 60.0        # longest wait for one call of an isolated FMU (s)


def fmu_file(scenario: Scenario) -> Path:
    """The FMU the scenario names; the bundled one is built if missing or stale."""
    path = scenario.fmu_path()
    if path is None:
        from fmus.bundled import ensure_bundled

        return ensure_bundled(scenario.plant["fmi_version"])
    if not path.is_file():
        raise ScenarioError(f"{scenario.source}: plant.fmu: no such file {path}")
    return path


def _start_value(info, name: str, overrides: dict):
    if name in overrides:
        return overrides[name]
    var = info.variables.get(name)
    return None if var is None else var.start


def check_joint_kinds(ports: portmaps.PortMap, model) -> None:
    """The map's joint kinds (its ``joints`` key) must be the robot model's: they fix the
    units of each joint's signals."""
    kinds = [ports.joint_kind(i) for i in range(model.n)]
    model_kinds = [model.joint_kind(i) for i in range(model.n)]
    if kinds != model_kinds:
        raise PortMapError(f"{ports.source}: joints: the map's joints are {kinds}, the robot "
                           f"model {model.name}'s are {model_kinds}; expected the same kinds "
                           f"(they fix each joint's units)")


def check_binary(info, interface: str) -> None:
    """The archive must hold a binary of ``interface`` for this platform (not loaded here)."""
    expected = info.binary(interface)
    if expected not in info.members:
        present = sorted(m for m in info.members if m.startswith("binaries/") and
                         not m.endswith("/"))
        raise FmuOpenError(f"has no binary for this platform: expected {expected!r}, the "
                           f"archive has {present or 'no binaries'}", fmu=info.name)


def check_solver_step(scenario: Scenario, info, parameters: dict) -> None:
    """The communication step must be a whole number of the FMU's ``solver_step``."""
    value = _start_value(info, "solver_step", parameters)
    if value is None:
        return
    solver = float(value)
    ratio = scenario.step / solver
    if solver <= 0 or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
        raise ScenarioError(f"{scenario.source}: step: {scenario.step} s is not a whole "
                            f"multiple of the FMU's solver_step = {solver} s")


def true_parameters(scenario: Scenario, info, parameters: dict) -> dict | None:
    """(a_d, a_k) of the plant, when the FMU declares every physical parameter of the robot
    model by name (the bundled plant does); None otherwise: then the truth is unknown."""
    physical = {}
    for name in scenario.model.physical_defaults:
        value = _start_value(info, name, parameters)
        if value is None:
            return None
        physical[name] = float(value)
    a_d, a_k = scenario.model.true_parameters(physical)
    return {"a_d": a_d.tolist(), "a_k": a_k.tolist(), "physical": physical}


def prepare(scenario: Scenario) -> PlantSetup:
    """Locate, read and check the plant of ``scenario`` (the binary is not loaded yet)."""
    info = fmu_access.read_info(fmu_file(scenario))
    try:
        interface = fmu_access.choose_interface(info, scenario.plant.get("interface", "auto"))
    except FmuOpenError as exc:
        raise ScenarioError(f"{scenario.source}: plant.interface: {exc}") from None
    check_binary(info, interface)
    ports = portmaps.load(scenario.ports_path())
    command = scenario.law.command
    fit.check_against(ports, info, command, interface)
    model = scenario.model
    if ports.n != model.n:
        raise PortMapError(f"{ports.source}: maps {ports.n} joints; the robot model "
                           f"{model.name} has {model.n}")
    if ports.m_pos != model.m_pos or ports.orientation != model.orientation:
        has = "with" if ports.orientation else "without"
        raise PortMapError(f"{ports.source}: maps {ports.m_pos} position components {has} an "
                           f"orientation; the task of {model.name} is {list(model.task_names)}"
                           " (orientation and omega signals for rx, ry, rz)")
    check_joint_kinds(ports, scenario.model)
    own = scenario.plant["parameters"]
    parameters = {**ports.parameters_for(command), **own,
                  **ports.start_parameters(scenario.q0, scenario.qd0)}
    for name in parameters:
        var = info.variables.get(name)
        if var is None or var.causality != "parameter":
            kind = "no such variable" if var is None else f"causality {var.causality!r}"
            why = (f" ({fit.STRUCTURAL})" if var is not None and
                   var.causality == "structuralParameter" else "")
            if name in own:
                raise ScenarioError(f"{origin_of(scenario, (f'plant.parameters.{name}',))}: "
                                    f"plant.parameters.{name}: {info.name} has {kind}; "
                                    f"expected a parameter{why}")
            raise PortMapError(f"{ports.source}: [parameters] or [modes.{command}] sets "
                               f"{name!r}, but {info.name} has {kind}; expected a "
                               f"parameter{why}")
    for name, value in parameters.items():
        problem = plant_parameters.value_problem(info.variables[name], value)
        if problem and name in own:
            raise ScenarioError(f"{origin_of(scenario, (f'plant.parameters.{name}',))}: "
                                f"plant.parameters.{name}: {problem}")
        if problem:
            raise PortMapError(f"{ports.source}: [parameters] or [modes.{command}]: {problem}")
    for name in ports.parameter_units:
        problem = plant_parameters.unit_problem(ports, info, name, ports.parameter_units[name])
        if problem:
            raise PortMapError(problem)
    for name, value in own.items():
        where = origin_of(scenario, (f"plant.parameters.{name}",))
        parameters[name] = plant_parameters.to_fmu(name, value, info, ports, where)
    if interface == "CoSimulation":
        check_solver_step(scenario, info, parameters)
    isolate, why = isolation(scenario.plant["isolate"], info)
    return PlantSetup(info, ports, ports.input_for(command).variables,
                      tuple(ports.output_variables()), parameters,
                      true_parameters(scenario, info, parameters), interface, isolate, why,
                      scenario.plant["step_timeout_s"])


def isolation(choice, info) -> tuple[bool, str]:
    """Whether the FMU runs in a worker process, and why: ``plant.isolate`` when it is true
    or false; for "auto", in this process only when robocosim built this very archive (its
    SHA-256 is in the build record, :mod:`fmus.registry`), whatever its XML claims."""
    if isinstance(choice, bool):
        return choice, f"plant.isolate = {'true' if choice else 'false'}"
    from fmus.registry import built_here

    if built_here(info.sha256):
        return False, "auto: built by robocosim (its SHA-256 is in the build record)"
    return True, "auto: not built by robocosim (its SHA-256 is not in the build record)"


def check_initial_state(scenario: Scenario, setup: PlantSetup, y_si: np.ndarray) -> None:
    """After initialisation the plant must be where the scenario starts it.

    With a port map that has no [start] parameters the FMU's own start values rule; a
    mismatch there would silently run another experiment than the scenario describes.
    """
    n = scenario.model.n
    for name, want, got in (("q", scenario.q0, y_si[:n]), ("qd", scenario.qd0, y_si[n:2 * n])):
        if not np.allclose(got, want, rtol=1e-9, atol=1e-9):
            raise FmuOpenError(f"starts at {name} = {np.round(got, 9).tolist()}, but the scenario "
                           f"says initial.{name} = {np.asarray(want).tolist()}; add "
                           f"[start] {name} parameters to the port map or fix the scenario",
                           fmu=setup.info.name, time=scenario.start_time)
    if not np.all(np.isfinite(y_si)):
        raise FmuOpenError(f"gives non-finite outputs after initialisation: {y_si.tolist()}",
                       fmu=setup.info.name, time=scenario.start_time)
