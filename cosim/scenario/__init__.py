"""Scenarios: one TOML file says everything a run needs, and is checked before it starts.

The keys, their types, units, defaults and meanings are in docs/scenario-keys.md.
"""

from cosim.scenario.resolve import (
    BUNDLED_DIR,
    PATH_KEYS,
    PLANT_KEYS,
    Scenario,
    apply_overrides,
    bundled_names,
    load,
    loads,
    locate,
    parse_assignments,
    resolve,
)

__all__ = ["BUNDLED_DIR", "PATH_KEYS", "PLANT_KEYS", "Scenario", "apply_overrides",
           "bundled_names", "load", "loads", "locate", "parse_assignments", "resolve"]
