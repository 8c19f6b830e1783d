"""Every bound on an untrusted archive (cosim/fmu/zipsafe.py) and on its modelDescription.xml
(cosim/fmu/xmlsafe.py) at exactly its value, accepted, and one past it, refused with the
limit in the message (docs/untrusted-fmus.md).

The archives are written by hand (:func:`tests.cosim.fmu.hostile.write_zip`) and declare
sizes they do not hold: the bounds on declarations are checked before anything is inflated,
so a gibibyte is declared in a few kilobytes."""

from __future__ import annotations

import os
import re
import zipfile

import pytest

from cosim.fmu import xmlsafe, zipsafe
from robocosim.errors import FmuOpenError
from tests.cosim.fmu.hostile import Member, write_zip, zeros

MiB = 1 << 20
STORED = zipfile.ZIP_STORED
EDGES = pytest.mark.parametrize("past", [0, 1], ids=["at the limit", "one past"])


def declared(name: str, size: int, packed: bytes = b"") -> Member:
    """A member that declares ``size`` bytes and holds ``packed`` (never inflated here)."""
    return Member(name, packed, 0, size, STORED)


def opened_or_refused(path, past: int, message: str) -> list[zipfile.ZipInfo]:
    """The members of the archive at ``path`` when ``past`` is 0; else the refusal, checked."""
    if past:
        with pytest.raises(FmuOpenError, match=re.escape(message)):
            zipsafe.open_archive(path)
        return []
    with zipsafe.open_archive(path) as archive:
        return archive.infolist()


@EDGES
def test_an_archive_of_max_entries_opens_and_one_more_is_refused(past, tmp_path):
    count = zipsafe.MAX_ENTRIES + past
    path = write_zip(tmp_path / "entries.fmu", [declared(f"{i}", 0) for i in range(count)])
    members = opened_or_refused(path, past, f"the archive has {count} entries; the limit is "
                                            f"{zipsafe.MAX_ENTRIES}")
    assert len(members) == (0 if past else zipsafe.MAX_ENTRIES)


@EDGES
def test_a_central_directory_of_max_bytes_opens_and_one_more_byte_is_refused(past, tmp_path):
    # 256 entries of 65,536 bytes each: 46 of header, a 4-byte name, a 65,486-byte comment
    comment = bytes(65_486)
    members = [Member(f"c{i:03d}", b"", 0, 0, STORED, comment) for i in range(256)]
    members[-1] = Member("c255", b"", 0, 0, STORED, comment + bytes(past))
    assert 256 * (46 + 4 + len(comment)) == zipsafe.MAX_DIRECTORY_BYTES
    path = write_zip(tmp_path / "directory.fmu", members)
    found = opened_or_refused(path, past, f"the archive's central directory is "
                                          f"{zipsafe.MAX_DIRECTORY_BYTES + past} bytes; the "
                                          f"limit is {zipsafe.MAX_DIRECTORY_BYTES} bytes")
    assert len(found) == (0 if past else 256)


@EDGES
def test_members_declaring_a_gib_in_all_open_and_one_byte_more_is_refused(past, tmp_path):
    # 128 members of 8 MiB each (the largest any ratio is allowed for), and one of `past`
    parts = [declared(f"resources/part{i}.bin", zipsafe.RATIO_FLOOR) for i in range(128)]
    path = write_zip(tmp_path / "total.fmu", parts + [declared("resources/last.bin", past)])
    members = opened_or_refused(path, past, f"the archive's members declare "
                                            f"{zipsafe.MAX_TOTAL_BYTES + past} bytes "
                                            f"uncompressed in all; the limit is "
                                            f"{zipsafe.MAX_TOTAL_BYTES} bytes (1 GiB)")
    if not past:
        assert sum(m.file_size for m in members) == zipsafe.MAX_TOTAL_BYTES == 1 << 30


@pytest.mark.parametrize("size, packed, refused", [
    (zipsafe.MAX_RATIO * 100_000, 100_000, False),         # ratio 100 exactly, over 8 MiB
    (zipsafe.MAX_RATIO * 100_000 + 1, 100_000, True),      # one byte past the ratio
    (zipsafe.RATIO_FLOOR, 1, False),                       # any ratio at the floor itself
    (zipsafe.RATIO_FLOOR + 1, 1, True),                    # one byte past the floor
], ids=["ratio at the limit", "ratio one past", "size at the floor", "size one past"])
def test_a_members_ratio_is_refused_only_past_its_limit_and_floor(size, packed, refused,
                                                                   tmp_path):
    path = write_zip(tmp_path / "ratio.fmu", [declared("resources/r.bin", size,
                                                       bytes(packed))])
    members = opened_or_refused(path, refused, (
        f"archive member 'resources/r.bin' declares {size} bytes from {packed} compressed "
        f"(ratio {size // packed}); the limit is {zipsafe.MAX_RATIO} for members over "
        f"{zipsafe.RATIO_FLOOR} bytes: refusing it as a zip bomb"))
    assert [m.file_size for m in members] == ([] if refused else [size])


@EDGES
def test_a_model_description_of_max_bytes_is_read_and_one_byte_more_is_refused(past,
                                                                               tmp_path):
    limit = xmlsafe.MAX_XML_BYTES
    assert limit == 32 * MiB
    # at the limit: 32 MiB of zeros, deflated honestly (it is inflated); past it: a declaration
    member = zeros(xmlsafe.NAME, 32) if not past else declared(xmlsafe.NAME, limit + 1)
    path = write_zip(tmp_path / "xml.fmu", [member])
    with zipfile.ZipFile(path) as archive:
        if past:
            with pytest.raises(FmuOpenError, match=re.escape(
                    f"xml.fmu: modelDescription.xml is {limit + 1} bytes uncompressed; the "
                    f"limit is {limit} bytes (32 MiB)")):
                zipsafe.read_member(archive, xmlsafe.NAME, limit, "xml.fmu")
        else:
            assert zipsafe.read_member(archive, xmlsafe.NAME, limit, "xml.fmu") == bytes(limit)


def checked_or_refused(xml: bytes, past: int, message: str) -> None:
    if past:
        with pytest.raises(FmuOpenError, match=re.escape(f"x.fmu: modelDescription.xml "
                                                         f"{message}")):
            xmlsafe.check(xml, "x.fmu")
    else:
        assert xmlsafe.check(xml, "x.fmu") is None


@EDGES
def test_max_model_variables_pass_and_one_more_is_refused(past):
    count = xmlsafe.MAX_VARIABLES + past
    xml = (b"<fmiModelDescription><ModelVariables>" + b"<v/>" * count
           + b"</ModelVariables></fmiModelDescription>")
    checked_or_refused(xml, past, f"declares more than {xmlsafe.MAX_VARIABLES} model "
                                  f"variables; the limit is {xmlsafe.MAX_VARIABLES}")


@EDGES
def test_max_elements_pass_and_one_more_is_refused(past):
    count = xmlsafe.MAX_ELEMENTS + past              # the root and count - 1 children
    xml = b"<fmiModelDescription>" + b"<a/>" * (count - 1) + b"</fmiModelDescription>"
    checked_or_refused(xml, past, f"has more than {xmlsafe.MAX_ELEMENTS} elements; the "
                                  f"limit is {xmlsafe.MAX_ELEMENTS}")


@EDGES
def test_elements_nested_max_depth_deep_pass_and_one_deeper_is_refused(past):
    depth = xmlsafe.MAX_DEPTH + past                 # the root counts as one level
    xml = b"<a>" * depth + b"</a>" * depth
    checked_or_refused(xml, past, f"nests elements more than {xmlsafe.MAX_DEPTH} deep; the "
                                  f"limit is {xmlsafe.MAX_DEPTH}")


def test_a_description_that_passed_is_not_parsed_again_and_a_refused_one_always_is(
        monkeypatch):
    parsed = []
    real = xmlsafe._parse
    monkeypatch.setattr(xmlsafe, "_parse", lambda xml, fmu: (parsed.append(xml), real(xml, fmu)))
    good = b"<fmiModelDescription><ModelVariables/></fmiModelDescription>" + os.urandom(4).hex(
        ).encode().join([b"<!--", b"-->"])
    deep = b"<a>" * (xmlsafe.MAX_DEPTH + 1) + b"</a>" * (xmlsafe.MAX_DEPTH + 1)
    for _ in range(3):
        assert xmlsafe.check(good, "good.fmu") is None
        with pytest.raises(FmuOpenError, match="deep"):
            xmlsafe.check(deep, "deep.fmu")
    assert parsed.count(good) == 1 and parsed.count(deep) == 3
