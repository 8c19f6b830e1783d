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
    [parameter_units."payload.length"]  # how a scenario's SI value of a parameter declared
    unit = "mm"                         # in other units is converted (scale checked
    scale = 0.001                       # against the FMU's factor)

Signals: ``tau`` and ``qd_cmd`` (inputs; a law uses the one of its command kind, one
variable per joint), ``q``, ``qd`` (outputs, one per joint), ``x``, ``xd`` (outputs, one per
position component of the task), and, for a task with an orientation, ``orientation`` (the
tip's unit quaternion w, x, y, z in the base frame) and ``omega`` (its angular velocity in
the base frame, rad/s). The bundled plant's map is ``cosim/plant/portmaps/planar2r.toml``.

:func:`cosim.plant.fit.check_against` checks a map against an FMU's description (no
binary loaded). A map names each variable once (the same input may serve both command
kinds, only one of which a run uses).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

from robocosim.errors import PortMapError
from robocosim.keys import Key, Kind, Number, Table, Text, read_all, unknown
from robocosim.tomlio import load_toml

INPUTS = ("tau", "qd_cmd")
OUTPUTS = ("q", "qd", "x", "xd")
#: Outputs of a task with an orientation, both or neither.
ORIENTATION_OUTPUTS = ("orientation", "omega")
#: The order of the outputs the controller reads: y = [q, qd, x (+ quaternion), xd (+ omega)].
Y_ORDER = ("q", "qd", "x", "orientation", "xd", "omega")
SI_UNITS = {"tau": "N.m", "qd_cmd": "rad/s", "q": "rad", "qd": "rad/s", "x": "m", "xd": "m/s",
            "orientation": "1", "omega": "rad/s"}
JOINT_KINDS = ("revolute", "prismatic")
#: The SI units of the joint signals of a prismatic joint (a revolute one's: SI_UNITS).
PRISMATIC_UNITS = {"tau": "N", "qd_cmd": "m/s", "q": "m", "qd": "m/s"}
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
class ParameterUnit:
    """How a scenario's SI value of one FMU parameter is converted: SI = scale * FMU + offset."""

    unit: str | None = None
    scale: float = 1.0
    offset: float = 0.0

    def from_si(self, value: float) -> float:
        return (float(value) - self.offset) / self.scale


@dataclass(frozen=True)
class PortMap:
    """Signals by name (:data:`INPUTS`, :data:`OUTPUTS`), start parameters, fixed overrides."""

    source: str
    signals: Mapping[str, Port]
    start: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    parameters: Mapping[str, object] = field(default_factory=dict)
    modes: Mapping[str, Mapping[str, object]] = field(default_factory=dict)
    description: str = ""
    parameter_units: Mapping[str, ParameterUnit] = field(default_factory=dict)
    joints: tuple[str, ...] | None = None          # None: every joint revolute

    def joint_kind(self, i: int) -> str:
        return self.joints[i] if self.joints else "revolute"

    def si_unit(self, signal: str, i: int) -> str:
        """The SI unit of variable ``i`` of ``signal`` (joint signals: by the joint's kind)."""
        if signal in PRISMATIC_UNITS and self.joint_kind(i) == "prismatic":
            return PRISMATIC_UNITS[signal]
        return SI_UNITS[signal]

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

    @property
    def orientation(self) -> bool:
        return "orientation" in self.signals

    @property
    def n(self) -> int:
        return len(self.signals["q"].variables)

    @property
    def m_pos(self) -> int:
        return len(self.signals["x"].variables)

    def output_variables(self) -> list[str]:
        """The outputs in the order of y (:data:`Y_ORDER`)."""
        return [v for name in Y_ORDER if name in self.signals
                for v in self.signals[name].variables]

    def output_scaling(self) -> tuple[np.ndarray, np.ndarray]:
        """(scale, offset) for the concatenated outputs in the order of y."""
        ports = [self.signals[name] for name in Y_ORDER if name in self.signals]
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


@dataclass(frozen=True)
class Kinds(Kind):
    """A list of joint kinds, "revolute" or "prismatic"."""

    def describe(self, ctx=None) -> str:
        return 'a list of "revolute" or "prismatic", one per joint'

    def parse(self, value, ctx):
        if (not isinstance(value, list) or not value
                or not all(v in JOINT_KINDS for v in value)):
            raise self.expected(value)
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
    Key("joints", Kinds(), "the kind of each joint, in order: its torque, angle and velocity "
        "signals are in N.m, rad, rad/s for a revolute joint and N, m, m/s for a prismatic one",
        default=None, default_text="all revolute"),
    Key("parameter_units", Table("[parameter_units.NAME] tables"), "how a scenario's SI "
        "value of an FMU parameter declared in other units is converted (plant.parameters are "
        "SI; [parameters] and [modes] are in the FMU's units)", default={}),
)
#: Keys of one [parameter_units.NAME] table.
PARAMETER_UNIT = (
    Key("unit", Text(), "the unit the FMU must declare for the parameter (checked)",
        default=None, default_text="not checked"),
    Key("scale", Number(), "SI value = scale * FMU value + offset; must equal the factor of "
        "the unit the FMU declares", default=1.0),
    Key("offset", Number(), "must equal the offset of the unit the FMU declares", "SI unit",
        default=0.0),
)
#: Keys of one [signals.NAME] table.
SIGNAL = (
    Key("variables", Names(), "the FMU variables in order: one per joint (tau, qd_cmd, q, "
        "qd), per position component of the task (x, xd), 4 (orientation) or 3 (omega)"),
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
    "x": ("output", "m", "the task's position components (the sensor); required"),
    "xd": ("output", "m/s", "their rates; required"),
    "orientation": ("output", "1", "the tip's orientation, a unit quaternion (w, x, y, z) in "
                    "the base frame: 4 variables; required for a task with rx, ry, rz"),
    "omega": ("output", "rad/s", "the tip's angular velocity in the base frame: 3 variables; "
              "with orientation"),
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
    _check_sizes(sizes, fail)
    start = read_all(top["start"], START, fail, "start.", {"n": sizes["q"]})
    if top["joints"] is not None and len(top["joints"]) != sizes["q"]:
        fail("joints", f"expected {sizes['q']} joint kinds (one per variable of the signals), "
                       f"got {len(top['joints'])}")
    _named_once(signals, {k: v for k, v in start.items() if v is not None}, fail)
    return PortMap(source, signals, {k: v for k, v in start.items() if v is not None},
                   dict(top["parameters"]), {k: dict(v) for k, v in modes.items()},
                   top["description"], _parameter_units(top["parameter_units"], fail),
                   top["joints"])


def _check_sizes(sizes: Mapping[str, int], fail) -> None:
    joint = {k: v for k, v in sizes.items() if k in ("tau", "qd_cmd", "q", "qd")}
    if len(set(joint.values())) != 1:
        fail("signals", f"the joint signals have different sizes {joint}; expected one "
                        "variable per joint in each")
    if sizes["x"] != sizes["xd"] or not 1 <= sizes["x"] <= 3:
        fail("signals", f"x has {sizes['x']} variables and xd {sizes['xd']}; expected the "
                        "same number, 1 to 3 (the task's position components)")
    present = [k for k in ORIENTATION_OUTPUTS if k in sizes]
    if present and len(present) != 2:
        fail("signals", f"{present[0]} without {ORIENTATION_OUTPUTS[present[0] == 'orientation']}"
                        "; expected both orientation (4 variables) and omega (3) or neither")
    for name, size in (("orientation", 4), ("omega", 3)):
        if name in sizes and sizes[name] != size:
            fail(f"signals.{name}", f"{sizes[name]} variables; expected {size}")
    m = sizes["x"] + (3 if present else 0)
    if m > sizes["q"]:
        fail("signals", f"{m} task components for {sizes['q']} joints; expected at most "
                        f"{sizes['q']}")


def _named_once(signals: Mapping[str, Port], start: Mapping[str, tuple], fail) -> None:
    """Refuse a variable named twice: in one signal, in two outputs, in two [start] keys.
    (tau and qd_cmd may share variables: a run uses one of them.)"""
    groups = [(f"signals.{n}", signals[n].variables) for n in Y_ORDER if n in signals]
    groups += [(f"signals.{n}", signals[n].variables) for n in INPUTS if n in signals]
    groups += [(f"start.{k}", names) for k, names in start.items()]
    for where, names in groups:
        twice = sorted({v for v in names if names.count(v) > 1})
        if twice:
            fail(where, f"maps {twice[0]!r} twice; a variable carries one signal of one joint")
    for family in (Y_ORDER, tuple(start)):
        seen: dict[str, str] = {}
        for where, names in groups:
            if where.split(".", 1)[1] not in family:
                continue
            for v in names:
                if v in seen:
                    fail(where, f"{seen[v]} and {where} both map {v!r}; a variable carries "
                                f"one signal")
                seen[v] = where


def _parameter_units(table: Mapping, fail) -> dict[str, ParameterUnit]:
    out = {}
    for name, spec in table.items():
        where = f"parameter_units.{name}"
        if not isinstance(spec, Mapping):
            fail(where, f"expected a table with scale (and unit, offset), got {spec!r}")
        values = read_all(spec, PARAMETER_UNIT, fail, where + ".")
        if values["scale"] == 0:
            fail(where + ".scale", "expected a nonzero number, got 0")
        out[name] = ParameterUnit(**values)
    return out


def load(path: str | Path | None = None) -> PortMap:
    """Load a port map file (the bundled plant's when ``path`` is None)."""
    path = Path(path) if path is not None else BUNDLED
    return parse(load_toml(path, PortMapError), str(path))
