"""Session-wide fixtures: the bundled FMUs are built once, into a temporary folder.

Every command that needs the bundled plant (``plant.fmu = "bundled"``) finds these builds
through ``ROBOCOSIM_FMU_BUILD_DIR``, subprocesses included; nothing is written into the
source tree.
"""

from __future__ import annotations

import os

import pytest

from fmus.build import BUILD_DIR_VARIABLE, build_bundled


@pytest.fixture(scope="session", autouse=True)
def bundled_fmus(tmp_path_factory) -> dict[str, "os.PathLike"]:
    """FMI version -> path of the bundled Planar2R FMU built for this session."""
    out = tmp_path_factory.mktemp("bundled-fmus")
    previous = os.environ.get(BUILD_DIR_VARIABLE)
    os.environ[BUILD_DIR_VARIABLE] = str(out)
    paths = build_bundled(out_dir=out, force=True)
    yield {"2.0" if p.parent.name == "fmi2" else "3.0": p for p in paths}
    if previous is None:
        os.environ.pop(BUILD_DIR_VARIABLE, None)
    else:
        os.environ[BUILD_DIR_VARIABLE] = previous
