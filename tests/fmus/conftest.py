"""Session fixtures: the bundled FMUs, built once into a temporary directory."""

from __future__ import annotations

import pytest
from fmpy import extract, read_model_description

from fmus.build import build_bundled
from tests.fmus.harness import BuiltFmu


@pytest.fixture(scope="session")
def built_fmus(tmp_path_factory) -> dict[str, BuiltFmu]:
    """FMI version -> the Planar2R FMU built for this session."""
    out = tmp_path_factory.mktemp("fmus")
    fmus = {}
    for path in build_bundled(out_dir=out, force=True):
        version = "2.0" if path.parent.name == "fmi2" else "3.0"
        unzipdir = extract(str(path), unzipdir=str(out / f"unzipped-{path.parent.name}"))
        fmus[version] = BuiltFmu(version, path, unzipdir, read_model_description(str(path)))
    return fmus


@pytest.fixture(params=["2.0", "3.0"], ids=["fmi2", "fmi3"])
def fmu(request, built_fmus) -> BuiltFmu:
    """Each built FMU in turn."""
    return built_fmus[request.param]
