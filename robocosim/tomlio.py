"""Reading and writing TOML with errors that name the file.

:func:`load_toml` remembers what it parsed by the SHA-256 of the bytes (the last
:data:`REMEMBERED` files): a file read again with the same bytes is not parsed again (a
sweep's members read the same scenario, robot and port map TOMLs thousands of times), and
any change of a byte parses it anew. Each call returns a table of its own, a copy of the
one parsed, so that no caller sees another's changes.
"""

from __future__ import annotations

import hashlib
import pickle
import sys
from collections import OrderedDict
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

import tomli_w

from robocosim import bounded

#: The largest TOML file robocosim reads (bytes): a scenario, port map or robot TOML.
MAX_TOML_BYTES = 16 * 1024 * 1024
#: How many parsed files :func:`load_toml` remembers (the least recently read go first).
REMEMBERED = 64
_PARSED: OrderedDict[bytes, bytes] = OrderedDict()     # SHA-256 -> the table, pickled


def load_toml(path: Path, error: type[Exception]) -> dict[str, Any]:
    """Parse ``path`` (a regular file of at most :data:`MAX_TOML_BYTES`); raise ``error``
    naming the file (and line) on any problem. Bytes parsed before are not parsed again
    (see the module docstring)."""
    data = bounded.read_file(path, MAX_TOML_BYTES, error, "TOML file")
    key = hashlib.sha256(data).digest()
    if key in _PARSED:
        _PARSED.move_to_end(key)
        return pickle.loads(_PARSED[key])
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{path}: cannot read it ({exc}); expected UTF-8 text") from None
    table = loads_toml(text, str(path), error)
    _PARSED[key] = pickle.dumps(table, protocol=pickle.HIGHEST_PROTOCOL)
    while len(_PARSED) > REMEMBERED:
        _PARSED.popitem(last=False)
    return table


def loads_toml(text: str, source: str, error: type[Exception]) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{source}: not valid TOML: {exc}") from None


def locate_toml(name_or_path: str | Path, folder: Path, kind: str,
                error: type[Exception]) -> Path:
    """A bundled ``kind`` ("scenario", "sweep") by name from ``folder``, or a TOML file.

    A bare name (no suffix, no folder part, no such file here) is a bundled one; anything
    else is a path, which must be a file.
    """
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.is_file() or len(path.parts) > 1:
        if not path.is_file():
            raise error(f"{path}: no such {kind} file")
        return path.resolve()
    bundled = folder / f"{name_or_path}.toml"
    if not bundled.is_file():
        names = sorted(p.stem for p in folder.glob("*.toml"))
        raise error(f"no bundled {kind} {str(name_or_path)!r} and no such file; "
                    f"bundled: {', '.join(names) or 'none'}")
    return bundled


def parse_value(text: str) -> Any:
    """A command-line value: TOML syntax (``30``, ``[1, 2]``, ``true``, ``"x"``), else the
    bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def dumps_toml(data: dict[str, Any]) -> str:
    return tomli_w.dumps(data)
