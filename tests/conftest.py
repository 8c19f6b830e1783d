"""Session-wide fixtures: the bundled FMUs are built once, into a temporary folder, and
derived robots are cached in another.

Every command that needs the bundled plant (``plant.fmu = "bundled"``) finds these builds
through ``ROBOCOSIM_FMU_BUILD_DIR``, every derived robot its cache through
``ROBOCOSIM_CACHE_DIR``, subprocesses included, and every FMU a test builds is noted in a
build record of the session's own (``ROBOCOSIM_STATE_DIR``); nothing is written into the
source tree or the home folder.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest

from robocosim.cachedir import CACHE_VARIABLE
from fmus.bundled import BUILD_DIR_VARIABLE, build_bundled
from fmus.registry import STATE_VARIABLE


_PREVIOUS_CACHE = os.environ.get(CACHE_VARIABLE)


def pytest_configure(config):
    """Point the robot cache into a temporary folder before any test module is imported
    (some derive a bundled robot at import)."""
    os.environ[CACHE_VARIABLE] = tempfile.mkdtemp(prefix="robocosim-robot-cache-")


def pytest_unconfigure(config):
    shutil.rmtree(os.environ.get(CACHE_VARIABLE, ""), ignore_errors=True)
    if _PREVIOUS_CACHE is None:
        os.environ.pop(CACHE_VARIABLE, None)
    else:
        os.environ[CACHE_VARIABLE] = _PREVIOUS_CACHE


@pytest.fixture(scope="session")
def robot_cache() -> Path:
    """The session's cache of derived robots."""
    return Path(os.environ[CACHE_VARIABLE])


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
