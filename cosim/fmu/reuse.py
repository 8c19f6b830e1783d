"""Opening the same FMUs many times in a row (a sweep's members): inside :func:`scope`, each
archive is read and checked once per content, and one that robocosim built is unpacked once.

Outside a scope every plant reads, checks and unpacks its archive, and removes its folder
when it is closed. A summary sweep runs a batch of members inside one scope
(cosim.sweep.summary), where those steps would repeat some ten milliseconds of the same work
for every member. Everything is keyed by the SHA-256 of the archive's bytes, taken again
for every plant, so that a changed FMU is read anew:

- :func:`cosim.fmu.read_info` hashes the file and gives back the description read earlier
  from the same bytes (with this path); or it reads the archive, and keeps what it read
  when the file's SHA-256 after the read is the one before it.
- An archive whose SHA-256 is in the build record (:mod:`fmus.registry`: robocosim built
  these very bytes) is unpacked once per scope into a private folder, which is checked
  against that SHA-256 once unpacked; its plants run from that folder, each loading the
  binary anew (a binary's global variables start afresh for every plant, as outside a
  scope). Any other FMU is unpacked for each plant, as outside a scope: its binary might
  write into its folder.

Leaving the scope removes the folders: every plant opened inside it must be closed inside
it. Plants of one archive open at the same time inside a scope share one loaded copy of its
binary (a sweep's members run one after the other). A scope belongs to the thread that
opened it.
"""

from __future__ import annotations

import contextlib
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

from cosim.fmu import scratch

_LOCAL = threading.local()


@dataclass(eq=False)
class Scope:
    """What the plants of one scope share, by the archive's SHA-256 (hex)."""

    infos: dict[str, object] = field(default_factory=dict)      # -> FmuInfo
    folders: dict[str, Path] = field(default_factory=dict)      # -> its unpacked folder

    def close(self) -> None:
        """Forget the descriptions and remove the folders."""
        for folder in self.folders.values():
            scratch.remove(folder)
        self.folders.clear()
        self.infos.clear()


def current() -> Scope | None:
    """The scope open in this thread, if any."""
    return getattr(_LOCAL, "scope", None)


@contextlib.contextmanager
def scope() -> Iterator[Scope]:
    """Share archives between the plants opened inside (see the module docstring); a scope
    opened inside another one is that one."""
    outer = current()
    if outer is not None:
        yield outer
        return
    _LOCAL.scope = inner = Scope()
    try:
        yield inner
    finally:
        _LOCAL.scope = None
        inner.close()
