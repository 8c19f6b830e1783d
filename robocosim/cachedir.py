"""Where robocosim caches what it derives and compiles: one root for every cache.

``$ROBOCOSIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/robocosim``, else ``~/.cache/robocosim``.
Each user of the cache has a sub-folder (``robots``, ``native``, ``fmu-binaries``, ...)
whose entries are named by a digest of their content and written under a temporary name,
then renamed, so that a reader never sees half of one.

:func:`cached_file` is the entry of one compiled file: a folder holding it and the SHA-256
of its bytes. It is built in a folder of its own under a temporary name
(``.<digest>.<pid>.*``) and renamed into place whole; when two processes build at once, one
rename wins and the other process uses the winner's entry (both are complete). An entry
whose file is missing, truncated or otherwise not the one recorded is removed and built
again; what a killed build left behind is removed by the next build.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable

from robocosim.errors import BuildError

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


def _file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _valid(entry: Path, name: str) -> bool:
    """The entry holds a file ``name`` whose bytes are the ones recorded when it was built."""
    try:
        recorded = (entry / f"{name}.sha256").read_text().strip()
        return recorded == _file_digest(entry / name)
    except OSError:
        return False


def _discard(entry: Path) -> None:
    """Move a broken entry out of the way (atomically), then delete it."""
    trash = entry.with_name(temporary_prefix("broken") + os.urandom(4).hex())
    try:
        os.rename(entry, trash)
    except FileNotFoundError:
        return
    shutil.rmtree(trash, ignore_errors=True)


def cached_file(root: Path, key: str, name: str, build: Callable[[Path], None],
                what: str) -> Path:
    """The file ``name`` of the entry ``root/key``, made first by ``build(folder)`` (which
    writes ``folder/name``) when no valid entry holds it (see the module docstring).

    Raises
    ------
    robocosim.errors.BuildError
        From ``build``; or the entry is broken again after it was rebuilt (``what`` names
        the file in the message).
    """
    entry = Path(root) / key
    for _ in range(3):
        if _valid(entry, name):
            return entry / name
        if entry.exists():
            _discard(entry)
        entry.parent.mkdir(parents=True, exist_ok=True)
        sweep_orphans(entry.parent)
        staging = Path(tempfile.mkdtemp(prefix=temporary_prefix(entry.name), dir=entry.parent))
        try:
            build(staging)
            (staging / f"{name}.sha256").write_text(_file_digest(staging / name) + "\n")
            os.rename(staging, entry)
        except OSError:
            if not entry.exists():  # not lost to a concurrent build: a real failure
                raise
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    if _valid(entry, name):
        return entry / name
    raise BuildError(f"{what} in {entry} is broken again after rebuilding it (is another "
                     "process writing there?)")
