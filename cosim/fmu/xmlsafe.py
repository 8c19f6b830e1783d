"""Checking an FMU's modelDescription.xml before fmpy parses it (docs/untrusted-fmus.md).

The XML is untrusted input. It is read from the archive through
:func:`cosim.fmu.zipsafe.read_member` (at most :data:`MAX_XML_BYTES`), then parsed once by
defusedxml's expat parser with no DTD allowed (so no entity of any kind is declared,
expanded or fetched) into a target that only counts: elements (at most
:data:`MAX_ELEMENTS`), nesting (at most :data:`MAX_DEPTH`) and the children of
``<ModelVariables>`` (at most :data:`MAX_VARIABLES`). The parse stops at the first bound
crossed, and its memory does not grow with the document. Only then does fmpy read the same
bytes, handed to it in memory, never the file again.

The counts are taken in expat's own element handlers (no tree, no name mangling on the way),
and the SHA-256 of the last documents that passed is remembered in the process, so a
description read again (a sweep's members, the attempts of scenario init) is not parsed again.
"""

from __future__ import annotations

import hashlib
import io
import zipfile
from collections import OrderedDict
from xml.etree.ElementTree import ParseError

from defusedxml import DefusedXmlException, DTDForbidden
from defusedxml.ElementTree import DefusedXMLParser

from robocosim.errors import FmuOpenError

NAME = "modelDescription.xml"
MAX_XML_BYTES = 32 << 20          # 32 MiB
MAX_VARIABLES = 100_000
MAX_ELEMENTS = 1_000_000
MAX_DEPTH = 32
_FEED = 1 << 16
#: How many digests of documents that passed are remembered.
_PASSED_KEPT = 256
_passed: OrderedDict[bytes, None] = OrderedDict()


class _Bound(Exception):
    """A bound was crossed while parsing (the message says which)."""


class _Counter:
    """An ElementTree parser target that keeps counts, not a tree."""

    def __init__(self):
        self.path: list[str] = []
        self.elements = self.variables = 0

    def start(self, tag, attrib):
        self.elements += 1
        if self.path and self.path[-1] == "ModelVariables":
            self.variables += 1
            if self.variables > MAX_VARIABLES:
                raise _Bound(f"declares more than {MAX_VARIABLES} model variables; the limit "
                             f"is {MAX_VARIABLES}")
        if self.elements > MAX_ELEMENTS:
            raise _Bound(f"has more than {MAX_ELEMENTS} elements; the limit is {MAX_ELEMENTS}")
        self.path.append(tag)
        if len(self.path) > MAX_DEPTH:
            raise _Bound(f"nests elements more than {MAX_DEPTH} deep; the limit is {MAX_DEPTH}")

    def end(self, tag):
        self.path.pop()

    def data(self, data):
        pass

    def close(self):
        return None


def check(xml: bytes, fmu: str) -> None:
    """Parse ``xml`` safely within the bounds, or raise :class:`FmuOpenError` saying why."""
    digest = hashlib.sha256(xml).digest()
    if digest in _passed:
        _passed.move_to_end(digest)
        return
    _parse(xml, fmu)
    _passed[digest] = None
    if len(_passed) > _PASSED_KEPT:
        _passed.popitem(last=False)


def _parse(xml: bytes, fmu: str) -> None:
    counter = _Counter()
    parser = DefusedXMLParser(target=counter, forbid_dtd=True, forbid_entities=True,
                              forbid_external=True)
    expat = parser.parser           # defusedxml's handlers stay; the counts need no tree
    expat.StartElementHandler, expat.EndElementHandler = counter.start, counter.end
    expat.CharacterDataHandler = None
    try:
        for start in range(0, len(xml), _FEED):
            parser.feed(xml[start:start + _FEED])
        parser.close()
    except DTDForbidden as exc:
        where = ", ".join([exc.name] + [f"{k} {v!r}" for k, v in (
            ("system", exc.sysid), ("public", exc.pubid)) if v])
        raise FmuOpenError(f"{NAME} has a DOCTYPE ({where}); expected none: robocosim refuses "
                           f"DTDs, so that no entity is expanded and nothing is fetched",
                           fmu=fmu) from None
    except DefusedXmlException as exc:      # entities outside a DTD cannot occur; kept safe
        raise FmuOpenError(f"{NAME} declares an entity ({exc}); expected none",
                           fmu=fmu) from None
    except _Bound as exc:
        raise FmuOpenError(f"{NAME} {exc}", fmu=fmu) from None
    except ParseError as exc:
        raise FmuOpenError(f"{NAME} is not well-formed XML ({exc})", fmu=fmu) from None


def as_archive(xml: bytes) -> io.BytesIO:
    """An in-memory zip holding only ``xml`` as modelDescription.xml (for fmpy's readers)."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_STORED) as archive:
        archive.writestr(NAME, xml)
    buffer.seek(0)
    return buffer
