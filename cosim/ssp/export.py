"""``robocosim export``: a scenario as two FMUs and the SSP system that wires them.

    DIR/controller.fmu   the scenario's law in C (fmus/controller), its gains, initial
                         estimates and trajectory as parameters starting at the scenario's
    DIR/plant.fmu        the scenario's plant: the bundled model rebuilt with the scenario's
                         parameters and initial state as its start values, or a copy of a
                         vendor FMU (whose own start values stay; the parameter set holds the
                         scenario's)
    DIR/system.ssp       SystemStructure.ssd (both components, their connectors with units,
                         the connections of the port map, the default experiment and step),
                         resources/controller.ssv and resources/plant.ssv (the scenario's
                         values), and both FMUs under resources/

Both FMUs get a Windows DLL too where MinGW-w64 is installed (:mod:`fmus.windows`).
A port map's scale and offset become the connections' linear transformations. The
controller's inputs start at the plant's initial outputs (:func:`initial_outputs`), so that a
master that steps before it first passes values on gives the law a state the plant has. Every
file is written as :mod:`fmus.archive` writes archives (the same modes).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from controller import robots
from cosim import fmu as fmu_access
from cosim.fmu.archive import FmuInfo
from cosim.plant import setup as plant_setup
from cosim.scenario import Scenario
from cosim.ssp.check import FMI_TYPES
from cosim.ssp.model import Component, Connection, Connector, Parameter, System, Unit
from cosim.ssp.write import write_ssp
from fmus.archive import publish
from fmus.build import build_fmu
from fmus.bundled import bundled_model_dir
from fmus.controller import ControllerSpec, build_controller
from fmus.controller.table import measurement_names, reference_names
from robocosim import outdir
from robocosim.errors import ScenarioError

__all__ = ["Exported", "controller_spec", "export", "initial_outputs"]

CONTROLLER, PLANT = "controller", "plant"
#: The marker file of an export folder (robocosim.outdir), listing what it wrote.
EXPORT_MARKER = ".robocosim-export"
SIGNALS_IN = ("q", "qd", "x", "xd")


@dataclass(frozen=True)
class Exported:
    controller: Path
    plant: Path
    system: Path


def initial_outputs(scenario: Scenario, a_k, physical=None) -> dict[str, float]:
    """What the plant shows at t_0, by the controller's input names (SI): q = q_0,
    qd = qd_0, x = f(q_0) (then the tip's quaternion for a task with an orientation) and
    xd = J(q_0) qd_0 with the plant's kinematic parameters ``a_k`` (the robot model's
    kernels, eqs. 1 and 2); with the plant's ``physical`` parameters (a mapping by name), x
    and xd from the plant's own sensor kernel, to the bit of its outputs."""
    from controller.laws.base import sizes_of
    from controller.native import NativeRobot, quaternion

    model = scenario.model
    q0, qd0 = np.asarray(scenario.q0, float), np.asarray(scenario.qd0, float)
    if physical is not None:
        robot = NativeRobot(model.data)
        x0, xd0 = robot.sensor(robot.mu_values(model.physical_vector(physical)), q0, qd0)
    else:
        a_k = np.asarray(a_k, float)
        x0 = np.asarray(robots.fkine(model.token, q0, a_k), float)
        if model.orientation:     # the tip's quaternion follows the positions
            x0 = np.concatenate([x0, quaternion(robots.orientation(model.token, q0))])
        xd0 = np.asarray(robots.jacobian(model.token, q0, a_k), float) @ qd0
    values = [*q0, *qd0, *x0, *xd0]
    return {name: float(v) for name, v in zip(measurement_names(sizes_of(model)), values)}


def _plant_a_k(scenario: Scenario, setup) -> np.ndarray:
    """The plant's a_k: the true one when its FMU declares the physical parameters (the
    bundled and derived plants), else the robot model's default (nominal) one."""
    if setup is not None and setup.true_parameters is not None:
        return np.asarray(setup.true_parameters["a_k"], float)
    return np.asarray(scenario.model.true_parameters({})[1], float)


def controller_spec(scenario: Scenario, reference_inputs: bool = False,
                    setup=None) -> ControllerSpec:
    """The controller FMU of ``scenario`` (its reference as inputs if asked), its inputs
    starting at the plant's initial outputs (and r(t_0) for reference inputs)."""
    known = setup is not None and setup.true_parameters is not None
    starts = initial_outputs(scenario, _plant_a_k(scenario, setup),
                             setup.true_parameters["physical"] if known else None)
    if reference_inputs:
        r0 = scenario.trajectory.sample(scenario.start_time)[0]
        from controller.laws.base import sizes_of

        starts.update(zip(reference_names(sizes_of(scenario.model)), map(float, r0)))
    return ControllerSpec(scenario.law, scenario.params, scenario.model, scenario.theta0,
                          None if reference_inputs else scenario.trajectory, scenario.step,
                          scenario.start_time, scenario.start_time + scenario.duration,
                          f"scenario {scenario.name}", scenario.data["description"],
                          input_starts=starts)


def _ssp_type(var) -> str:
    return next(k for k, types in FMI_TYPES.items() if var.type in types)


def _connector(info: FmuInfo, name: str) -> Connector:
    var = info.variables[name]
    return Connector(name, var.causality, _ssp_type(var), var.unit)


def _parameters(info: FmuInfo, values: dict) -> tuple[Parameter, ...]:
    out = []
    for name, value in values.items():
        var = info.variables[name]
        kind = _ssp_type(var)
        typed = float(value) if kind == "Real" else bool(value) if kind == "Boolean" \
            else int(value)
        out.append(Parameter(name, kind, typed, unit=var.unit if kind == "Real" else None))
    return tuple(out)


def _plant_fmu(scenario: Scenario, setup, folder: Path, fmi_version: str) -> Path:
    if scenario.fmu_path() is None:
        return build_fmu(bundled_model_dir(), folder, fmi_version,
                         start_values=setup.parameters, windows_binary=True)
    if not setup.info.co_simulation:
        raise ScenarioError(f"{scenario.source}: plant.fmu: {setup.info.name} has no "
                            "Co-Simulation interface; an SSP system needs one")
    return publish(setup.info.path, folder / "plant.fmu")


def _links(scenario: Scenario, ports) -> list[Connection]:
    n, out = scenario.model.n, []
    for sig in SIGNALS_IN:
        port = ports.signals[sig]
        for i, var in enumerate(port.variables):
            s, o = float(port.scale[i]), float(port.offset[i])
            plain = s == 1.0 and o == 0.0
            out.append(Connection((PLANT, var), (CONTROLLER, f"{sig}{i + 1}"),
                                  None if plain else s, None if plain else o))
    command = ports.input_for(scenario.law.command)
    names = [f"tau{i}" if scenario.law.command == "torque" else f"qd{i}_cmd"
             for i in range(1, n + 1)]
    for i, var in enumerate(command.variables):
        s, o = float(command.scale[i]), float(command.offset[i])
        plain = s == 1.0 and o == 0.0
        out.append(Connection((CONTROLLER, names[i]), (PLANT, var),
                              None if plain else 1.0 / s, None if plain else -o / s))
    return out


def _units(infos: list[FmuInfo], components: list[Component]) -> dict[str, Unit]:
    used = {c.unit for comp in components for c in comp.connectors if c.unit}
    used |= {p.unit for comp in components for p in comp.parameters if p.unit}
    out = {}
    for name in sorted(used):
        unit = next((i.units[name] for i in infos if name in i.units), None)
        if unit is not None:
            out[name] = Unit(name, dict(unit.exponents), unit.factor, unit.offset)
    return out


def system_of(scenario: Scenario, setup, controller: FmuInfo, plant: FmuInfo) -> System:
    """The SSP system of the exported pair."""
    links = _links(scenario, setup.ports)
    ctrl = Component(CONTROLLER, f"resources/{CONTROLLER}.fmu", tuple(
        _connector(controller, n) for n, v in controller.variables.items()
        if v.causality in ("input", "output")),
        _parameters(controller, {n: v.start for n, v in controller.variables.items()
                                 if v.causality == "parameter"}),
        f"resources/{CONTROLLER}.ssv")
    plant_ports = list(dict.fromkeys(
        [c.start[1] for c in links if c.start[0] == PLANT]
        + [c.end[1] for c in links if c.end[0] == PLANT]))
    plnt = Component(PLANT, f"resources/{PLANT}.fmu",
                     tuple(_connector(plant, n) for n in plant_ports),
                     _parameters(plant, setup.parameters), f"resources/{PLANT}.ssv")
    return System(scenario.name, (plnt, ctrl), tuple(links),
                  _units([controller, plant], [plnt, ctrl]), scenario.data["description"],
                  scenario.start_time, scenario.start_time + scenario.duration, scenario.step,
                  scenario.name, tuple(scenario.data["error_window"]), scenario.law.name,
                  scenario.model.name)


def export(scenario: Scenario, out: str | Path, fmi_version: str = "2.0",
           reference_inputs: bool = False) -> Exported:
    """Write DIR/controller.fmu, DIR/plant.fmu and DIR/system.ssp for ``scenario``.

    Raises
    ------
    ScenarioError, PortMapError, BuildError
        The scenario's plant cannot be exported, or an FMU cannot be built.
    """
    try:
        # refused before the build (nothing written), claimed after it (robocosim.outdir:
        # a new or empty folder, or one an earlier export wrote; files replaced by a rename)
        outdir.check(out, EXPORT_MARKER, "an export")
        setup = plant_setup.prepare(scenario)
        with tempfile.TemporaryDirectory(prefix="robocosim-export-") as tmp:
            built_c = build_controller(controller_spec(scenario, reference_inputs, setup),
                                       Path(tmp), fmi_version, windows_binary=True)
            built_p = _plant_fmu(scenario, setup, Path(tmp) / PLANT, fmi_version)
            controller = publish(built_c, Path(tmp) / f"{CONTROLLER}.fmu")
            plant = publish(built_p, Path(tmp) / f"{PLANT}.fmu")
            system = system_of(scenario, setup, fmu_access.read_info(controller),
                               fmu_access.read_info(plant))
            ssp = write_ssp(system, {f"resources/{CONTROLLER}.fmu": controller,
                                     f"resources/{PLANT}.fmu": plant}, Path(tmp) / "system.ssp")
            target = outdir.claim(out, EXPORT_MARKER, "an export")
            written = [target.copy(path.name, path) for path in (controller, plant, ssp)]
            target.finish("an export")
    except outdir.OutputError as exc:
        raise ScenarioError(str(exc)) from None
    return Exported(*written)
