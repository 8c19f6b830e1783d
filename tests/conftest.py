"""Session-wide fixtures: the bundled FMUs are built once, into a temporary folder.

Every command that needs the bundled plant (``plant.fmu = "bundled"``) finds these builds
through ``ROBOCOSIM_FMU_BUILD_DIR``, subprocesses included, and every FMU a test builds is
noted in a build record of the session's own (``ROBOCOSIM_STATE_DIR``); nothing is written
into the source tree or the home folder.
"""

from __future__ import annotations

import os

import pytest

from fmus.build import BUILD_DIR_VARIABLE, build_bundled
from fmus.registry import STATE_VARIABLE


@pytest.fixture(scope="session", autouse=True)
def bundled_fmus(tmp_path_factory) -> dict[str, "os.PathLike"]:
    """FMI version -> path of the bundled Planar2R FMU built for this session."""
    out = tmp_path_factory.mktemp("bundled-fmus")
    variables = {BUILD_DIR_VARIABLE: str(out),
                 STATE_VARIABLE: str(tmp_path_factory.mktemp("build-record") / "built")}
    previous = {name: os.environ.get(name) for name in variables}
    os.environ.update(variables)
    paths = build_bundled(out_dir=out, force=True)
    yield {"2.0" if p.parent.name == "fmi2" else "3.0": p for p in paths}
    for name, value in previous.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
