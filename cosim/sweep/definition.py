"""Sweeps: many runs of one or more base scenarios, each with some keys varied.

A sweep file (TOML; the bundled ones are in ``cosim/sweep/bundled/``)::

    name = "gains"                        [the file name]
    description = "..."                   [""]
    base = "controller1"                  a bundled scenario name, or a .toml path relative
                                          to the sweep file; or several, each getting every
    bases = ["controller1", "transpose_jacobian"]       variation below (not both keys)
    record = "summary"                    ["folders"]: a run folder per member and its row;
                                          "summary": the row alone (cosim.sweep.summary)

    [set]                                 overrides of every member (dotted scenario keys)
    duration = 4.0
    error_window = [2.0, 4.0]

    [grid]                                every combination of these values (Cartesian
    "law.Gamma_d" = [20, 50, 100]         product in file order); each value is a TOML value
    "plant.parameters.tool_mass" = [1.0, 1.5]          of the key, e.g. [0.3, 1.0] for a vector

    [random]                              seeded random variations (cosim.sweep.draws)
    seed = 1                              integer >= 0
    samples = 20                          number of draws
    "initial.q" = {plus_minus = 0.03}     uniform around the base's own value
    "law.K" = {uniform = [20.0, 40.0]}    also log_uniform, normal, around, choice

Members: for each base (in order), each grid point, each random sample. Every grid point and
every base runs with the same draws (common random numbers), so a difference across the grid
is not sampling noise. A sweep has bases x grid points x samples members (1 grid point without
``[grid]``, 1 sample without ``[random]``).

A member's id is ``NNNN-hhhhhhhh``: its index and the first 8 hex digits of the SHA-256 of its
base and overrides, so that a rerun of the same sweep finds its finished runs.

Keys that may be set or varied: any key of the resolved base scenario (``duration``, ``step``,
``error_window``, ``initial.q``, ``limits.*``, ...), every ``plant`` key (``plant.fmi_version``,
``plant.isolate``, ...), every gain of the base's law (``law.Gamma_d``, also optional ones such
as ``law.projection``), every field of its trajectory kind, and ``plant.parameters.NAME`` for
every parameter of the base's FMU. A bad sweep file (unknown key, malformed grid or
distribution) raises :class:`SweepError` before anything runs; a value that makes one member's
scenario invalid fails that member only.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cosim import scenario as scenarios
from cosim.scenario.keys import LIMITS
from cosim.sweep import draws
from robocosim.errors import ScenarioError, SweepError
from robocosim.keys import Key, Number, PlainName, Strings, Table, Text, read_all
from robocosim.tomlio import load_toml, locate_toml

BUNDLED_DIR = Path(__file__).resolve().parent / "bundled"
#: What a member leaves (the ``record`` key): its run folder and row, or its row alone.
RECORDS = ("folders", "summary")
#: Top-level keys of a sweep file (docs/sweep-keys.md).
TOP = (
    Key("name", PlainName(), "the sweep's name; names the default folder runs/NAME (write "
        "elsewhere with --out)", default=None, default_text="the file name"),
    Key("description", Text(), "one line for the report", default=""),
    Key("base", Text(), "the base scenario: a bundled name or a .toml path relative to the "
        "sweep file (exactly one of base and bases)", default=None, default_text="none"),
    Key("bases", Strings(), "several base scenarios, each getting every variation",
        default=None, default_text="none"),
    Key("set", Table("dotted scenario keys and their values"), "overrides of every member",
        default={}),
    Key("grid", Table("dotted scenario keys and lists of values"), "every combination of "
        "these values (Cartesian product in file order)", default={}),
    Key("random", Table("seed, samples and dotted scenario keys with distributions"),
        "seeded random variations (below)", default={}),
    Key("record", Text(choices=RECORDS), "what each member leaves: \"folders\", its run "
        "folder OUT/runs/MEMBER/ (time series, metrics, manifest) and its row; \"summary\", "
        "its row of results.parquet only (metrics and varied values; for sweeps of 10^5 "
        "members); robocosim sweep --record sets it too", default="folders"),
)
#: Keys of [random] besides the varied ones.
RANDOM = (
    Key("seed", Number(integer=True, minimum=0), "seed of every key's own random stream"),
    Key("samples", Number(integer=True, minimum=1), "number of draws per base and grid point"),
)


@dataclass(frozen=True)
class Member:
    """One run of a sweep: a base scenario and the overrides applied to it."""

    index: int
    id: str
    base: str              # bundled name or absolute path
    label: str             # the base's scenario name, for tables
    law: str               # the law it runs (the base's, or a varied law.name)
    overrides: dict        # [set] + grid point + random draw, dotted keys
    varied: dict           # grid point + random draw only

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Sweep:
    """A checked sweep file; ``members`` is its full expansion, in order."""

    name: str
    description: str
    source: str
    text: str
    grid_keys: tuple[str, ...]
    random_keys: tuple[str, ...]
    seed: int | None
    members: tuple[Member, ...]
    record: str = "folders"     # RECORDS

    @property
    def varied_keys(self) -> tuple[str, ...]:
        return self.grid_keys + self.random_keys


def member_id(index: int, base: str, overrides: dict) -> str:
    """``NNNN-hhhhhhhh`` from the index and a digest of (base, overrides)."""
    text = json.dumps({"base": base, "overrides": overrides}, sort_keys=True)
    return f"{index:04d}-{hashlib.sha256(text.encode('utf-8')).hexdigest()[:8]}"


# -- finding and loading ---------------------------------------------------------------------

def bundled_names() -> list[str]:
    return sorted(p.stem for p in BUNDLED_DIR.glob("*.toml"))


def locate(name_or_path: str | Path) -> Path:
    """A bundled sweep by name, or a file path."""
    return locate_toml(name_or_path, BUNDLED_DIR, "sweep", SweepError)


def load(name_or_path: str | Path) -> Sweep:
    """Read, check and expand a sweep file (see the module docstring)."""
    path = locate(name_or_path)
    raw = load_toml(path, SweepError)
    return expand(raw, str(path), path.parent, path.read_text(encoding="utf-8"))


def expand(raw: dict, source: str, base_dir: Path, text: str = "") -> Sweep:
    """Check the parsed sweep ``raw`` and list its members."""
    fail = _failer(source)
    top = read_all(raw, TOP, fail)
    name = top["name"] if top["name"] is not None else _stem_name(source, fail)
    description = top["description"]
    refs = _base_refs(top, base_dir, fail)
    fixed = _paths(top["set"], base_dir)
    grid = _grid(top["grid"], base_dir, fail)
    seed, samples, dists = _random(top["random"], fail)
    _no_repeats(fixed, grid, dists, fail)
    bases = [_load_base(ref, fixed, fail) for ref in refs]
    for ref, base in zip(refs, bases):
        for key in (*fixed, *grid, *dists):
            _check_key(base, key, ref, fail)
    members = _members(refs, bases, fixed, grid, seed, samples, dists, fail)
    return Sweep(name, description, source, text, tuple(grid), tuple(dists), seed,
                 tuple(members), top["record"])


def _stem_name(source: str, fail) -> str:
    try:
        return TOP[0].kind.parse(Path(source).stem, {})
    except ValueError as exc:
        fail("name", f"{exc} (the file name); set name = ... in the file")


def _failer(source: str):
    def fail(key: str, message: str):
        raise SweepError(f"{source}: {key}: {message}")
    return fail


def _base_refs(top: dict, base_dir: Path, fail) -> list[str]:
    if (top["base"] is None) == (top["bases"] is None):
        fail("base", "expected exactly one of base = \"NAME\" and bases = [\"NAME\", ...]")
    refs = [top["base"]] if top["base"] is not None else top["bases"]
    key = "base" if top["base"] is not None else "bases"
    if not all(refs):
        fail(key, f"expected a scenario name or path (bases: a non-empty list), got {refs!r}")
    if len(set(refs)) != len(refs):
        fail(key, f"lists a base twice: {refs!r}")
    out = []
    for ref in refs:
        path = Path(ref).expanduser()
        local = path if path.is_absolute() else base_dir / path
        is_path = path.suffix == ".toml" or len(path.parts) > 1 or local.is_file()
        out.append(str(local.resolve()) if is_path else ref)
    return out


def _paths(table: dict, base_dir: Path) -> dict:
    """Relative file paths of plant.fmu / plant.ports are relative to the sweep file."""
    out = dict(table)
    for key in scenarios.PATH_KEYS:
        value = out.get(key)
        if isinstance(value, str) and value != "bundled":
            out[key] = str((base_dir / Path(value).expanduser()).resolve())
    return out


def _grid(table: dict, base_dir: Path, fail) -> dict[str, list]:
    grid = {}
    for key, values in table.items():
        if not isinstance(values, list) or not values:
            fail(f"grid.{key}", f"expected a non-empty list of values, got {values!r}")
        seen = [json.dumps(v, sort_keys=True) for v in values]
        if len(set(seen)) != len(seen):
            fail(f"grid.{key}", f"lists a value twice: {values!r}")
        grid[key] = [_paths({key: v}, base_dir)[key] for v in values]
    return grid


def _random(table: dict, fail):
    specs = {k: v for k, v in table.items() if k not in ("seed", "samples")}
    if not table:
        return None, 1, {}
    seed, samples = (k.read(table, fail, "random.") for k in RANDOM)
    if not specs:
        fail("random", "no key to vary; expected at least one \"KEY\" = {uniform = [lo, hi]}"
                       " or the like")
    dists = {}
    for key, spec in specs.items():
        try:
            dists[key] = draws.parse(key, spec)
        except ValueError as exc:
            where, _, message = str(exc).partition(": ")
            fail(where, message)
    return seed, samples, dists


def _no_repeats(fixed: dict, grid: dict, dists: dict, fail) -> None:
    for a, b in ((fixed, grid), (fixed, dists), (grid, dists)):
        both = sorted(set(a) & set(b))
        if both:
            fail(both[0], "is set or varied in two places ([set], [grid], [random]); "
                          "expected one")


def _load_base(ref: str, fixed: dict, fail) -> scenarios.Scenario:
    try:
        scenarios.load(ref)
    except ScenarioError as exc:
        fail("base", f"the base scenario {ref} is not valid: {exc}")
    try:
        return scenarios.load(ref, fixed, label="[set]")
    except ScenarioError as exc:
        fail("set", f"the base scenario {ref} with [set] is not valid: {exc}")


def _check_key(base: scenarios.Scenario, key: str, ref: str, fail) -> None:
    """A varied key must be one the base scenario has (see the module docstring)."""
    parts = key.split(".")
    head, rest = parts[0], parts[1:]
    if head == "plant" and len(rest) == 2 and rest[0] == "parameters":
        known = rest[1] in _fmu_parameters(base, fail)
    elif head == "plant" and len(rest) == 1:
        known = rest[0] in scenarios.PLANT_KEYS - {"parameters"}
    elif head == "limits" and len(rest) == 1:
        known = rest[0] in {k.name for k in LIMITS}
    elif head == "law" and len(rest) == 1:
        known = rest[0] == "name" or rest[0] in base.law.gain_names
    elif head == "trajectory" and len(rest) == 1:
        fields = {f.name for f in dataclasses.fields(type(base.trajectory))}
        known = rest[0] == "kind" or rest[0] in fields
    else:
        node: Any = base.data
        for part in parts:
            node = node.get(part) if isinstance(node, dict) else None
        known = node is not None and not isinstance(node, dict)
    if not known:
        fail(key, f"not a key of the base scenario {base.name} ({ref}); expected a key it "
                  f"has, a gain of {base.law.name}, a trajectory field or "
                  f"plant.parameters.<an FMU parameter>")


def _fmu_parameters(base: scenarios.Scenario, fail) -> set[str]:
    from cosim import fmu as fmu_access
    from cosim.plant import setup as plant_setup

    try:
        info = fmu_access.read_info(plant_setup.fmu_file(base))
    except Exception as exc:  # noqa: BLE001 - any reason the FMU cannot be read is bad input
        fail("plant.fmu", f"cannot read the base's FMU to check parameter names: {exc}")
    return {name for name, var in info.variables.items() if var.causality == "parameter"}


def _base_value(base: scenarios.Scenario, key: str):
    node: Any = base.data
    for part in key.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def _draws(base, seed, samples, dists, fail) -> list[dict]:
    columns = {}
    for key, dist in dists.items():
        try:
            columns[key] = dist.draw(seed, samples, _base_value(base, key))
        except ValueError as exc:
            fail(key, f"{exc} (base {base.name})")
    return [{k: v[i] for k, v in columns.items()} for i in range(samples)]


def _members(refs, bases, fixed, grid, seed, samples, dists, fail) -> list[Member]:
    points = [dict(zip(grid, combo)) for combo in itertools.product(*grid.values())]
    members = []
    for ref, base in zip(refs, bases):
        draws = _draws(base, seed, samples, dists, fail) if dists else [{}]
        for point, draw in itertools.product(points, draws):
            varied = {**point, **draw}
            overrides = {**fixed, **varied}
            index = len(members)
            law = str(overrides.get("law.name", base.law.name))
            members.append(Member(index, member_id(index, ref, overrides), ref, base.name,
                                  law, overrides, varied))
    return members
