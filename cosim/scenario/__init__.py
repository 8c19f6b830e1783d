"""Scenarios: one TOML file says everything a run needs, and is checked before it starts.

:mod:`cosim.scenario.keys` declares every key (docs/scenario-keys.md is generated from it),
:mod:`cosim.scenario.resolve` checks a parsed file against them and fills in the defaults,
:mod:`cosim.scenario.files` finds, loads and overrides files, and
:class:`~cosim.scenario.model.Scenario` is the checked result.
"""

from cosim.scenario.files import (
    BUNDLED_DIR,
    apply_overrides,
    bundled_names,
    load,
    loads,
    locate,
    parse_assignments,
)
from cosim.scenario.keys import PATH_KEYS, PLANT
from cosim.scenario.model import Scenario
from cosim.scenario.resolve import resolve

PLANT_KEYS = {k.name for k in PLANT}

__all__ = ["BUNDLED_DIR", "PATH_KEYS", "PLANT_KEYS", "Scenario", "apply_overrides",
           "bundled_names", "load", "loads", "locate", "parse_assignments", "resolve"]
