"""Capturing what an FMU logs, with callbacks that outlive every call that may use them."""

from __future__ import annotations

import ctypes
from collections import deque
from typing import IO

import fmpy
from fmpy import fmi2

STATUS_LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")

#: Callback objects handed to FMU instances that are still alive, by id of their owner.
#: ctypes frees a callback when its Python object dies; an FMU that calls it afterwards
#: crashes the host far from the cause. Owners remove theirs only after fmiXFreeInstance.
_ALIVE: dict[int, object] = {}


#: rc_log_sink: (user, instance name, status, category, formatted message).
_SINK = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                         ctypes.c_char_p)


def _label(status: int) -> str:
    return STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)


class MessageLog:
    """The most recent messages of one FMU instance, optionally copied to a file (up to a
    number of characters: an FMU may log without end)."""

    def __init__(self, keep: int = 200, sink: IO[str] | None = None):
        self.messages: deque[str] = deque(maxlen=keep)
        self.sink = sink
        self.limit: int | None = None
        self.written = 0
        self.count = 0                 # lines added so far (a mark for :meth:`since`)
        self._cursor = None            # see :meth:`follow`
        self._tags: deque[int | None] = deque(maxlen=keep)

    def add(self, status: int, category: bytes | None, message: bytes | None) -> None:
        try:
            text = (message or b"").decode("utf-8", "replace").strip()
            cat = (category or b"").decode("utf-8", "replace")
            line = f"[{_label(status)}] {cat + ': ' if cat else ''}{text}"
            self.messages.append(line)
            self._tags.append(None if self._cursor is None else int(self._cursor[0]))
            self.count += 1
            self._copy(line)
        except Exception:  # a logger must never raise into the FMU
            pass

    def follow(self, cursor) -> None:
        """Tag every line added from now on with ``cursor[0]`` (None: stop).

        Compiled code that makes many FMI calls in one go (the master's compiled loop) sets
        ``cursor[0]`` (an int64 array) to an increasing number before each call, so that
        :meth:`count_before` tells afterwards which lines a failing call logged.
        """
        self._cursor = cursor

    def count_before(self, call: int) -> int:
        """The count before the first line tagged ``call`` or later: a mark for
        :meth:`since` taken just before the call :meth:`follow`'s cursor numbered ``call``."""
        trailing = 0
        for tag in reversed(self._tags):
            if tag is None or tag < call:
                break
            trailing += 1
        return self.count - trailing

    def attach(self, sink: IO[str], limit: int | None = None) -> None:
        """From now on copy messages to ``sink`` (at most ``limit`` characters, then one
        line saying so), starting with those already kept."""
        self.sink, self.limit, self.written = sink, limit, 0
        for line in self.messages:
            self._copy(line)

    def _copy(self, line: str) -> None:
        if self.sink is None:
            return
        if self.limit is not None:
            if self.written > self.limit:
                return
            self.written += len(line) + 1
            if self.written > self.limit:
                line = (f"[robocosim] the FMU logged more than {self.limit} characters; the "
                        f"rest is not written here (the last {self.messages.maxlen} lines "
                        f"stay in memory for error messages)")
        self.sink.write(line + "\n")

    def add_line(self, line: str) -> None:
        """Add a line formatted by another MessageLog (e.g. in a worker process)."""
        self.messages.append(line)
        self._tags.append(None)
        self.count += 1
        if self.sink is not None:
            self._copy(line)
            self.sink.flush()

    def recent_problems(self, limit: int = 3) -> str | None:
        """The latest ``limit`` messages worse than OK, oldest first, joined; or None."""
        found = []
        for line in reversed(self.messages):
            if not line.startswith("[OK]"):
                found.append(line)
                if len(found) == limit:
                    break
        return " | ".join(reversed(found)) or None

    def since(self, mark: int, limit: int = 3) -> str | None:
        """The latest ``limit`` messages worse than OK among those added after ``mark`` (a
        :attr:`count` taken before a call: what that call logged), joined; or None."""
        new = list(self.messages)[-(self.count - mark):] if self.count > mark else []
        problems = [line for line in new if not line.startswith("[OK]")]
        return " | ".join(problems[-limit:]) or None

    def last_problem(self) -> str | None:
        """The latest message logged with a status worse than OK, if any."""
        for line in reversed(self.messages):
            if not line.startswith("[OK]"):
                return line
        return None


class _Route(ctypes.Structure):
    """controller/native/c/fmilog.c's rc_log_route: one instance's sink."""

    _fields_ = [("sink", _SINK), ("user", ctypes.c_void_p)]


def fmi2_callbacks(owner: object, log: MessageLog) -> fmi2.fmi2CallbackFunctions:
    """An fmi2CallbackFunctions whose logger writes to ``log`` (variadic args formatted).

    The logger is ``rc_fmi2_log`` of robocosim's C library, routed by this instance's
    componentEnvironment to its own sink. fmpy's ``addLoggerProxy`` is not used: it keeps
    one logger for the whole process, so it would send every FMU's messages to the last
    instance registered, and, once that instance is released, to a freed callback (which
    crashed a later fmpy.simulate_fmu in the same process).
    """
    from controller.native.library import library

    def sink(user, instance_name, status, category, message):
        log.add(status, category, message)

    route = _Route(_SINK(sink), None)
    callbacks = fmi2.fmi2CallbackFunctions()
    callbacks.logger = ctypes.cast(library().rc_fmi2_log, fmi2.fmi2CallbackLoggerTYPE)
    callbacks.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
    callbacks.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmpy.free)
    callbacks.componentEnvironment = ctypes.cast(ctypes.pointer(route), ctypes.c_void_p)
    _ALIVE[id(owner)] = (callbacks, route)
    return callbacks


def fmi3_log_message(owner: object, log: MessageLog):
    """A Python callable for fmpy's FMI 3.0 ``logMessage`` that writes to ``log``."""

    def log_message(env, status, category, message):
        log.add(status, category, message)

    _ALIVE[id(owner)] = log_message
    return log_message


def keep_alive(owner: object, *objects) -> None:
    """Also keep ``objects`` (e.g. fmpy's own ctypes wrappers) alive with ``owner``."""
    _ALIVE[id(owner)] = (_ALIVE.get(id(owner)), objects)


def release(owner: object) -> None:
    """Drop ``owner``'s callbacks: call only after its FMU instance was freed."""
    _ALIVE.pop(id(owner), None)
