"""Port maps: which FMU variables carry the controller's signals, and in what units.

A port map is a TOML file::

    description = "..."
    [signals.tau]                       # controller -> FMU (torque mode)
    variables = ["tau1", "tau2"]
    [signals.q]                         # FMU -> controller
    variables = ["q1", "q2"]
    unit = "rad"                        # optional: the unit the FMU must declare
    scale = 1.0                         # SI value = scale * FMU value + offset
    offset = 0.0                        # (a number for all, or one per variable)
    [start]                             # FMU parameters that set the initial state
    q = ["q1_start", "q2_start"]        # (same scale and offset as the signal)
    qd = ["qd1_start", "qd2_start"]
    [parameters]                        # FMU parameter overrides the plant always needs
    [modes.velocity]                    # overrides for laws of one command kind
    input_mode = 1

Signals: ``tau`` and ``qd_cmd`` (inputs; a law uses the one of its command kind) and
``q``, ``qd``, ``x``, ``xd`` (outputs, all required). The bundled plant's map is
``cosim/plant/portmaps/planar2r.toml``.

:func:`check_against` checks a map against an FMU's description (no binary loaded): every
mapped variable exists with the causality, type and variability of its role, and where the
FMU defines a variable's unit (``<Unit><BaseUnit factor=.../>``) it has the signal's
dimension and its factor is the map's ``scale``, so that degrees mapped with scale 1 are
refused. A datum offset (an encoder zero) is the map's own ``offset``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

from robocosim.errors import PortMapError
from robocosim.tomlio import load_toml

INPUTS = ("tau", "qd_cmd")
OUTPUTS = ("q", "qd", "x", "xd")
SI_UNITS = {"tau": "N.m", "qd_cmd": "rad/s", "q": "rad", "qd": "rad/s", "x": "m", "xd": "m/s"}
BUNDLED = Path(__file__).resolve().parent / "portmaps" / "planar2r.toml"


@dataclass(frozen=True)
class Port:
    """One signal: its FMU variables and the affine map SI = scale * FMU + offset."""

    variables: tuple[str, ...]
    scale: np.ndarray
    offset: np.ndarray
    unit: str | None = None

    def to_si(self, raw):
        return self.scale * np.asarray(raw) + self.offset

    def from_si(self, si):
        return (np.asarray(si) - self.offset) / self.scale


@dataclass(frozen=True)
class PortMap:
    """Signals by name (:data:`INPUTS`, :data:`OUTPUTS`), start parameters, fixed overrides."""

    source: str
    signals: Mapping[str, Port]
    start: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    parameters: Mapping[str, object] = field(default_factory=dict)
    modes: Mapping[str, Mapping[str, object]] = field(default_factory=dict)
    description: str = ""

    def parameters_for(self, command: str) -> dict[str, object]:
        """The fixed overrides plus those of ``command``'s mode ("torque"/"velocity")."""
        return {**self.parameters, **self.modes.get(command, {})}

    def input_for(self, command: str) -> Port:
        """The input port of a law's command kind ("torque" or "velocity")."""
        name = "tau" if command == "torque" else "qd_cmd"
        if name not in self.signals:
            raise PortMapError(f"{self.source}: the law commands {command} but the port map "
                               f"has no [signals.{name}]")
        return self.signals[name]

    def output_variables(self) -> list[str]:
        return [v for name in OUTPUTS for v in self.signals[name].variables]

    def output_scaling(self) -> tuple[np.ndarray, np.ndarray]:
        """(scale, offset) for the concatenated outputs [q, qd, x, xd]."""
        ports = [self.signals[name] for name in OUTPUTS]
        return (np.concatenate([p.scale for p in ports]),
                np.concatenate([p.offset for p in ports]))

    def start_parameters(self, q0, qd0) -> dict[str, float]:
        """FMU parameter values that put the plant at (q0, qd0), SI in."""
        out = {}
        for name, value in (("q", q0), ("qd", qd0)):
            names = self.start.get(name)
            if names:
                raw = self.signals[name].from_si(np.asarray(value, float))
                out.update({n: float(v) for n, v in zip(names, raw)})
        return out


def _vector(where: str, key: str, value, n: int) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.size == 1:
        arr = np.full(n, float(arr[0]))
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise PortMapError(f"{where}.{key}: expected a finite number or {n} numbers, got {value!r}")
    return arr


def _port(source: str, name: str, spec) -> Port:
    where = f"{source}: signals.{name}"
    if not isinstance(spec, Mapping):
        raise PortMapError(f"{where}: expected a table with 'variables', got {spec!r}")
    unknown = set(spec) - {"variables", "scale", "offset", "unit"}
    if unknown:
        raise PortMapError(f"{where}: unknown key {sorted(unknown)}; expected variables, "
                           f"scale, offset, unit")
    names = spec.get("variables")
    if not (isinstance(names, list) and names and all(isinstance(v, str) for v in names)):
        raise PortMapError(f"{where}.variables: expected a list of variable names, got {names!r}")
    scale = _vector(where, "scale", spec.get("scale", 1.0), len(names))
    if np.any(scale == 0):
        raise PortMapError(f"{where}.scale: expected nonzero factors, got {scale.tolist()}")
    unit = spec.get("unit")
    if unit is not None and not isinstance(unit, str):
        raise PortMapError(f"{where}.unit: expected a unit string, got {unit!r}")
    return Port(tuple(names), scale, _vector(where, "offset", spec.get("offset", 0.0),
                                               len(names)), unit)


def parse(data: Mapping, source: str) -> PortMap:
    """A :class:`PortMap` from a parsed TOML table; PortMapError names file and key."""
    unknown = set(data) - {"description", "signals", "start", "parameters", "modes"}
    if unknown:
        raise PortMapError(f"{source}: unknown key {sorted(unknown)}; expected description, "
                           f"signals, start, parameters, modes")
    modes = data.get("modes", {})
    if not (isinstance(modes, Mapping) and set(modes) <= {"torque", "velocity"}
            and all(isinstance(v, Mapping) for v in modes.values())):
        raise PortMapError(f"{source}: modes: expected [modes.torque] and/or [modes.velocity] "
                           f"tables of parameter overrides, got {modes!r}")
    raw = data.get("signals")
    if not isinstance(raw, Mapping):
        raise PortMapError(f"{source}: missing [signals] table")
    bad = set(raw) - set(INPUTS) - set(OUTPUTS)
    if bad:
        raise PortMapError(f"{source}: unknown signal {sorted(bad)}; expected some of "
                           f"{list(INPUTS + OUTPUTS)}")
    missing = [name for name in OUTPUTS if name not in raw]
    if missing:
        raise PortMapError(f"{source}: missing output signal(s) {missing}; q, qd, x, xd are "
                           f"all required")
    signals = {name: _port(source, name, spec) for name, spec in raw.items()}
    sizes = {name: len(p.variables) for name, p in signals.items()}
    if len(set(sizes.values())) != 1:
        raise PortMapError(f"{source}: signals have different sizes {sizes}; every signal has "
                           f"one variable per joint (= per task coordinate)")
    start = data.get("start", {})
    for key, names in start.items():
        if key not in ("q", "qd") or not (isinstance(names, list) and
                                          len(names) == sizes["q"]):
            raise PortMapError(f"{source}: start.{key}: expected q or qd with {sizes['q']} "
                               f"parameter names, got {names!r}")
    return PortMap(source, signals, {k: tuple(v) for k, v in start.items()},
                   dict(data.get("parameters", {})), {k: dict(v) for k, v in modes.items()},
                   str(data.get("description", "")))


def load(path: str | Path | None = None) -> PortMap:
    """Load a port map file (the bundled plant's when ``path`` is None)."""
    path = Path(path) if path is not None else BUNDLED
    return parse(load_toml(path, PortMapError), str(path))


#: Each signal's SI unit as exponents of the SI base units (FMI BaseUnit), radians aside.
SI_DIMENSIONS = {"tau": {"kg": 1, "m": 2, "s": -2}, "qd_cmd": {"s": -1}, "q": {},
                 "qd": {"s": -1}, "x": {"m": 1}, "xd": {"m": 1, "s": -1}}
#: Allowed (causalities, variabilities) of what a port map names.
ROLES = {"input": (("input",), ("continuous", "discrete")),
         "output": (("output", "local"), ("continuous", "discrete")),
         "start": (("parameter",), ("fixed", "tunable"))}
HINT = ("write a port map for this FMU (the bundled plant's, cosim/plant/portmaps/planar2r.toml, is "
        "the documented example) and pass it with --ports or plant.ports")


def groups(portmap: PortMap) -> list[tuple[str, str, tuple[str, ...]]]:
    """(where, role, variables) of everything the map names: signals, then start values."""
    out = [(f"signals.{name}", "input", portmap.signals[name].variables)
           for name in INPUTS if name in portmap.signals]
    out += [(f"signals.{name}", "output", portmap.signals[name].variables) for name in OUTPUTS]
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
        elif var.causality not in causalities:
            problems.append(f"{portmap.source}: {where} maps {name!r}, which has causality "
                            f"{var.causality!r} in {info.name}; expected "
                            f"{' or '.join(causalities)}")
        elif var.type not in ("Real", "Float64"):
            problems.append(f"{portmap.source}: {where} maps {name!r} of type {var.type}; "
                            f"expected Real (FMI 2.0) or Float64 (FMI 3.0)")
        elif var.variability not in variabilities:
            problems.append(f"{portmap.source}: {where} maps {name!r}, which has variability "
                            f"{var.variability!r} in {info.name}; expected "
                            f"{' or '.join(variabilities)}")
    return problems


def unit_problems(portmap: PortMap, info, signal: str) -> list[str]:
    """Where the units the FMU declares disagree with the map's ``unit`` and ``scale``.

    The FMU's unit definition (SI = factor * value + offset) must have the dimension of the
    signal and ``factor`` equal to the map's scale; a datum offset is the map's business.
    """
    port, problems = portmap.signals[signal], []
    for i, name in enumerate(port.variables):
        var = info.variables.get(name)
        if var is None:
            continue
        where = f"{portmap.source}: signals.{signal}"
        if port.unit is not None and (var.unit or "") != port.unit:
            problems.append(f"{where} expects {name!r} in {port.unit!r}, but {info.name} "
                            f"declares {var.unit!r}")
        unit = info.units.get(var.unit) if var.unit else None
        if unit is None:
            continue
        dims = {k: v for k, v in unit.exponents.items() if k != "rad"}
        if dims != SI_DIMENSIONS[signal]:
            problems.append(f"{where}: {name!r} is in {unit.name!r}, which {info.name} defines "
                            f"as {unit.exponents or 'dimensionless'}; {signal} needs "
                            f"{SI_UNITS[signal]}")
        elif not np.isclose(port.scale[i], unit.factor, rtol=1e-9, atol=0.0):
            problems.append(f"{where}.scale: {float(port.scale[i])!r} for {name!r}, but "
                            f"{info.name} defines {unit.name!r} as {unit.factor!r} {SI_UNITS[signal]}; "
                            f"expected scale = {unit.factor!r}")
    return problems


def check_against(portmap: PortMap, info, command: str) -> None:
    """Check that ``info`` (an FmuInfo) has every mapped variable, in the right role and unit.

    Inputs must be causality ``input``, outputs ``output`` (or ``local``), start values
    ``parameter``; all Real/Float64; units as :func:`unit_problems` checks them.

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
    for name in portmap.signals:
        problems = unit_problems(portmap, info, name)
        if problems:
            raise PortMapError(problems[0])
    portmap.input_for(command)
