"""HOST:PORT of the controller service, checked, and its UDP socket."""

from __future__ import annotations

import errno
import ipaddress
import socket

from robocosim.errors import ServiceError

#: What a bind error means, by errno.
BIND_ERRORS = {
    errno.EADDRINUSE: "the address is in use (another process is bound to it); choose another "
                      "port, or 0 for a free one",
    errno.EACCES: "this process may not bind it (ports below 1024 need privileges)",
    errno.EADDRNOTAVAIL: "it is not an address of this machine",
}


def parse(text: str, label: str = "--udp") -> tuple[str, int]:
    """(IPv4 address, port) of ``text`` = HOST:PORT; HOST an IPv4 address or localhost, PORT
    0 (any free one) to 65535."""
    host, sep, port = str(text).rpartition(":")
    if not sep or not host:
        raise ServiceError(f"{label} {text}: expected HOST:PORT, e.g. 127.0.0.1:9000")
    if host == "localhost":
        host = "127.0.0.1"
    try:
        host = str(ipaddress.IPv4Address(host))
    except ValueError:
        raise ServiceError(f"{label} {text}: expected an IPv4 address or localhost as HOST, "
                           f"got {host!r}") from None
    if not (port.isascii() and port.isdigit() and int(port) <= 65535):
        raise ServiceError(f"{label} {text}: expected a PORT from 0 to 65535, got {port!r}")
    return host, int(port)


def bind(host: str, port: int, label: str = "--udp") -> socket.socket:
    """A UDP socket bound to (host, port)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        why = BIND_ERRORS.get(exc.errno, exc.strerror or str(exc))
        raise ServiceError(f"{label} {host}:{port}: cannot bind: {why}") from None
    return sock
