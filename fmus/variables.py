"""A model's variable table (``variables.toml``) and the C header generated from it.

The table is the single source of a model's interface: :mod:`fmus.description` writes
modelDescription.xml from it, :func:`c_header` the ``modelDescription.h`` that the model's
``config.h`` includes (ValueReference enum, variable and state tables for the shared glue),
and :mod:`fmus.twin` reads its parameter defaults and checks. The model identifier and the
capability flags come from ``config.h`` (``#define MODEL_IDENTIFIER Planar2R``,
``#define CO_SIMULATION``, ``#define MODEL_EXCHANGE``), as in modelica/Reference-FMUs.
"""

from __future__ import annotations

import dataclasses
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from robocosim import names as textnames
from robocosim.errors import BuildError

__all__ = ["Variable", "ModelTable", "load_model", "c_header", "with_start_values"]

CAUSALITIES = ("input", "output", "parameter", "local")
TYPES = ("Float64", "Int32")
CAPABILITIES = ("CO_SIMULATION", "MODEL_EXCHANGE")
_KEYS = {"name", "causality", "description", "unit", "start", "type", "variability", "min",
         "max", "positive", "derivative_of", "c_field", "depends_on"}
#: A C member designator: ``x``, ``gains.K[3]``, ``circle.center[0]``.
_DESIGNATOR = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*|\[\d+\])*")


@dataclass(frozen=True)
class Variable:
    """One row of the table; ``value_reference`` is its 1-based position."""

    name: str
    value_reference: int
    causality: str
    type: str = "Float64"
    variability: str = "continuous"
    description: str = ""
    unit: str | None = None
    start: float | int | None = None
    min: float | None = None
    max: float | None = None
    positive: bool = False
    derivative_of: str | None = None
    c_field: str | None = None
    depends_on: tuple[str, ...] | None = None

    @property
    def field(self) -> str:
        """The C identifier made from the name (``der(qd1)`` -> ``der_qd1``), in the ASCII
        alphabet of :func:`robocosim.names.identifier`: the enum entry ``vr_<field>`` and,
        unless ``c_field`` says otherwise, the ModelData field."""
        ident = re.sub(r"_+", "_", textnames.identifier(self.name)).strip("_")
        return ident if ident and not ident[0].isdigit() else f"v_{ident}"

    @property
    def designator(self) -> str:
        """Where the value lives in ModelData: ``c_field`` (e.g. ``gains.K[3]``) or
        :attr:`field`."""
        return self.c_field or self.field

    def check(self, value) -> None:
        """Raise ``ValueError`` unless ``value`` may be set, with the glue's own rules.

        The FMU's ``fmi2SetReal``/``fmi3SetFloat64`` (``fmus/common/instance.c``) applies the
        same checks: finite, > 0 where ``positive``, within [min, max], integral for Int32.
        """
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise ValueError(f"{self.name} = {value!r}: expected a number")
        if not math.isfinite(value):
            raise ValueError(f"{self.name} = {value}: expected a finite value")
        if self.type == "Int32" and value != int(value):
            raise ValueError(f"{self.name} = {value}: expected an integer")
        if self.positive and not value > 0:
            raise ValueError(f"{self.name} = {value:g}: expected a value > 0")
        if self.min is not None and value < self.min:
            raise ValueError(f"{self.name} = {value:g}: expected a value >= {self.min:g}")
        if self.max is not None and value > self.max:
            raise ValueError(f"{self.name} = {value:g}: expected a value <= {self.max:g}")


@dataclass(frozen=True)
class ModelTable:
    """A model: identifier and capabilities (config.h) and its variable table."""

    identifier: str
    capabilities: frozenset[str]
    description: str
    experiment: dict
    units: dict[str, dict[str, int]]
    variables: tuple[Variable, ...]

    def variable(self, name: str) -> Variable:
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(f"model {self.identifier} has no variable {name!r}")

    def with_causality(self, causality: str) -> tuple[Variable, ...]:
        return tuple(v for v in self.variables if v.causality == causality)

    @property
    def states(self) -> tuple[tuple[Variable, Variable], ...]:
        """(state, derivative) pairs, in the order of the derivatives in the table."""
        return tuple((self.variable(v.derivative_of), v) for v in self.variables
                     if v.derivative_of is not None)

    @property
    def defaults(self) -> dict[str, float | int]:
        """Start values of the parameters, by name."""
        return {v.name: v.start for v in self.with_causality("parameter")}


def _fail(path: Path, where: str, message: str):
    raise BuildError(f"{path}: {where}: {message}")


def _read_config(path: Path) -> tuple[str, frozenset[str]]:
    try:
        text = path.read_text()
    except OSError as exc:
        raise BuildError(f"cannot read {path}: {exc.strerror}") from None
    defines = dict(re.findall(r"^\s*#\s*define\s+(\w+)[ \t]*(\S*)", text, flags=re.M))
    identifier = defines.get("MODEL_IDENTIFIER", "")
    if not re.fullmatch(r"[A-Za-z_]\w*", identifier):
        _fail(path, "MODEL_IDENTIFIER", "expected `#define MODEL_IDENTIFIER <C identifier>`")
    capabilities = frozenset(c for c in CAPABILITIES if c in defines)
    if not capabilities:
        _fail(path, "capabilities", f"expected at least one of {', '.join(CAPABILITIES)}")
    return identifier, capabilities


def _variable(path: Path, index: int, row: dict) -> Variable:
    where = f"variable {index} ({row.get('name', '?')})"
    unknown = set(row) - _KEYS
    if unknown:
        _fail(path, where, f"unknown keys {sorted(unknown)}; expected some of {sorted(_KEYS)}")
    if not isinstance(row.get("name"), str) or not row["name"]:
        _fail(path, where, "expected a non-empty string `name`")
    if row.get("causality") not in CAUSALITIES:
        _fail(path, where, f"causality {row.get('causality')!r}: expected one of {CAUSALITIES}")
    vtype = row.get("type", "Float64")
    if vtype not in TYPES:
        _fail(path, where, f"type {vtype!r}: expected one of {TYPES}")
    default = ("fixed" if row["causality"] == "parameter"
               else "continuous" if vtype == "Float64" else "discrete")
    has_start = row["causality"] in ("input", "parameter")
    if has_start != ("start" in row):
        _fail(path, where, "inputs and parameters need a `start`, other variables have none")
    if "c_field" in row and not (isinstance(row["c_field"], str)
                                 and _DESIGNATOR.fullmatch(row["c_field"])):
        _fail(path, where, f"c_field {row['c_field']!r}: expected a C member designator, "
                           "e.g. \"gains.K[3]\"")
    depends_on = row.get("depends_on")
    if depends_on is not None:
        if row["causality"] != "output":
            _fail(path, where, "depends_on is for outputs only")
        if not isinstance(depends_on, list) or not all(isinstance(d, str) for d in depends_on):
            _fail(path, where, f"depends_on: expected a list of variable names, "
                               f"got {depends_on!r}")
        depends_on = tuple(depends_on)
    rest = {k: v for k, v in row.items() if k not in ("type", "variability", "depends_on")}
    return Variable(value_reference=index, type=vtype, variability=row.get("variability", default),
                    depends_on=depends_on, **rest)


def load_model(model_dir: Path | str) -> ModelTable:
    """Read ``config.h`` and ``variables.toml`` of ``model_dir``.

    Raises
    ------
    robocosim.errors.BuildError
        A file is missing or malformed; the message names the file, the entry and what was
        expected.
    """
    model_dir = Path(model_dir)
    identifier, capabilities = _read_config(model_dir / "config.h")
    path = model_dir / "variables.toml"
    try:
        table = tomllib.loads(path.read_text())
    except OSError as exc:
        raise BuildError(f"cannot read {path}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise BuildError(f"{path}: {exc}") from None
    rows = table.get("variable", [])
    variables = tuple(_variable(path, i, row) for i, row in enumerate(rows, start=1))
    model = ModelTable(identifier, capabilities, table.get("model", {}).get("description", ""),
                       {k: v for k, v in table.get("model", {}).items() if k != "description"},
                       table.get("units", {}), variables)
    _check_table(path, model)
    return model


def with_start_values(model: ModelTable, values: Mapping[str, float | int]) -> ModelTable:
    """``model`` with other start values for some of its inputs and parameters.

    Raises
    ------
    robocosim.errors.BuildError
        A name is not an input or parameter of the table, or a value is one the FMU would
        refuse (:meth:`Variable.check`).
    """
    if not values:
        return model
    by_name = {v.name: v for v in model.variables}
    for name, value in values.items():
        var = by_name.get(name)
        if var is None or var.causality not in ("input", "parameter"):
            raise BuildError(f"start value for {name!r}: {model.identifier} has no input or "
                             f"parameter of that name")
        try:
            var.check(value)
        except ValueError as exc:
            raise BuildError(f"start value for {model.identifier}: {exc}") from None
    return dataclasses.replace(model, variables=tuple(
        dataclasses.replace(v, start=values[v.name]) if v.name in values else v
        for v in model.variables))


def _check_table(path: Path, model: ModelTable) -> None:
    if not model.variables:
        _fail(path, "variable", "expected at least one [[variable]]")
    names = [v.name for v in model.variables]
    fields = [v.field for v in model.variables]
    for i, v in enumerate(model.variables):
        where = f"variable {v.value_reference} ({v.name})"
        if names.index(v.name) != i or fields.index(v.field) != i:
            _fail(path, where, "name (or its C field name) is not unique")
        if v.unit is not None and v.unit not in model.units:
            _fail(path, where, f"unit {v.unit!r} is not declared in [units]")
        if v.derivative_of is not None:
            if v.derivative_of not in names or v.type != "Float64":
                _fail(path, where, "derivative_of must name a Float64 variable of the table")
            if model.variable(v.derivative_of).type != "Float64":
                _fail(path, where, f"state {v.derivative_of} must be Float64")
    if "MODEL_EXCHANGE" in model.capabilities and not model.states:
        _fail(path, "variable", "a Model Exchange FMU needs at least one derivative_of")
    _check_dependencies(path, model)


def _check_dependencies(path: Path, model: ModelTable) -> None:
    """An output's ``depends_on`` may name only knowns: inputs and continuous states."""
    states = {s.name for s, _ in model.states}
    knowns = {v.name for v in model.with_causality("input")} | states
    designators = [v.designator for v in model.variables]
    for v in model.variables:
        where = f"variable {v.value_reference} ({v.name})"
        if designators.index(v.designator) != v.value_reference - 1:
            _fail(path, where, f"c_field {v.designator!r} is not unique")
        for name in v.depends_on or ():
            if name not in knowns:
                _fail(path, where, f"depends_on {name!r}: expected an input or a continuous "
                                   f"state of the table, one of {sorted(knowns)}")


def _c_number(value: float | None, default: str) -> str:
    return default if value is None else repr(float(value))


def c_header(model: ModelTable, token: str) -> str:
    """The generated ``modelDescription.h``: token, ValueReference enum, variable and states."""
    causality = {"input": "Input", "output": "Output", "parameter": "Parameter",
                 "local": "Local"}
    enum = [f"    vr_{v.field} = {v.value_reference}," for v in model.variables]
    rows = [f"    X(vr_{v.field}, {v.designator}, {textnames.c_string(v.name)}, Type{v.type}, "
            f"{causality[v.causality]}, {_c_number(v.start, '0.0')}, "
            f"{_c_number(v.min, '-INFINITY')}, {_c_number(v.max, 'INFINITY')}, "
            f"{'true' if v.start is not None else 'false'}, "
            f"{'true' if v.positive else 'false'})" for v in model.variables]
    states = [f"    X({s.designator}, {d.designator})" for s, d in model.states]
    return "\n".join([
        "/* Generated by fmus/build.py from a model's variables.toml: do not edit. */",
        "#ifndef MODEL_DESCRIPTION_H", "#define MODEL_DESCRIPTION_H", "",
        "#include <math.h>", "#include <stdbool.h>", "",
        f'#define INSTANTIATION_TOKEN "{token}"', "",
        "typedef enum {", *enum, "} ValueReference;", "",
        f"#define N_VARIABLES {len(model.variables)}",
        f"#define N_STATES {len(model.states)}", "",
        "/* X(vr, field, name, type, causality, start, min, max, hasStart, positive) */",
        "#define MODEL_VARIABLES(X) \\", " \\\n".join(rows), "",
        "/* X(state field, derivative field), in the order of the state vector */",
        "#define MODEL_STATES(X) \\", " \\\n".join(states) if states else "    /* none */",
        "", "#endif", "",
    ])
