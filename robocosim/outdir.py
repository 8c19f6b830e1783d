"""Output folders a command was asked to write (``--out DIR``), and nothing outside them.

:func:`claim` accepts a folder that does not exist yet (it is created), an empty folder, or
one this command wrote before (it holds the command's marker file, listing what it wrote).
Anything else is refused with one line: a file, a symbolic link, a folder holding other
files, ``/`` and the kernel's virtual folders (/proc, /sys, /dev), a folder that cannot be
written (read-only, immutable, no permission). :class:`Output` then writes each file
beside its target under a temporary name and renames it into place: a file is replaced,
never written through (a symbolic link already there is replaced by the file, its target is
left alone), and a reader sees the old file or the new one, never half of one. The marker
is written last; files the previous run listed and this one did not write are removed (only
those: a user's own files are never touched).
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
from pathlib import Path

FORBIDDEN = (Path("/proc"), Path("/sys"), Path("/dev"))


class OutputError(OSError):
    """An output folder that cannot be used (the message says why)."""


def _fail(path: Path, message: str):
    raise OutputError(f"{path}: --out: {message}")


def check(path: Path | str, marker: str, what: str) -> None:
    """Refuse ``path`` as :func:`claim` would, without creating anything (so that a command
    can check its --out before long work and still write nothing when that work fails)."""
    _inspect(path, marker, what)


def claim(path: Path | str, marker: str, what: str) -> "Output":
    """An :class:`Output` for ``path`` (see the module docstring); ``marker`` is the name of
    the marker file of the command, ``what`` what it writes ("a derived robot")."""
    given, folder, exists = _inspect(path, marker, what)
    if not exists:
        try:
            folder.mkdir(parents=True)
        except OSError as exc:
            _fail(given, f"cannot create it ({exc.strerror})")
    out = Output(folder, marker, _previous(folder / marker))
    out.check_writable()
    return out


def _inspect(path: Path | str, marker: str, what: str) -> tuple[Path, Path, bool]:
    given = Path(path).expanduser()
    folder = Path(os.path.abspath(given))
    if folder == Path(folder.anchor):
        _fail(given, f"the root folder; expected a folder for {what}")
    resolved = folder.resolve()
    for bad in FORBIDDEN:
        if resolved == bad or bad in resolved.parents:
            _fail(given, f"under {bad}, a virtual file system; expected a folder for {what}")
    try:
        info = os.lstat(folder)
    except FileNotFoundError:
        info = None
    except OSError as exc:
        _fail(given, f"cannot look at it ({exc.strerror})")
    if info is not None:
        if stat.S_ISLNK(info.st_mode):
            _fail(given, "is a symbolic link; expected a folder (robocosim does not write "
                         "through links)")
        if not stat.S_ISDIR(info.st_mode):
            _fail(given, f"is a file; expected a new or empty folder for {what}")
        entries = _entries(folder, given)
        if entries and marker not in entries:
            _fail(given, f"holds other files ({', '.join(sorted(entries)[:3])}...); expected a "
                         f"new or empty folder, or one robocosim wrote {what} into before")
        if marker in entries and not _regular(folder / marker):
            _fail(given, f"its {marker} is not a regular file; expected robocosim's marker")
    else:
        parent = next((p for p in folder.parents if p.exists()), None)
        if parent is not None and (not parent.is_dir() or not os.access(parent, os.W_OK)):
            _fail(given, f"cannot create it under {parent} (not a writable folder)")
    return given, folder, info is not None


def _entries(folder: Path, given: Path) -> list[str]:
    try:
        return os.listdir(folder)
    except OSError as exc:
        _fail(given, f"cannot read it ({exc.strerror})")


def _regular(path: Path) -> bool:
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except OSError:
        return False


def _previous(marker: Path) -> list[str]:
    try:
        data = json.loads(marker.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    files = data.get("files", []) if isinstance(data, dict) else []
    return [f for f in files if isinstance(f, str) and _safe_relative(f)]


def _safe_relative(name: str) -> bool:
    parts = Path(name).parts
    return bool(parts) and not Path(name).is_absolute() and ".." not in parts


def _umask() -> int:
    """The process's umask (read by setting it and setting it back)."""
    current = os.umask(0o022)
    os.umask(current)
    return current


class Output:
    """A claimed output folder (:func:`claim`)."""

    def __init__(self, folder: Path, marker: str, previous: list[str]):
        self.folder, self.marker, self.previous = folder, marker, previous
        self.written: list[str] = []

    def check_writable(self) -> None:
        try:
            fd, name = tempfile.mkstemp(dir=self.folder, prefix=".robocosim-check-")
        except OSError as exc:
            _fail(self.folder, f"cannot write into it ({exc.strerror}); expected a writable "
                               "folder")
        os.close(fd)
        os.unlink(name)

    def _parent(self, name: str) -> Path:
        if not _safe_relative(name):
            raise ValueError(f"{name!r}: expected a relative name inside the folder")
        parent = self.folder
        for part in Path(name).parts[:-1]:
            parent = parent / part
            try:
                info = os.lstat(parent)
            except FileNotFoundError:
                parent.mkdir()
                continue
            if not stat.S_ISDIR(info.st_mode) or stat.S_ISLNK(info.st_mode):
                _fail(self.folder, f"{parent} is not a folder (or is a link); expected "
                                   "robocosim's own sub-folder")
        return parent

    def write(self, name: str, data: bytes | str, mode: int | None = None) -> Path:
        """Write ``data`` to ``name`` (relative) by a rename; returns the path. ``mode``
        defaults to 0666 less the umask, as a file created by open() gets it."""
        if mode is None:
            mode = 0o666 & ~_umask()
        if isinstance(data, str):
            data = data.encode("utf-8")
        parent = self._parent(name)
        target = parent / Path(name).name
        fd, tmp = tempfile.mkstemp(dir=parent, prefix=f".{Path(name).name}.")
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
            os.chmod(tmp, mode)
            os.replace(tmp, target)
        except OSError as exc:
            if os.path.exists(tmp):
                os.unlink(tmp)
            _fail(self.folder, f"cannot write {name} ({exc.strerror})")
        self.written.append(name)
        return target

    def copy(self, name: str, source: Path, mode: int | None = None) -> Path:
        return self.write(name, Path(source).read_bytes(), mode)

    def finish(self, what: str) -> Path:
        """Remove what the previous run wrote and this one did not, then write the
        marker."""
        for name in self.previous:
            if name in self.written or name == self.marker:
                continue
            path = self.folder / name
            if _regular(path) or os.path.islink(path):
                try:
                    os.unlink(path)
                except OSError:
                    pass
        record = {"written_by": "robocosim", "what": what, "files": sorted(self.written)}
        self.write(self.marker, json.dumps(record, indent=1) + "\n")
        return self.folder
