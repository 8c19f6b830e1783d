"""fmpy's validation of an FMU (``fmpy.validation.validate_fmu``: the XML schema, variable
names, model structure, start values, units), for the tests that hold every FMU robocosim
builds to it.

An archive that passed is remembered by the SHA-256 of its bytes and fmpy's version, in the
tests' cache (tests/conftest.py): the same bytes validated by the same fmpy pass again, so a
second session does not parse them again (fmpy's check of structured variable names parses
each name with a general grammar, about half a second per FMU). An FMU that fails is never
remembered: its problems are computed every time.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import os
from pathlib import Path

from robocosim.cachedir import CACHE_VARIABLE


def _marker(path: Path) -> Path:
    digest = hashlib.sha256(importlib.metadata.version("fmpy").encode() + b"\0")
    digest.update(Path(path).read_bytes())
    return Path(os.environ[CACHE_VARIABLE]) / "fmpy-validation" / digest.hexdigest()


def validate_fmu(path) -> list[str]:
    """fmpy's problems with the FMU at ``path`` ([] when it passes)."""
    from fmpy.validation import validate_fmu as fmpy_validate

    marker = _marker(path)
    if marker.is_file():
        return []
    problems = list(fmpy_validate(str(path)))
    if not problems:
        marker.parent.mkdir(parents=True, exist_ok=True)
        temporary = marker.with_name(f".{marker.name}.{os.getpid()}")
        temporary.write_text(f"{path}\n")
        os.replace(temporary, marker)
    return problems
