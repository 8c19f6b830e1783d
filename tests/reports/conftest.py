"""Run folders for the report tests: the paper's six runs, once per session."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def paper_suite(tmp_path_factory, bundled_fmus) -> Path:
    """A suite folder as `robocosim paper` leaves it (reports and index included)."""
    from cosim import api

    out = tmp_path_factory.mktemp("paper")
    api.run_paper(out)
    return out


@pytest.fixture
def run_copy(paper_suite, tmp_path):
    """A private copy of one of the paper's run folders, to alter freely."""
    def copy(name: str, dest: str | None = None) -> Path:
        target = tmp_path / (dest or name)
        shutil.copytree(paper_suite / name, target)
        return target
    return copy
