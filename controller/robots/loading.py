"""Derived robots as :class:`~controller.robots.base.RobotModel`: from a folder, or bundled.

A derived folder is data, and is read as data. :func:`load` reads its description.toml (a
robot TOML, through the bounded reader), derives it with this installation into the cache
(:mod:`.derive.cache`, keyed by content), and checks that the folder's model.toml says the
same as the cache's: a folder whose description.toml was edited after the derivation (an
axis reversed), or whose model.toml was, is refused with a message saying to derive again.
The model is built from the cache's tables, checked field by field
(:func:`~.derive.store.read_tables`). Nothing from the folder is executed or imported.

:func:`bundled` derives a description shipped in ``controller/robots/descriptions``.
"""

from __future__ import annotations

import math
from pathlib import Path

from controller.robots import description
from controller.robots.base import RobotModel
from controller.robots.derive import cache, store

DESCRIPTIONS = Path(__file__).resolve().parent / "descriptions"
_LOADED: dict[str, RobotModel] = {}


def bundled_names() -> list[str]:
    return sorted(p.stem for p in DESCRIPTIONS.glob("*.toml"))


def bundled(name: str) -> RobotModel:
    """The bundled robot ``name``, derived on first use."""
    path = DESCRIPTIONS / f"{name}.toml"
    if name not in bundled_names():
        raise KeyError(f"unknown robot model {name!r}; expected one of {bundled_names()}")
    return _from_cache(description.read(path))


def _from_cache(chain) -> RobotModel:
    entry = cache.derived_folder(chain)
    key = entry.name
    if key not in _LOADED:
        _LOADED[key] = model_of(entry)
    return _LOADED[key]


def _comparable(table: dict) -> dict:
    return {k: v for k, v in table.items() if k != "digest"}


def load(folder: Path | str) -> RobotModel:
    """The robot model of a derived folder (``robocosim robot derive ... --out DIR``)."""
    folder = Path(folder).resolve()
    for name in store.FILES:
        if not (folder / name).is_file():
            description.fail(str(folder), name, "missing; expected a folder written by "
                                                "`robocosim robot derive`")
    chain = description.read(folder / "description.toml")
    model = _from_cache(chain)
    mine = store.read_table(folder)
    if _comparable(mine) != _comparable(store.read_table(Path(model.folder))):
        description.fail(str(folder), "model.toml", "does not match what its "
                         "description.toml derives (one of them was edited, or another "
                         "version of robocosim wrote the folder); expected a folder as "
                         "`robocosim robot derive` writes it: derive it again")
    return model


def model_of(entry: Path) -> RobotModel:
    """The model of a cache entry (its model.toml, checked)."""
    table = store.read_table(entry)
    source = str(entry / "model.toml")
    data, pmap = store.read_tables(table, source)
    physical = {p["name"]: float(p["value"]) for p in table["physical"]}
    sizes = {"joints": data.n, "task": data.m, "a_k": data.p_k, "a_d": data.p_d,
             "physical": data.n_physical}
    for key, size in sizes.items():
        if not isinstance(table.get(key), list) or len(table[key]) != size:
            description.fail(source, key, f"expected a list of {size} entries")
    return RobotModel(
        name=table["name"], data=data,
        joint_names=tuple(j["name"] for j in table["joints"]),
        task_names=tuple(table["task"]),
        ak_names=tuple(e["name"] for e in table["a_k"]),
        ad_names=tuple(e["name"] for e in table["a_d"]),
        physical_defaults=physical, pmap=pmap, folder=str(entry),
        joint_kinds=tuple("prismatic" if j["type"] == "prismatic" else "revolute"
                          for j in table["joints"]),
        joint_limits=tuple(_range(source, j) for j in table["joints"]))


def _range(source: str, joint: dict) -> tuple[float, float]:
    """A joint's (lower, upper) from its model.toml entry, checked; (-inf, inf) if none."""
    lower, upper = joint.get("lower", -math.inf), joint.get("upper", math.inf)
    ok = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (lower, upper))
    if not ok or not (lower <= upper) or math.isnan(lower) or math.isnan(upper):
        description.fail(source, f"joints {joint.get('name')!r}", "expected numbers lower "
                         f"<= upper, got {lower!r} and {upper!r}")
    return float(lower), float(upper)
