"""Reading untrusted files within bounds: at most so many bytes, XML elements and levels.

:func:`read_file` opens only a regular file (a device such as ``/dev/zero``, a FIFO or a
folder is refused before anything is read, without blocking) and reads at most one byte
more than the bound, so a file too large is refused without being read whole.
:func:`parse_xml` parses with defusedxml's expat parser (no DTD, so no entity is declared,
expanded or fetched) into an ElementTree, counting elements and nesting as it goes and
stopping at the first bound crossed.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from xml.etree.ElementTree import Element, ParseError, TreeBuilder

from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

_FEED = 1 << 16


def read_file(path: Path | str, max_bytes: int, error: type[Exception],
              what: str = "file") -> bytes:
    """The bytes of the regular file ``path`` (at most ``max_bytes``), or ``error`` saying
    why not: missing, unreadable, not a regular file, or larger than the bound."""
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_NOCTTY", 0))
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except OSError as exc:
        raise error(f"{path}: file: cannot read it ({exc.strerror or exc}); expected a "
                    f"readable {what}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = ("a folder" if stat.S_ISDIR(info.st_mode) else
                    "not a regular file (a device, FIFO or socket is never read)")
            raise error(f"{path}: file: {kind}; expected a {what}")
        if info.st_size > max_bytes:
            raise error(f"{path}: file: {info.st_size} bytes; expected at most {max_bytes}")
        chunks, total = [], 0
        while total <= max_bytes:
            chunk = os.read(fd, min(1 << 20, max_bytes + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise error(f"{path}: cannot read it ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if total > max_bytes:
        raise error(f"{path}: file: more than {max_bytes} bytes; expected at most {max_bytes}")
    return b"".join(chunks)


class _Bound(Exception):
    pass


class _CountingBuilder(TreeBuilder):
    def __init__(self, max_elements: int, max_depth: int):
        super().__init__()
        self.max_elements, self.max_depth = max_elements, max_depth
        self.elements = self.depth = 0

    def start(self, tag, attrs):
        self.elements += 1
        self.depth += 1
        if self.elements > self.max_elements:
            raise _Bound(f"more than {self.max_elements} elements; the limit is "
                         f"{self.max_elements}")
        if self.depth > self.max_depth:
            raise _Bound(f"elements nested more than {self.max_depth} deep; the limit is "
                         f"{self.max_depth}")
        return super().start(tag, attrs)

    def end(self, tag):
        self.depth -= 1
        return super().end(tag)


def parse_xml(data: bytes, source: str, error: type[Exception], *, max_elements: int,
              max_depth: int) -> Element:
    """The root element of ``data``, or ``error`` naming ``source`` and the problem."""
    builder = _CountingBuilder(max_elements, max_depth)
    parser = DefusedXMLParser(target=builder, forbid_dtd=True, forbid_entities=True,
                              forbid_external=True)
    try:
        for start in range(0, len(data), _FEED):
            parser.feed(data[start:start + _FEED])
        return parser.close()
    except DefusedXmlException as exc:
        raise error(f"{source}: XML: refused ({type(exc).__name__}); expected plain XML "
                    "without a DOCTYPE, entities or external references") from None
    except _Bound as exc:
        raise error(f"{source}: XML: {exc}") from None
    except ParseError as exc:
        raise error(f"{source}: XML: not well-formed ({exc})") from None
