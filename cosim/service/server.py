"""The controller as a UDP service: one request, one reply and one recorded row per step.

A session starts with the first well-formed request; its sender is the session's client,
and a datagram from any other address is dropped. Each request whose sequence number is
above the last one answered is stepped (:class:`cosim.service.controller.Controller`) and
answered at once; a duplicate or older one is dropped, as is a malformed one
(:func:`cosim.service.packets.problem`); every drop is counted in metrics.json and noted
in service.log. After ``serve.timeout_s`` without a request the client gets one reply of
status 16 with the held last command or zeros (``serve.on_silence``); after
``serve.end_after_s`` the session ends as failed. It ends as ok with the request at the
scenario's end time (t >= t_0 + duration - h/2, or its steps + 1 rows), and as diverged when
the law refuses a step: that reply carries the status and a zero command.

A step is one unit against SIGINT and SIGTERM: a signal that comes while a request is being
stepped, answered and recorded is acted on once the row is kept, so every reply the client
got has its row in the folder.
"""

from __future__ import annotations

import signal
import socket
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from cosim.master import RunResult
from cosim.master import layout as cyc
from cosim.master.pacing import Fifo
from cosim.scenario import Scenario
from cosim.scenario import keys as scenario_keys
from cosim.scenario.resolve import origin_of
from cosim.service import address, packets
from cosim.service.controller import Controller
from cosim.service.session import Session
from robocosim.errors import ScenarioError

DATAGRAM = 65536


@dataclass(frozen=True)
class Options:
    """The [serve] table of a scenario, checked (:data:`cosim.scenario.keys.SERVE`)."""

    timeout_s: float
    on_silence: str
    end_after_s: float
    fifo_priority: int = 0

    @staticmethod
    def of(scenario: Scenario) -> "Options":
        table = {k.name: k.default for k in scenario_keys.SERVE}
        table.update(scenario.data.get("serve") or {})
        opts = Options(float(table["timeout_s"]), table["on_silence"],
                       float(table["end_after_s"]), int(table["fifo_priority"]))
        if not opts.end_after_s > opts.timeout_s:
            where = origin_of(scenario, ("serve.end_after_s", "serve.timeout_s"))
            raise ScenarioError(f"{where}: serve.end_after_s: expected more than "
                                f"serve.timeout_s = {opts.timeout_s:g} s, got "
                                f"{opts.end_after_s:g} s")
        return opts


class Service:
    """One session of the controller of ``scenario`` on the bound socket ``sock``."""

    def __init__(self, scenario: Scenario, ctrl: Controller, sock: socket.socket, out: Path):
        self.sc, self.ctrl, self.sock = scenario, ctrl, sock
        self.opts = Options.of(scenario)
        host, port = sock.getsockname()[:2]
        self.address = f"{host}:{port}"
        self.info = {"address": self.address, "packet_version": packets.VERSION,
                     "n_y": ctrl.n_y, "n_u": ctrl.n_u,
                     "request_bytes": packets.request_size(ctrl.n_y),
                     "reply_bytes": packets.reply_size(ctrl.n_u),
                     "timeout_s": self.opts.timeout_s, "on_silence": self.opts.on_silence,
                     "end_after_s": self.opts.end_after_s,
                     "fifo_priority": self.opts.fifo_priority}
        self.session = Session(scenario, out, self.info)
        self.buffer = bytearray(DATAGRAM)
        self.requests = packets.Requests(ctrl.n_y)
        self.reply = packets.Reply(ctrl.n_u)
        self.zero = np.zeros(ctrl.n_u)
        self.held = np.zeros(ctrl.n_u)
        self.client = None
        self.last_seq: int | None = None
        self.last_t: float | None = None
        self.t_end = scenario.start_time + scenario.duration - 0.5 * scenario.step
        self.max_rows = scenario.steps + 1
        self._stepping = False
        self._pending = None

    def _deferring(self, handler):
        """``handler`` run at once between steps, and after the step in one."""
        def deferred(signum, frame):
            if self._stepping:
                self._pending = (handler, signum, frame)
            else:
                handler(signum, frame)
        return deferred

    def _deliver(self) -> None:
        """Run the handler of a signal that came during the last step."""
        if self._pending is not None:
            handler, signum, frame = self._pending
            self._pending = None
            handler(signum, frame)

    def run(self) -> RunResult:
        """Serve the session to its end; write its metrics; return the result."""
        wall0 = time.perf_counter()
        previous = {}
        if threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                handler = signal.getsignal(signum)
                if callable(handler):
                    previous[signum] = signal.signal(signum, self._deferring(handler))
        try:
            with Fifo(self.opts.fifo_priority, self.sc.source, "serve"):
                end = self._serve()
                self._deliver()
        except KeyboardInterrupt as exc:
            end = ("failed", str(exc) or "interrupted by the user", self.last_t, None)
        finally:
            for signum, handler in previous.items():
                signal.signal(signum, handler)
        metrics = self.session.finish(self.ctrl, *end, wall_s=time.perf_counter() - wall0)
        return RunResult(self.session.folder, metrics)

    def _serve(self) -> tuple[str, str | None, float | None, float | None]:
        """(status, message, stopped at, diverged at) once the session is over."""
        sock, now, s, read = self.sock, time.monotonic, self.session, self.requests.read
        origin = heard = None
        warned = False
        flush_at = now() + s.flush_s
        while True:
            if heard is None:
                sock.settimeout(None)
            else:
                limit = self.opts.end_after_s if warned else self.opts.timeout_s
                # a timeout of 0 would make the socket non-blocking: at least a microsecond
                sock.settimeout(max(heard + limit - now(), 1e-6))
            try:
                nbytes, sender = sock.recvfrom_into(self.buffer)
            except ConnectionRefusedError:   # an ICMP error about an earlier reply
                continue
            except TimeoutError:
                if warned:
                    return self._silent_end(now() - heard)
                self._silence(now() - heard, now() - origin)
                warned = True
                continue
            arrival = now()
            s.received += 1
            since = 0.0 if origin is None else arrival - origin
            if self.client is not None and sender != self.client:
                s.drop("foreign", since, sender)
                continue
            reason, seq, t, y = read(self.buffer, nbytes)
            if reason is not None:
                s.drop(reason, since, sender)
                continue
            if self.last_seq is not None and seq <= self.last_seq:
                s.drop("duplicate" if seq == self.last_seq else "out_of_order", since, sender)
                continue
            if self.client is None:
                self.client, origin, since = sender, arrival, 0.0
            else:
                s.longest_silence_s = max(s.longest_silence_s, arrival - heard)
            self._stepping = True
            try:
                status = self.ctrl.step_into(t, y, s.block, s.row)
                command = self.ctrl.command if status == 0 else self.zero
                self._send(self.reply.fill(seq, command, status), sender)
                sent = now()
                s.timing(seq, since, sent - arrival)
                self.last_seq, self.last_t, heard, warned = seq, t, arrival, False
                self.held[:] = command
                if status:
                    return ("diverged", cyc.STATUS_NAMES.get(status, str(status)), t, t)
                if t >= self.t_end or s.rows + s.row >= self.max_rows:
                    return ("ok", None, None, None)
                if s.full() or sent > flush_at:
                    s.flush()
                    flush_at = now() + s.flush_s
            finally:
                self._stepping = False
            self._deliver()

    def _silence(self, silent_s: float, since: float) -> None:
        """The reply of a timeout: the held or zero command, status 16, once per silence."""
        s = self.session
        s.silences += 1
        s.longest_silence_s = max(s.longest_silence_s, silent_s)
        command = self.held if self.opts.on_silence == "hold" else self.zero
        self._send(self.reply.fill(self.last_seq, command, packets.SILENCE), self.client)
        s.note(f"{since:.6f} s: no request for {silent_s:.6f} s after seq {self.last_seq}: "
               f"sent the {'held' if self.opts.on_silence == 'hold' else 'zero'} command "
               f"(status {packets.SILENCE})")

    def _silent_end(self, silent_s: float):
        s = self.session
        s.longest_silence_s = max(s.longest_silence_s, silent_s)
        return ("failed", f"the client sent no request for serve.end_after_s = "
                          f"{self.opts.end_after_s:g} s (after seq {self.last_seq})",
                self.last_t, None)

    def _send(self, datagram, to) -> None:
        try:
            self.sock.sendto(datagram, to)
        except OSError as exc:   # the client's side is gone: noted, the session goes on
            self.session.note(f"could not send a reply to {to[0]}:{to[1]}: {exc.strerror}")


def serve(scenario: Scenario, udp: str, out: str | Path, *,
          on_ready: Callable[[Service], None] | None = None, label: str = "--udp") -> RunResult:
    """Serve the controller of ``scenario`` on ``udp`` (HOST:PORT; port 0: a free one) for
    one session, logged into the run folder ``out``.

    Raises ScenarioError or ServiceError for bad input found before anything is written (a
    bad [serve] table, a malformed HOST:PORT, an address that cannot be bound); anything
    after that is the session's status in metrics.json. ``on_ready(service)`` is called once
    the socket is bound and the folder prepared (the CLI prints the address then).
    """
    host, port = address.parse(udp, label)
    opts = Options.of(scenario)
    with Fifo(opts.fifo_priority, scenario.source, "serve"):   # refused before anything
        pass
    ctrl = Controller(scenario)
    sock = address.bind(host, port, label)
    try:
        service = Service(scenario, ctrl, sock, Path(out))
        if on_ready is not None:
            on_ready(service)
        return service.run()
    finally:
        sock.close()
