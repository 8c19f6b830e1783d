"""Extraction folders: private temporary folders that name the process that owns them.

Each FMU is extracted into ``<tmp>/robocosim-<stem>-p<pid>-<random>/`` (mode 0700), which
holds a file :data:`~cosim.fmu.zipsafe.RESERVED` with the owner's pid (no archive member may
have that name). The owner removes its folder when the FMU is freed, on every path; a
parent removes the folders of a worker process that died (:func:`remove_owned_by`); and
the next extraction in any process removes the folders of owners that are gone
(:func:`remove_stale`): only folders of this user that carry the marker, and only when
their pid is no longer a process.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path

from cosim.fmu.zipsafe import RESERVED

PREFIX = "robocosim-"
_NAME = re.compile(rf"{PREFIX}.*-p(\d+)-[^-]+")
_STEM = re.compile(r"[^A-Za-z0-9_.]")


def new_folder(stem: str) -> Path:
    """A new private folder owned by this process (stale ones are removed first)."""
    remove_stale()
    safe = _STEM.sub("_", stem)[:40] or "fmu"
    folder = Path(tempfile.mkdtemp(prefix=f"{PREFIX}{safe}-p{os.getpid()}-"))
    (folder / RESERVED).write_text(f"{os.getpid()}\n", encoding="ascii")
    return folder


def remove(folder: Path) -> None:
    shutil.rmtree(folder, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:          # a process of another user has that pid
        return True
    return True


def owned_folders() -> dict[Path, int]:
    """This user's extraction folders in the temporary folder, with their owners' pids."""
    found = {}
    try:
        entries = list(os.scandir(tempfile.gettempdir()))
    except OSError:
        return found
    for entry in entries:
        match = _NAME.fullmatch(entry.name)
        if not match or not entry.is_dir(follow_symlinks=False):
            continue
        try:
            if entry.stat(follow_symlinks=False).st_uid != os.getuid():
                continue
            marker = (Path(entry.path) / RESERVED).read_text(encoding="ascii").strip()
        except (OSError, UnicodeDecodeError):
            continue
        if marker == match.group(1):
            found[Path(entry.path)] = int(marker)
    return found


def remove_owned_by(pid: int) -> int:
    """Remove the folders of the process ``pid``, which has ended; return how many."""
    folders = [f for f, owner in owned_folders().items() if owner == pid]
    for folder in folders:
        remove(folder)
    return len(folders)


def remove_stale() -> int:
    """Remove the folders whose owner is no longer a process; return how many."""
    stale = [f for f, owner in owned_folders().items()
             if owner != os.getpid() and not _alive(owner)]
    for folder in stale:
        remove(folder)
    return len(stale)
