"""Session-wide fixtures: the bundled FMUs are built once, into a temporary folder, and
what robocosim caches (derived robots, its C library, compiled FMU binaries) goes to the
tests' own cache.

Every command that needs the bundled plant (``plant.fmu = "bundled"``) finds these builds
through ``ROBOCOSIM_FMU_BUILD_DIR``, every cache its root through ``ROBOCOSIM_CACHE_DIR``,
subprocesses included, and every FMU a test builds is noted in a build record of the
tests' own (``ROBOCOSIM_STATE_DIR``, in the cache: the record of what built the cached
FMUs); nothing is written into the source tree or the home folder.

The tests' cache outlives a session, so that a second run derives and compiles nothing it
has already (every entry is keyed by the digest of what went into it and checked against
its recorded SHA-256 when read): ``$ROBOCOSIM_TEST_CACHE``, else
``<temporary folder>/robocosim-test-cache-<uid>``, which must be a folder of this user's
that no one else can write (else a fresh folder is used, and removed after the session).
Tests of the caches themselves use folders of their own.
"""

from __future__ import annotations

import os
import shutil
import stat
import tempfile
from pathlib import Path

import pytest

from robocosim.cachedir import CACHE_VARIABLE
from fmus.bundled import BUILD_DIR_VARIABLE, build_bundled
from fmus.registry import STATE_VARIABLE


_PREVIOUS_CACHE = os.environ.get(CACHE_VARIABLE)
TEST_CACHE_VARIABLE = "ROBOCOSIM_TEST_CACHE"
_FRESH: list[str] = []


def _own_private_folder(path: Path) -> bool:
    """Whether ``path`` is (now) a real folder of this user that no one else can write."""
    try:
        path.mkdir(mode=0o700, exist_ok=True)
        info = os.lstat(path)
    except OSError:
        return False
    return (stat.S_ISDIR(info.st_mode) and info.st_uid == os.getuid()
            and not info.st_mode & (stat.S_IWGRP | stat.S_IWOTH))


def pytest_configure(config):
    """Point the caches at the tests' own before any test module is imported (some derive
    a bundled robot at import)."""
    chosen = Path(os.environ.get(TEST_CACHE_VARIABLE) or
                  Path(tempfile.gettempdir()) / f"robocosim-test-cache-{os.getuid()}")
    if not _own_private_folder(chosen):
        chosen = Path(tempfile.mkdtemp(prefix="robocosim-test-cache-"))
        _FRESH.append(str(chosen))
    os.environ[CACHE_VARIABLE] = str(chosen)


def pytest_unconfigure(config):
    for folder in _FRESH:
        shutil.rmtree(folder, ignore_errors=True)
    if _PREVIOUS_CACHE is None:
        os.environ.pop(CACHE_VARIABLE, None)
    else:
        os.environ[CACHE_VARIABLE] = _PREVIOUS_CACHE


@pytest.fixture(scope="session")
def robot_cache() -> Path:
    """The tests' cache (derived robots, the C library, FMU binaries)."""
    return Path(os.environ[CACHE_VARIABLE])


@pytest.fixture(scope="session", autouse=True)
def bundled_fmus(tmp_path_factory) -> dict[str, "os.PathLike"]:
    """FMI version -> path of the bundled Planar2R FMU built for this session."""
    out = tmp_path_factory.mktemp("bundled-fmus")
    # the build record lives beside the cache it vouches for: a derived robot's FMU built
    # in an earlier session is still one robocosim built (plant.isolate = "auto")
    variables = {BUILD_DIR_VARIABLE: str(out),
                 STATE_VARIABLE: str(Path(os.environ[CACHE_VARIABLE]) / "built-record")}
    previous = {name: os.environ.get(name) for name in variables}
    os.environ.update(variables)
    paths = build_bundled(out_dir=out, force=True)
    yield {"2.0" if p.parent.name == "fmi2" else "3.0": p for p in paths}
    for name, value in previous.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value
