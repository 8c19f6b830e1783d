"""A corpus of hostile FMUs, made by the tests from the bundled plant: XML that expands,
reads local files, points at the network or declares a million variables; archives that
expand to gigabytes, or whose members expand beyond their declared size.

Zip archives are written here by hand (:func:`write_zip`), since the crafted ones lie in
their headers in ways the standard library's writer cannot.
"""

from __future__ import annotations

import struct
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

MiB = 1 << 20
#: The secret an external entity tries to read (it must never show up anywhere).
SECRET = "the content of a local file that no FMU may read"
#: Where the remote DTD points: the discard port of this machine, never another address.
REMOTE = "http://127.0.0.1:9/"


@dataclass(frozen=True)
class Member:
    """One archive member as it is written: name, raw deflate data and what the headers say."""

    name: str
    data: bytes          # raw deflate stream (method 8) or the bytes themselves (method 0)
    crc: int
    size: int            # the declared uncompressed size
    method: int = zipfile.ZIP_DEFLATED
    comment: bytes = b""  # in its central directory entry only


def deflated(name: str, content: bytes) -> Member:
    """An honest member."""
    c = zlib.compressobj(6, zlib.DEFLATED, -15)
    return Member(name, c.compress(content) + c.flush(), zlib.crc32(content), len(content))


def zeros(name: str, mib: int, declared_mib: int | None = None) -> Member:
    """``mib`` MiB of zeros, deflated (about 1 kB per MiB), declared as ``declared_mib``
    MiB (default: the truth) with the CRC of what was declared."""
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = c.compress(bytes(MiB)) + c.flush(zlib.Z_FULL_FLUSH)   # the same bytes each MiB
    declared = mib if declared_mib is None else declared_mib
    crc, chunk = 0, bytes(MiB)
    for _ in range(declared):
        crc = zlib.crc32(chunk, crc)
    return Member(name, block * mib + c.flush(), crc, declared * MiB)


def write_zip(target: Path, members: list[Member]) -> Path:
    """A zip archive of ``members`` exactly as given (no data descriptors, no ZIP64)."""
    body, central = bytearray(), bytearray()
    for m in members:
        name = m.name.encode()
        fields = (20, 0, m.method, 0, 0x21, m.crc, len(m.data), m.size, len(name))
        central += struct.pack("<4s6H3L5H2L", b"PK\x01\x02", 20, *fields, 0, len(m.comment),
                               0, 0, 0, len(body)) + name + m.comment
        body += struct.pack("<4s5H3L2H", b"PK\x03\x04", *fields, 0) + name + m.data
    end = struct.pack("<4s4H2LH", b"PK\x05\x06", 0, 0, len(members), len(members),
                      len(central), len(body), 0)
    target.write_bytes(bytes(body + central + end))
    return target


def members_of(fmu: Path, replace: dict[str, bytes] | None = None) -> list[Member]:
    """The members of an honest archive, re-deflated, with some contents replaced."""
    replace = replace or {}
    with zipfile.ZipFile(fmu) as archive:
        return [deflated(n, replace.get(n, archive.read(n))) for n in archive.namelist()]


def model_description(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as archive:
        return archive.read("modelDescription.xml").decode()


def with_doctype(xml: str, doctype: str, reference: str | None = None) -> bytes:
    """``xml`` with ``doctype`` after its declaration and ``reference`` as the model's
    description (where a parser that resolves entities expands it)."""
    head, sep, rest = xml.partition("?>\n")
    assert sep, "expected an XML declaration"
    if reference is not None:
        start = rest.index('description="') + len('description="')
        rest = rest[:start] + reference + rest[rest.index('"', start):]
    return (head + sep + doctype + "\n" + rest).encode()


def billion_laughs(xml: str) -> bytes:
    """Ten levels of ten entities each: 10^9 'lol's (3 GB) from a few hundred bytes."""
    levels = ['<!ENTITY lol0 "lol">'] + [
        f'<!ENTITY lol{i} "{f"&lol{i - 1};" * 10}">' for i in range(1, 10)]
    return with_doctype(xml, "<!DOCTYPE fmiModelDescription [\n" + "\n".join(levels) + "\n]>",
                        "&lol9;")


def external_entity(xml: str, secret: Path) -> bytes:
    """An entity whose value is the content of the local file ``secret`` (XXE)."""
    return with_doctype(xml, f'<!DOCTYPE fmiModelDescription [\n<!ENTITY xxe SYSTEM '
                             f'"file://{secret}">\n]>', "&xxe;")


def remote_dtd(xml: str, url: str) -> bytes:
    """A DOCTYPE whose external subset (and a parameter entity) point at ``url``."""
    return with_doctype(xml, f'<!DOCTYPE fmiModelDescription SYSTEM "{url}" [\n<!ENTITY % '
                             f'remote SYSTEM "{url}entities">\n%remote;\n]>')


def many_variables(xml: str, count: int) -> bytes:
    """``xml`` with ``count`` more scalar variables (local Reals) at the end of
    ModelVariables (so that the indices ModelStructure uses stay right)."""
    end = xml.index("</ModelVariables>")
    extra = "".join(f'<ScalarVariable name="v{i}" valueReference="{100000 + i}" '
                    f'causality="local"><Real/></ScalarVariable>' for i in range(count))
    return (xml[:end] + extra + xml[end:]).encode()


def corpus(good: Path, out: Path) -> dict[str, Path]:
    """The hostile FMUs, made from the honest FMU ``good`` into ``out``: ``laughs``
    (entity-expansion bomb), ``xxe`` (an entity reading a local file), ``remote_dtd`` (a
    DOCTYPE at :data:`REMOTE`), ``million`` (10^6 variables), ``crowded`` (100,001 variables:
    under the size bound, over the count), ``bomb`` (2 GiB of zeros in 2 MB), ``spread``
    (130 members of 8 MiB of zeros: over the total only), ``liar`` (a member declared as
    1 MiB that expands to 64 MiB), ``entries`` (10,001 more members)."""
    secret = out / "secret.txt"
    secret.write_text(SECRET + "\n")
    xml = model_description(good)
    fmus = {}
    for name, text in (("laughs", billion_laughs(xml)), ("xxe", external_entity(xml, secret)),
                       ("remote_dtd", remote_dtd(xml, REMOTE)),
                       ("million", many_variables(xml, 10**6)),
                       ("crowded", many_variables(xml, 100_001))):
        fmus[name] = write_zip(out / f"{name}.fmu",
                               members_of(good, {"modelDescription.xml": text}))
    honest = members_of(good)
    fmus["bomb"] = write_zip(out / "bomb.fmu", honest + [zeros("resources/zeros.bin", 2048)])
    fmus["spread"] = write_zip(out / "spread.fmu", honest + [
        zeros(f"resources/part{i}.bin", 8) for i in range(130)])
    fmus["liar"] = write_zip(out / "liar.fmu", honest + [
        zeros("resources/liar.bin", 64, declared_mib=1)])
    fmus["entries"] = write_zip(out / "entries.fmu", honest + [
        deflated(f"resources/{i}.txt", b"x") for i in range(10_001)])
    return fmus
