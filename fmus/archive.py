"""Writing the archives robocosim makes (FMUs, SSP systems) and the files it publishes.

Every archive is deterministic and written the same way: each entry is deflated, carries
the same time stamp (1980-01-01) and the mode 0644, and the file appears at once (written
beside its target, then renamed over it), created with mode 0666 less the process's umask,
as any file a program creates. An exported copy (:func:`publish`) gets the same treatment,
so an FMU built by ``build-fmus``, a copy written by ``export`` and ``system.ssp`` all have
the same permissions.
"""

from __future__ import annotations

import os
import secrets
import zipfile
from pathlib import Path
from typing import Iterable

__all__ = ["ZIP_TIME", "ENTRY_MODE", "write_zip", "publish"]

#: Every archive entry gets this time stamp: an archive's bytes depend on its content only.
ZIP_TIME = (1980, 1, 1, 0, 0, 0)
#: The Unix mode of every archive entry (rw-r--r--).
ENTRY_MODE = 0o644


def _partial(target: Path):
    """An exclusive new file beside ``target`` (mode 0666 less the umask) and its path."""
    for _ in range(100):
        path = target.parent / f".{target.name}.{secrets.token_hex(6)}.partial"
        try:
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        return os.fdopen(fd, "wb"), path
    raise FileExistsError(f"cannot create a temporary file beside {target}")


def _replace(target: Path, write) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    stream, path = _partial(target)
    try:
        with stream:
            write(stream)
        os.replace(path, target)
    finally:
        if path.exists():
            path.unlink()
    return target


def write_zip(target: Path | str, entries: Iterable[tuple[str, bytes]]) -> Path:
    """Write ``entries`` (archive name, bytes), in their order, as the zip ``target``."""
    def write(stream):
        with zipfile.ZipFile(stream, "w") as archive:
            for name, data in entries:
                info = zipfile.ZipInfo(name, ZIP_TIME)
                info.compress_type = zipfile.ZIP_DEFLATED
                info.external_attr = ENTRY_MODE << 16
                archive.writestr(info, data)
    return _replace(Path(target), write)


def publish(source: Path | str, target: Path | str) -> Path:
    """Copy the file ``source`` to ``target`` as :func:`write_zip` writes an archive."""
    data = Path(source).read_bytes()
    return _replace(Path(target), lambda stream: stream.write(data))
