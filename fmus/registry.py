"""The build record: the SHA-256 of every FMU this installation of robocosim built.

``plant.isolate = "auto"`` runs an FMU in robocosim's own process only when its archive's
SHA-256 is in this record, that is when its bytes are exactly those of an FMU that
:func:`fmus.build.build_fmu` wrote here; what an FMU's XML says about who generated it
counts for nothing. The record is one empty file per FMU, named by its SHA-256, in
:func:`record_dir` (``$ROBOCOSIM_STATE_DIR``, else ``$XDG_STATE_HOME/robocosim/built``, else
``~/.local/state/robocosim/built``), a folder of mode 0700; one that other users can write
to is not trusted.
"""

from __future__ import annotations

import hashlib
import os
import re
import stat
from pathlib import Path

#: Environment variable naming another folder for the record (the tests use one of theirs).
STATE_VARIABLE = "ROBOCOSIM_STATE_DIR"
_HEX = re.compile(r"[0-9a-f]{64}")


def record_dir() -> Path:
    if os.environ.get(STATE_VARIABLE):
        return Path(os.environ[STATE_VARIABLE])
    base = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local",
                                                            "state")
    return Path(base) / "robocosim" / "built"


def sha256_file(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def record(fmu: Path) -> bool:
    """Note that robocosim built ``fmu``; False when the record cannot be written (then
    ``auto`` isolates it like any other FMU)."""
    folder = record_dir()
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        (folder / sha256_file(fmu)).touch()
    except OSError:
        return False
    return True


def built_here(sha256: str) -> bool:
    """Whether an FMU with this SHA-256 (hex) is one robocosim built, by the record."""
    folder = record_dir()
    if not _HEX.fullmatch(sha256):
        return False
    try:
        mode = folder.stat()
        if mode.st_uid != os.getuid() or mode.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
            return False
        return (folder / sha256).is_file()
    except OSError:
        return False
