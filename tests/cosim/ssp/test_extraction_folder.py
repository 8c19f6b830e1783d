"""An SSP archive is extracted into an owned folder, like an FMU: removed when the archive is
closed or refused, and removed at the next start when its process was killed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from cosim.fmu import scratch
from cosim.ssp import read as ssp_read
from tests.cosim.ssp.conftest import rewrite_ssp
from robocosim.errors import SspError

KILLED = """
import os, signal, sys
from cosim.ssp import read
archive = read.open_ssp(sys.argv[1])
os.kill(os.getpid(), signal.SIGKILL)
"""


def owned(folder):
    return sorted(p for p in folder.iterdir() if p.name.startswith("robocosim-ssp_"))


def test_the_folder_names_its_owner_and_goes_with_the_archive(tmp, exported):
    with ssp_read.open_ssp(exported().system) as archive:
        (folder,) = owned(tmp)
        assert folder == archive.folder and f"-p{os.getpid()}-" in folder.name
        assert scratch.owned_folders() == {folder: os.getpid()}
    assert owned(tmp) == []


def test_a_refused_archive_leaves_no_folder(tmp, exported, tmp_path):
    bad = tmp_path / "bad.ssp"
    rewrite_ssp(exported().system, bad, {"SystemStructure.ssd": ("<ssd:System ", "<ssd:Systen ")})
    with pytest.raises(SspError):
        ssp_read.open_ssp(bad)
    assert owned(tmp) == []


def test_the_folder_of_a_killed_process_is_removed_at_the_next_start(tmp, exported):
    done = subprocess.run([sys.executable, "-c", KILLED, str(exported().system)], timeout=120,
                          env={**os.environ, "TMPDIR": str(tmp)})
    assert done.returncode == -signal.SIGKILL
    (stale,) = owned(tmp)
    with ssp_read.open_ssp(exported().system) as archive:
        assert not stale.exists() and owned(tmp) == [archive.folder]
