"""Reading an FMU's zip archive without trusting it (docs/untrusted-fmus.md).

Before any member is decompressed, the archive's own declarations are checked against
fixed bounds: at most :data:`MAX_ENTRIES` entries and a central directory of at most
:data:`MAX_DIRECTORY_BYTES` (read from the end record, before the standard library parses
the directory), no ZIP64, no encryption, only the stored and deflate methods, member names
that stay inside the archive, at most :data:`MAX_TOTAL_BYTES` declared in all, and no member
over :data:`RATIO_FLOOR` bytes that declares more than :data:`MAX_RATIO` times its
compressed size. Then every member is inflated here, in bounded chunks
(:func:`inflate`), refusing one that expands beyond its declared size or whose CRC differs:
so that what a header says bounds what is written.
"""

from __future__ import annotations

import copy
import stat
import struct
import zipfile
import zlib
from pathlib import Path, PurePosixPath
from typing import Callable

from robocosim.errors import FmuOpenError

MAX_ENTRIES = 10_000
MAX_DIRECTORY_BYTES = 16 << 20        # 16 MiB of central directory
MAX_TOTAL_BYTES = 1 << 30             # 1 GiB declared uncompressed, all members together
MAX_RATIO = 100                       # declared / compressed size of one member ...
RATIO_FLOOR = 8 << 20                 # ... when it declares more than 8 MiB
CHUNK = 1 << 20
#: A name no member may have: extraction folders keep their owner's pid in it.
RESERVED = ".robocosim-owner"
_END = struct.Struct("<4s4H2LH")      # end of central directory record
_METHODS = {zipfile.ZIP_STORED: "stored", zipfile.ZIP_DEFLATED: "deflate"}


def _end_record(path: Path) -> tuple[int, int] | None:
    """(entries, central directory size) from the archive's end record, or None."""
    with open(path, "rb") as fh:
        size = fh.seek(0, 2)
        fh.seek(max(0, size - _END.size - 0xFFFF))
        tail = fh.read()
    at = tail.rfind(b"PK\x05\x06")
    if at < 0 or len(tail) - at < _END.size:
        return None
    _, _, _, _, entries, directory, offset, _ = _END.unpack_from(tail, at)
    if entries == 0xFFFF or directory == 0xFFFFFFFF or offset == 0xFFFFFFFF:
        raise FmuOpenError("the archive uses ZIP64 (more than 65,535 entries or 4 GiB); "
                           f"expected at most {MAX_ENTRIES} entries and "
                           f"{MAX_TOTAL_BYTES} bytes", fmu=path.name)
    return entries, directory


def open_archive(path: Path) -> zipfile.ZipFile:
    """The archive at ``path``, its declarations checked (see the module docstring).

    Raises
    ------
    FmuOpenError
        Missing, not a zip, or beyond a bound (the message states it).
    """
    if not path.is_file():
        raise FmuOpenError("no such file (expected an .fmu archive)", fmu=str(path))
    try:
        end = _end_record(path)
        if end is not None:
            _check_counts(*end, path.name)
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise FmuOpenError(f"not a readable zip archive ({exc}); expected an FMU (a zip with "
                           f"modelDescription.xml)", fmu=path.name) from None
    try:
        check_members(archive, path.name)
    except BaseException:
        archive.close()
        raise
    return archive


def _check_counts(entries: int, directory: int, fmu: str) -> None:
    if entries > MAX_ENTRIES:
        raise FmuOpenError(f"the archive has {entries} entries; the limit is {MAX_ENTRIES}",
                           fmu=fmu)
    if directory > MAX_DIRECTORY_BYTES:
        raise FmuOpenError(f"the archive's central directory is {directory} bytes; the limit "
                           f"is {MAX_DIRECTORY_BYTES} bytes", fmu=fmu)


def unsafe_member(info: zipfile.ZipInfo) -> str | None:
    """Why extracting ``info`` could write outside the target folder, or None."""
    name = info.filename.replace("\\", "/")
    pure = PurePosixPath(name)
    if pure.is_absolute() or (len(name) > 1 and name[1] == ":"):
        return "is an absolute path"
    if ".." in pure.parts:
        return "climbs out of the archive with '..'"
    if stat.S_ISLNK(info.external_attr >> 16):
        return "is a symbolic link"
    if pure.parts[:1] == (RESERVED,):
        return "has a name robocosim reserves for its extraction folders"
    return None


def check_members(archive: zipfile.ZipFile, fmu: str) -> None:
    """Refuse unsafe names, encryption, unknown methods and declared sizes beyond bounds."""
    total = 0
    for member in archive.infolist():
        why = unsafe_member(member)
        if why:
            raise FmuOpenError(f"archive member {member.filename!r} {why}; refusing to open it",
                               fmu=fmu)
        if member.flag_bits & 0x1:
            raise FmuOpenError(f"archive member {member.filename!r} is encrypted; expected "
                               f"none", fmu=fmu)
        if member.compress_type not in _METHODS:
            raise FmuOpenError(f"archive member {member.filename!r} uses compression method "
                               f"{member.compress_type}; expected stored (0) or deflate (8)",
                               fmu=fmu)
        size, packed = member.file_size, member.compress_size
        if size > RATIO_FLOOR and size > MAX_RATIO * max(packed, 1):
            raise FmuOpenError(f"archive member {member.filename!r} declares {size} bytes from "
                               f"{packed} compressed (ratio {size // max(packed, 1)}); the "
                               f"limit is {MAX_RATIO} for members over {RATIO_FLOOR} bytes: "
                               f"refusing it as a zip bomb", fmu=fmu)
        total += size
    if total > MAX_TOTAL_BYTES:
        raise FmuOpenError(f"the archive's members declare {total} bytes uncompressed in all; "
                           f"the limit is {MAX_TOTAL_BYTES} bytes (1 GiB)", fmu=fmu)


def inflate(archive: zipfile.ZipFile, member: zipfile.ZipInfo, fmu: str,
            write: Callable[[bytes], object] | None = None) -> int:
    """Decompress ``member`` in chunks of at most :data:`CHUNK` bytes, passing each to
    ``write`` (None: only check); return its size.

    Raises
    ------
    FmuOpenError
        It expands beyond its declared size, ends early, or its CRC differs.
    """
    raw = copy.copy(member)                  # its compressed bytes, as they are stored
    raw.compress_type, raw.file_size, raw.CRC = zipfile.ZIP_STORED, member.compress_size, None
    inflater = (zlib.decompressobj(-15) if member.compress_type == zipfile.ZIP_DEFLATED
                else None)
    size = crc = 0
    try:
        with archive.open(raw) as src:
            for data in _chunks(src, inflater):
                size += len(data)
                if size > member.file_size:
                    raise FmuOpenError(f"archive member {member.filename!r} expands beyond its "
                                       f"declared size of {member.file_size} bytes; refusing "
                                       f"it", fmu=fmu)
                crc = zlib.crc32(data, crc)
                if write is not None:
                    write(data)
    except (zipfile.BadZipFile, zlib.error, OSError, EOFError) as exc:
        raise FmuOpenError(f"archive member {member.filename!r} is corrupt ({exc})",
                           fmu=fmu) from None
    if (inflater is not None and not inflater.eof) or size != member.file_size or (
            crc != member.CRC):
        raise FmuOpenError(f"archive member {member.filename!r} is corrupt (its data do not "
                           f"match its declared size and CRC)", fmu=fmu)
    return size


def _chunks(src, inflater):
    """The decompressed data of ``src`` (raw deflate, or stored when ``inflater`` is None)."""
    while True:
        packed = src.read(CHUNK)
        if not packed:
            return
        if inflater is None:
            yield packed
            continue
        data = inflater.decompress(packed, CHUNK)
        while data:
            yield data
            data = inflater.decompress(inflater.unconsumed_tail, CHUNK)
        if inflater.eof:
            return


def read_member(archive: zipfile.ZipFile, name: str, limit: int, fmu: str) -> bytes:
    """The content of the member ``name``, refused when it declares more than ``limit``."""
    member = archive.getinfo(name)
    if member.file_size > limit:
        raise FmuOpenError(f"{name} is {member.file_size} bytes uncompressed; the limit is "
                           f"{limit} bytes ({limit >> 20} MiB)", fmu=fmu)
    parts: list[bytes] = []
    inflate(archive, member, fmu, parts.append)
    return b"".join(parts)
