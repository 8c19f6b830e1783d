"""The service's datagrams: the documented layout, and every kind of malformed request named."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from cosim.service import packets

Y = np.arange(8) * 0.5


def test_a_request_has_the_documented_little_endian_layout():
    data = packets.request(7, 0.125, Y)
    assert len(data) == packets.request_size(8) == 88
    magic, version, kind, seq, t, *y = struct.unpack("<4sHHQd8d", data)
    assert (magic, version, kind, seq, t) == (b"RCSV", 1, 1, 7, 0.125)
    assert y == Y.tolist()
    assert packets.problem(data, len(data), 8) is None
    seq, t, y = packets.read_request(data, 8)
    assert (seq, t) == (7, 0.125) and np.array_equal(y, Y)


def test_a_reply_has_the_documented_layout_and_reads_back():
    reply = packets.Reply(2)
    data = bytes(reply.fill(2**63 + 5, [1.5, -2.25], 16))
    assert len(data) == packets.reply_size(2) == 36
    assert struct.unpack("<4sHHQ2di", data) == (b"RCSV", 1, 2, 2**63 + 5, 1.5, -2.25, 16)
    seq, u, status = packets.read_reply(data, 2)
    assert seq == 2**63 + 5 and u.tolist() == [1.5, -2.25] and status == 16


def _edit(offset: int, fmt: str, value) -> bytes:
    data = bytearray(packets.request(1, 0.0, Y))
    struct.pack_into(fmt, data, offset, value)
    return bytes(data)


@pytest.mark.parametrize("data, reason", [
    (b"", "size"),
    (b"RCSV", "size"),
    (packets.request(1, 0.0, Y)[:-1], "size"),
    (packets.request(1, 0.0, Y) + b"\0", "size"),
    (packets.request(1, 0.0, np.zeros(9)), "size"),
    (_edit(0, "<4s", b"RCSX"), "magic"),
    (_edit(4, "<H", 2), "version"),
    (_edit(4, "<H", 0), "version"),
    (_edit(6, "<H", 2), "kind"),
    (_edit(16, "<d", float("nan")), "non_finite"),
    (_edit(16, "<d", float("inf")), "non_finite"),
    (_edit(24 + 8 * 3, "<d", float("-inf")), "non_finite"),
    (_edit(24 + 8 * 7, "<d", float("nan")), "non_finite"),
])
def test_each_malformed_request_is_named(data, reason):
    buffer = bytearray(65536)
    buffer[:len(data)] = data
    assert packets.problem(buffer, len(data), 8) == reason
    assert reason in packets.REASONS


@pytest.mark.parametrize("data", [b"", b"RCSV" * 9, packets.request(1, 0.0, Y)[:36]])
def test_something_that_is_not_a_reply_is_refused(data):
    with pytest.raises(ValueError):
        packets.read_reply(data, 2)
