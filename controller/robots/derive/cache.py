"""Derived models cached by content.

The key of a chain covers its resolved form (every option and parameter, without the file
it came from), the sources of the reader and of the derivation, and the numpy version: the
same content is derived once. Entries live in ``<cache root>/robots/<key>``
(:func:`robocosim.cachedir.cache_root`); an entry is written under a temporary name and
renamed when complete, so a reader never sees half of one. Each entry holds ``checksum``,
the SHA-256 of its key and files: an entry whose files do not match it (edited, truncated,
or left by a killed process) is derived again, never trusted.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import tomli_w

from controller.robots.derive import store
from controller.robots.derive.derivation import derive
from controller.robots.description import Chain, as_table
from robocosim.cachedir import cache_root, sweep_orphans, temporary_prefix

_ROBOTS = Path(__file__).resolve().parent.parent
SOURCES = tuple(sorted([*(_ROBOTS / "description").glob("*.py"),
                        *(_ROBOTS / "derive").glob("*.py"), _ROBOTS / "data.py",
                        _ROBOTS / "physical.py", *(_ROBOTS / "kernels").glob("*.py")]))
CHECKSUM = "checksum"


def sources_digest(paths=SOURCES) -> hashlib.sha256:
    digest = hashlib.sha256(f"numpy {np.__version__}\n".encode())
    for path in paths:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest


def digest(chain: Chain) -> str:
    """16 hex digits naming the derived content of ``chain``."""
    h = sources_digest()
    h.update(tomli_w.dumps(as_table(chain)).encode())
    return h.hexdigest()[:16]


def _checksum(key: str, folder: Path) -> str | None:
    h = hashlib.sha256(key.encode() + b"\0")
    for name in store.FILES:
        try:
            h.update(name.encode() + b"\0" + (folder / name).read_bytes() + b"\0")
        except OSError:
            return None
    return h.hexdigest()


def valid(key: str, folder: Path) -> bool:
    """Whether ``folder`` is a complete, unaltered entry for ``key``."""
    try:
        recorded = (folder / CHECKSUM).read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        return False
    return recorded == _checksum(key, folder)


def derived_folder(chain: Chain) -> Path:
    """The cache folder of ``chain``'s derived model, derived first if it is missing or
    does not match its checksum."""
    key = digest(chain)
    folder = cache_root() / "robots" / key
    if valid(key, folder):
        return folder
    folder.parent.mkdir(parents=True, exist_ok=True)
    sweep_orphans(folder.parent)
    tmp = Path(tempfile.mkdtemp(prefix=temporary_prefix(key), dir=folder.parent))
    try:
        store.write(derive(chain), key, tmp)
        (tmp / CHECKSUM).write_text(_checksum(key, tmp) + "\n", encoding="ascii")
        if folder.exists() and not valid(key, folder):
            shutil.rmtree(folder, ignore_errors=True)
        try:
            os.replace(tmp, folder)
        except OSError:  # another process finished first: keep its folder if it is good
            if not valid(key, folder):
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder
