"""Derived models cached by content.

The digest of a chain covers its resolved form (every option and parameter, without the
file it came from), the sources of the reader and of the derivation, and the SymPy version:
the same content is derived once. Folders live in ``$ROBOCOSIM_CACHE_DIR/robots/<digest>``
(default ``~/.cache/robocosim/robots``, or under ``$XDG_CACHE_HOME``); a folder is written
under a temporary name and renamed when complete, so a reader never sees half of one.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

import sympy as sp
import tomli_w

from controller.robots.derive import store
from controller.robots.derive.derivation import derive
from controller.robots.description import Chain, as_table

CACHE_VARIABLE = "ROBOCOSIM_CACHE_DIR"
_ROBOTS = Path(__file__).resolve().parent.parent
SOURCES = tuple(sorted([*(_ROBOTS / "description").glob("*.py"),
                        *(_ROBOTS / "derive").glob("*.py")]))


def cache_root() -> Path:
    """``$ROBOCOSIM_CACHE_DIR`` or ``~/.cache/robocosim`` (``$XDG_CACHE_HOME`` honoured)."""
    if os.environ.get(CACHE_VARIABLE):
        return Path(os.environ[CACHE_VARIABLE])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "robocosim"


def sources_digest(paths=SOURCES) -> hashlib.sha256:
    digest = hashlib.sha256(f"sympy {sp.__version__}\n".encode())
    for path in paths:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest


def digest(chain: Chain) -> str:
    """16 hex digits naming the derived content of ``chain``."""
    h = sources_digest()
    h.update(tomli_w.dumps(as_table(chain)).encode())
    return h.hexdigest()[:16]


def derived_folder(chain: Chain) -> Path:
    """The cache folder of ``chain``'s derived model, derived first if it is missing."""
    key = digest(chain)
    folder = cache_root() / "robots" / key
    if all((folder / name).is_file() for name in store.FILES):
        return folder
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{key}.", dir=folder.parent))
    try:
        store.write(derive(chain), key, tmp)
        try:
            os.replace(tmp, folder)
        except OSError:  # another process finished first: keep its folder
            if not all((folder / name).is_file() for name in store.FILES):
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder
