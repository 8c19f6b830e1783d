"""Fixtures of the SSP tests: the paper's scenarios exported once per session, robocosim's own
runs of them, and a helper that rewrites members of an SSP archive."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest

from cosim import api


@pytest.fixture(scope="session")
def exported(tmp_path_factory):
    """(scenario name, FMI version) -> the Exported files of ``robocosim export``."""
    root, cache = tmp_path_factory.mktemp("exported"), {}

    def get(name: str = "controller1", version: str = "2.0"):
        if (name, version) not in cache:
            cache[(name, version)] = api.export(api.load_scenario(name),
                                                root / f"{name}-{version}",
                                                fmi_version=version)
        return cache[(name, version)]
    return get


@pytest.fixture(scope="session")
def master_runs(tmp_path_factory):
    """Scenario name -> robocosim's own run of it (no report)."""
    root, cache = tmp_path_factory.mktemp("master-runs"), {}

    def get(name: str = "controller1"):
        if name not in cache:
            cache[name] = api.run(api.load_scenario(name), root / name, report=False)
        return cache[name]
    return get


def rewrite_ssp(source: Path, target: Path, replace: dict[str, tuple[str, str]] | None = None,
                remove: tuple[str, ...] = (), add: dict[str, bytes] | None = None) -> Path:
    """A copy of the SSP ``source``: in member m, text a replaced by b for each
    ``replace[m] = (a, b)`` (a must occur), members ``remove``d, members ``add``ed."""
    replace, add = replace or {}, add or {}
    with zipfile.ZipFile(source) as old, zipfile.ZipFile(target, "w") as new:
        for item in old.infolist():
            if item.filename in remove or item.filename in add:
                continue
            data = old.read(item.filename)
            if item.filename in replace:
                a, b = replace[item.filename]
                assert a.encode() in data, (item.filename, a)
                data = data.replace(a.encode(), b.encode())
            new.writestr(item, data)
        for name, data in add.items():
            new.writestr(name, data)
    return target
