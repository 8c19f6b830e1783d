"""Fixtures of the controller-service tests: robocosim's own runs of bundled scenarios, the
references a served or stepped controller must give to the bit."""

from __future__ import annotations

import pytest

from cosim import api

#: The measurement columns y = [q, qd, x, xd] of the planar arm's runs.
Y = ["q1", "q2", "qd1", "qd2", "x1", "x2", "xd1", "xd2"]


@pytest.fixture(scope="session")
def reference_runs(tmp_path_factory):
    """(scenario name, overrides) -> robocosim's run of it (no report)."""
    root, cache = tmp_path_factory.mktemp("reference-runs"), {}

    def get(name: str = "controller1", **overrides):
        key = (name, repr(sorted(overrides.items())))
        if key not in cache:
            folder = root / f"{name}-{len(cache)}"
            cache[key] = api.run(api.load_scenario(name, overrides), folder, report=False)
        return cache[key]
    return get


class Client:
    """A UDP client of the service on 127.0.0.1; every wait is bounded."""

    def __init__(self, address, n_u: int = 2):
        import socket

        self.address, self.n_u = address, n_u
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))

    def send(self, data: bytes) -> None:
        self.sock.sendto(data, self.address)

    def reply(self, timeout: float = 5.0):
        """(seq, u, status) of the next reply, or None after ``timeout`` seconds."""
        import socket

        from cosim.service import packets

        self.sock.settimeout(timeout)
        try:
            data = self.sock.recv(65536)
        except socket.timeout:
            return None
        return packets.read_reply(data, self.n_u)

    def ask(self, seq: int, t: float, y, timeout: float = 5.0):
        from cosim.service import packets

        self.send(packets.request(seq, t, y))
        return self.reply(timeout)

    def close(self) -> None:
        self.sock.close()


class Served:
    """``serve(scenario)`` on 127.0.0.1 (a free port) in a thread, for one session."""

    def __init__(self, scenario, out):
        import threading

        self.scenario, self.out = scenario, out
        self.ready = threading.Event()
        self.result = self.error = self.address = None
        self.thread = threading.Thread(target=self._serve, daemon=True)

    def _serve(self):
        from cosim.service import serve

        def on_ready(service):
            self.address = ("127.0.0.1", int(service.address.rsplit(":", 1)[1]))
            self.ready.set()
        try:
            self.result = serve(self.scenario, "127.0.0.1:0", self.out, on_ready=on_ready)
        except BaseException as exc:  # handed to the test
            self.error = exc
            self.ready.set()

    def __enter__(self):
        self.thread.start()
        assert self.ready.wait(120), "the service did not start"
        if self.error is not None:
            raise self.error
        self.client = Client(self.address)
        return self

    def finish(self, timeout: float = 30.0):
        """The session's result once it has ended (bounded wait)."""
        self.thread.join(timeout)
        assert not self.thread.is_alive(), "the session did not end"
        if self.error is not None:
            raise self.error
        return self.result

    def __exit__(self, *exc):
        self.client.close()
        self.thread.join(30.0)
