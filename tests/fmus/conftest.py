"""Fixtures of the FMU tests: the session's bundled FMUs (tests/conftest.py), extracted."""

from __future__ import annotations

import pytest
from fmpy import extract, read_model_description

from tests.fmus.harness import BuiltFmu


@pytest.fixture(scope="session")
def built_fmus(bundled_fmus, tmp_path_factory) -> dict[str, BuiltFmu]:
    """FMI version -> the Planar2R FMU built for this session (tests/conftest.py), extracted."""
    out = tmp_path_factory.mktemp("unzipped")
    fmus = {}
    for version, path in bundled_fmus.items():
        unzipdir = extract(str(path), unzipdir=str(out / path.parent.name))
        fmus[version] = BuiltFmu(version, path, unzipdir, read_model_description(str(path)))
    return fmus


@pytest.fixture(params=["2.0", "3.0"], ids=["fmi2", "fmi3"])
def fmu(request, built_fmus) -> BuiltFmu:
    """Each built FMU in turn."""
    return built_fmus[request.param]


@pytest.fixture(scope="session")
def controller_builds(tmp_path_factory):
    """Controller FMUs of the bundled scenarios, each built once for the session."""
    from tests.fmus.controller_harness import ControllerBuilds

    return ControllerBuilds(tmp_path_factory.mktemp("controllers"))
