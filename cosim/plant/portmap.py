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

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

from robocosim.errors import PortMapError
from robocosim.keys import Key, Kind, Table, Text, read_all, unknown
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


@dataclass(frozen=True)
class PerVariable(Kind):
    """A number for every variable of the signal, or one number per variable."""

    nonzero: bool = False

    def describe(self, ctx=None) -> str:
        what = "nonzero number" if self.nonzero else "number"
        return f"a {what}, or a list of one per variable"

    def parse(self, value, ctx):
        items = value if isinstance(value, list) else [value]
        n = ctx["variables"]
        if (len(items) not in (1, n) or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                and (v != 0 or not self.nonzero) for v in items)):
            raise ValueError(f"expected a finite {'nonzero ' if self.nonzero else ''}number "
                             f"or {n} of them, got {value!r}")
        return np.full(n, float(items[0])) if len(items) == 1 else np.asarray(items, float)


@dataclass(frozen=True)
class Names(Kind):
    """A non-empty list of FMU variable names; ``length`` a context name or None."""

    length: str | None = None

    def describe(self, ctx=None) -> str:
        size = (ctx or {}).get(self.length, self.length) if self.length else "one or more"
        return f"a list of {size} FMU variable names"

    def parse(self, value, ctx):
        n = ctx.get(self.length) if self.length else None
        if (not isinstance(value, list) or not value
                or not all(isinstance(v, str) and v for v in value)
                or (n is not None and len(value) != n)):
            raise self.expected(value, ctx)
        return tuple(value)


#: Top-level keys of a port map file.
TOP = (
    Key("description", Text(), "one line for the reports", default=""),
    Key("signals", Table("signal tables"), "[signals.NAME] for each signal below: which FMU "
        "variables carry it, and in what units"),
    Key("start", Table("start keys"), "FMU parameters that set the initial state",
        default={}),
    Key("parameters", Table("FMU parameter values"), "FMU parameter overrides the plant "
        "always needs", default={}),
    Key("modes", Table("[modes.torque], [modes.velocity]"), "FMU parameter overrides for the "
        "laws of one command kind (e.g. a drive's mode switch)", default={}),
)
#: Keys of one [signals.NAME] table.
SIGNAL = (
    Key("variables", Names(), "the FMU variables, one per joint (= per task coordinate), "
        "in order"),
    Key("unit", Text(), "the unit the FMU must declare for them (checked)", default=None,
        default_text="not checked"),
    Key("scale", PerVariable(nonzero=True), "SI value = scale * FMU value + offset; must equal "
        "the factor of the unit the FMU declares", default=1.0),
    Key("offset", PerVariable(), "datum offset in SI (an encoder zero)", "SI unit of the "
        "signal", default=0.0),
)
#: Keys of [start] (parameters that put the plant at initial.q and initial.qd; same scale
#: and offset as the signal).
START = (
    Key("q", Names("n"), "parameters of the initial joint angles", default=None,
        default_text="none (the FMU's own start values)"),
    Key("qd", Names("n"), "parameters of the initial joint velocities", default=None,
        default_text="none (the FMU's own start values)"),
)
#: The signals: name -> (direction, SI unit, meaning).
SIGNALS = {
    "tau": ("input", "N.m", "joint torques (torque laws)"),
    "qd_cmd": ("input", "rad/s", "joint-velocity commands (velocity laws)"),
    "q": ("output", "rad", "joint angles (encoders); required"),
    "qd": ("output", "rad/s", "joint velocities; required"),
    "x": ("output", "m", "task-space position (the sensor); required"),
    "xd": ("output", "m/s", "task-space velocity; required"),
}


def _failer(source: str):
    def fail(key: str, message: str):
        raise PortMapError(f"{source}: {key}: {message}")
    return fail


def _port(name: str, spec, fail) -> Port:
    where = f"signals.{name}."
    if not isinstance(spec, Mapping):
        fail(f"signals.{name}", f"expected a table with 'variables', got {spec!r}")
    unknown(spec, SIGNAL, fail, where)
    names = SIGNAL[0].read(spec, fail, where)
    ctx = {"variables": len(names)}
    scale, unit, offset = (k.read(spec, fail, where, ctx) for k in (SIGNAL[2], SIGNAL[1],
                                                                    SIGNAL[3]))
    n = len(names)
    return Port(names, np.broadcast_to(np.asarray(scale, float), (n,)).copy(),
                np.broadcast_to(np.asarray(offset, float), (n,)).copy(), unit)


def parse(data: Mapping, source: str) -> PortMap:
    """A :class:`PortMap` from a parsed TOML table; PortMapError names file and key."""
    fail = _failer(source)
    top = read_all(data, TOP, fail)
    modes = top["modes"]
    unknown(modes, (), fail, "modes.", extra=("torque", "velocity"))
    for mode, overrides in modes.items():
        if not isinstance(overrides, Mapping):
            fail(f"modes.{mode}", f"expected a table of parameter overrides, got {overrides!r}")
    raw = top["signals"]
    unknown(raw, (), fail, "signals.", extra=SIGNALS)
    missing = [name for name in OUTPUTS if name not in raw]
    if missing:
        fail("signals", f"missing output signal(s) {missing}; q, qd, x, xd are all required")
    signals = {name: _port(name, spec, fail) for name, spec in raw.items()}
    sizes = {name: len(p.variables) for name, p in signals.items()}
    if len(set(sizes.values())) != 1:
        fail("signals", f"signals have different sizes {sizes}; every signal has one "
                        f"variable per joint (= per task coordinate)")
    start = read_all(top["start"], START, fail, "start.", {"n": sizes["q"]})
    return PortMap(source, signals, {k: v for k, v in start.items() if v is not None},
                   dict(top["parameters"]), {k: dict(v) for k, v in modes.items()},
                   top["description"])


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
