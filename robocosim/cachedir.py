"""Where robocosim caches what it derives and compiles: one root for every cache.

``$ROBOCOSIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/robocosim``, else ``~/.cache/robocosim``.
Each user of the cache has a sub-folder (``robots``, ``native``, ...) whose entries are
named by a digest of their content and written under a temporary name, then renamed, so
that a reader never sees half of one.
"""

from __future__ import annotations

import os
from pathlib import Path

CACHE_VARIABLE = "ROBOCOSIM_CACHE_DIR"


def cache_root() -> Path:
    """``$ROBOCOSIM_CACHE_DIR`` or ``~/.cache/robocosim`` (``$XDG_CACHE_HOME`` honoured)."""
    if os.environ.get(CACHE_VARIABLE):
        return Path(os.environ[CACHE_VARIABLE])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "robocosim"


def temporary_prefix(name: str) -> str:
    """The prefix of a temporary entry of this process: ``.<name>.<pid>.``."""
    return f".{name}.{os.getpid()}."


def sweep_orphans(folder: Path) -> None:
    """Remove temporary entries (``.<name>.<pid>.*``) of processes that are no longer alive:
    what a killed derive or build left behind."""
    import shutil

    try:
        entries = list(Path(folder).iterdir())
    except OSError:
        return
    for entry in entries:
        parts = entry.name.split(".")
        if len(parts) < 4 or parts[0] != "" or not parts[2].isdigit():
            continue
        pid = int(parts[2])
        if pid == os.getpid() or _alive(pid):
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            try:
                entry.unlink()
            except OSError:
                pass


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
