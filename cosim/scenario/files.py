"""Finding, loading and overriding scenario files (bundled ones by name)."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Mapping

from cosim.scenario.keys import PATH_KEYS
from cosim.scenario.model import Scenario
from cosim.scenario.resolve import resolve
from robocosim.errors import ScenarioError
from robocosim.tomlio import load_toml, loads_toml, locate_toml, parse_value

BUNDLED_DIR = Path(__file__).resolve().parent / "bundled"


def bundled_names() -> list[str]:
    return sorted(p.stem for p in BUNDLED_DIR.glob("*.toml"))


def locate(name_or_path: str | Path) -> Path:
    """A bundled scenario by name, or a file path."""
    return locate_toml(name_or_path, BUNDLED_DIR, "scenario", ScenarioError)


def load(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None) -> Scenario:
    """Load, override (``{"law.K": 50}``) and check a scenario."""
    path = locate(name_or_path)
    raw = load_toml(path, ScenarioError)
    raw.setdefault("name", path.stem)
    return resolve(apply_overrides(raw, overrides or {}, str(path)), str(path), path.parent)


def loads(text: str, source: str = "<string>", base_dir: Path | None = None) -> Scenario:
    raw = loads_toml(text, source, ScenarioError)
    return resolve(raw, source, base_dir or Path.cwd())


def parse_assignments(items: list[str]) -> dict[str, Any]:
    """``["law.K=50", "initial.q=[0.3, 1.0]"]`` -> ``{"law.K": 50, ...}`` (TOML values)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ScenarioError(f"--set {item!r}: expected KEY=VALUE, e.g. law.K=50")
        out[key.strip()] = parse_value(value.strip())
    return out


def apply_overrides(raw: dict, overrides: Mapping[str, Any], source: str) -> dict:
    """A copy of ``raw`` with dotted keys set; a new key must be one a scenario has."""
    data = copy.deepcopy(raw)
    for dotted, value in overrides.items():
        if dotted in PATH_KEYS and isinstance(value, str) and value != "bundled":
            value = str(Path(value).expanduser().resolve())
        parts = dotted.split(".")
        node = data
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ScenarioError(f"{source}: --set {dotted}: {part!r} is not a table")
            node = child
        node[parts[-1]] = value
    return data
