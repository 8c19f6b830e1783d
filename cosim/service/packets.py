"""The controller service's datagrams (docs/serve.md), little-endian, sizes from the scenario.

    request  (client -> service), 24 + 8 n_y bytes
      0   4 bytes   magic b"RCSV"
      4   uint16    version (1)
      6   uint16    kind (1: measurement)
      8   uint64    sequence number
      16  float64   t (s)
      24  float64   y[n_y] = [q (n), qd (n), x (m), xd (m)], SI

    reply    (service -> client), 20 + 8 n_u bytes
      0   4 bytes   magic b"RCSV"
      4   uint16    version (1)
      6   uint16    kind (2: command)
      8   uint64    sequence number (the request's)
      16  float64   u[n_u]: tau (N.m, N) or qd_cmd (rad/s, m/s) for [t, t + h]
      16 + 8 n_u    int32 status

A request of another size, magic, version or kind, or with a non-finite t or y, is
malformed: :func:`problem` names which, and the service counts and drops it.
"""

from __future__ import annotations

import math
import struct

import numpy as np

MAGIC = b"RCSV"
VERSION = 1
MEASUREMENT, COMMAND = 1, 2
HEADER = struct.Struct("<4sHHQ")
TIME = struct.Struct("<d")
STATUS = struct.Struct("<i")

#: Reply status codes beyond the record's (0 ok; 1-6 a step the law or a limit refused,
#: :data:`cosim.master.cycle.STATUS_NAMES`, after which the session is over).
SILENCE = 16
STATUS_TEXT = {SILENCE: "no request for longer than serve.timeout_s: the held or zero "
                        "command of serve.on_silence"}

#: Why a request is dropped, in the order they are checked.
REASONS = ("size", "magic", "version", "kind", "non_finite")


def request_size(n_y: int) -> int:
    return HEADER.size + TIME.size + 8 * n_y


def reply_size(n_u: int) -> int:
    return HEADER.size + 8 * n_u + STATUS.size


class Requests:
    """Reading the requests of a service whose y has ``n_y`` entries."""

    def __init__(self, n_y: int):
        self.n_y, self.size = n_y, request_size(n_y)
        self.layout = struct.Struct(f"<4sHHQ{n_y + 1}d")

    def read(self, data, nbytes: int) -> tuple[str | None, int, float, tuple]:
        """(why it is malformed or None, sequence number, t, y) of ``data[:nbytes]``."""
        if nbytes != self.size:
            return "size", 0, 0.0, ()
        magic, version, kind, seq, t, *y = self.layout.unpack_from(data)
        if magic != MAGIC:
            return "magic", seq, t, ()
        if version != VERSION:
            return "version", seq, t, ()
        if kind != MEASUREMENT:
            return "kind", seq, t, ()
        if not (math.isfinite(t) and all(map(math.isfinite, y))):
            return "non_finite", seq, t, ()
        return None, seq, t, y


def problem(data, nbytes: int, n_y: int) -> str | None:
    """Why the request in ``data[:nbytes]`` is malformed (one of :data:`REASONS`), or None."""
    return Requests(n_y).read(data, nbytes)[0]


def read_request(data, n_y: int) -> tuple[int, float, np.ndarray]:
    """(sequence number, t, y) of a well-formed request."""
    _, seq, t, y = Requests(n_y).read(data, request_size(n_y))
    return seq, t, np.array(y)


def request(seq: int, t: float, y) -> bytes:
    """A request datagram (the client's side; tests and the docs' example client)."""
    y = np.asarray(y, dtype="<f8")
    return HEADER.pack(MAGIC, VERSION, MEASUREMENT, seq) + TIME.pack(t) + y.tobytes()


class Reply:
    """One reply datagram in a buffer of its own, written in place."""

    def __init__(self, n_u: int):
        self.n_u = n_u
        self.buffer = bytearray(reply_size(n_u))
        HEADER.pack_into(self.buffer, 0, MAGIC, VERSION, COMMAND, 0)
        self.u = np.frombuffer(self.buffer, "<f8", n_u, HEADER.size)

    def fill(self, seq: int, u, status: int) -> bytearray:
        HEADER.pack_into(self.buffer, 0, MAGIC, VERSION, COMMAND, seq)
        self.u[:] = u
        STATUS.pack_into(self.buffer, HEADER.size + 8 * self.n_u, status)
        return self.buffer


def read_reply(data, n_u: int) -> tuple[int, np.ndarray, int]:
    """(sequence number, u, status) of a reply datagram; ValueError if it is not one."""
    if len(data) != reply_size(n_u):
        raise ValueError(f"expected a reply of {reply_size(n_u)} bytes, got {len(data)}")
    magic, version, kind, seq = HEADER.unpack_from(data)
    if (magic, version, kind) != (MAGIC, VERSION, COMMAND):
        raise ValueError(f"not a reply: magic {magic!r}, version {version}, kind {kind}")
    u = np.frombuffer(data, "<f8", n_u, HEADER.size).copy()
    (status,) = STATUS.unpack_from(data, HEADER.size + 8 * n_u)
    return seq, u, status
