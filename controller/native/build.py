"""Compiling robocosim's C library once, and finding it again without compiling.

Every ``.c`` file of ``controller/native/c`` is compiled into one shared library,
``librobocosim.so``, with :data:`robocosim.compiler.CFLAGS` (warnings are errors, no fused
multiply-add). The library is cached by content in
``robocosim.cachedir.cache_root() / "native" / <digest>``, the digest covering the sources
(names and bytes, headers included), the compiler's command and ``--version`` and the flags:
editing a source or changing the compiler builds a new entry, anything else finds the old
one.

An entry is a folder holding the library and the SHA-256 of its bytes. It is built in a
folder of its own under a temporary name (``.<digest>.<pid>.*``) and renamed into place
whole, so a reader never sees half of one; when two processes build at once, one rename
wins and the other process uses the winner's entry (both are complete). An entry whose
library is missing, truncated or otherwise not the one recorded is removed and built
again; what a killed build left behind is removed by the next build.

``ROBOCOSIM_NATIVE_SANITIZE=1`` builds (into its own entry) with AddressSanitizer and
UndefinedBehaviorSanitizer; the process that loads that library must have the sanitizer
runtime preloaded (``LD_PRELOAD=$(cc -print-file-name=libasan.so)``).
"""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from robocosim import cachedir, compiler
from robocosim.errors import BuildError

SOURCE_DIR = Path(__file__).resolve().parent / "c"
LIBRARY = "librobocosim.so"
RECORD = LIBRARY + ".sha256"
SANITIZE_VARIABLE = "ROBOCOSIM_NATIVE_SANITIZE"
SANITIZE_FLAGS = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                  "-fno-omit-frame-pointer", "-g")


def sanitizing() -> bool:
    """Whether ``$ROBOCOSIM_NATIVE_SANITIZE`` asks for a sanitized build (off by default)."""
    return os.environ.get(SANITIZE_VARIABLE, "").strip() not in ("", "0")


def flags(sanitize: bool | None = None) -> tuple[str, ...]:
    """The compiler flags: CFLAGS, plus the sanitizers' when ``sanitize`` (default: the
    environment's choice, :func:`sanitizing`)."""
    sanitize = sanitizing() if sanitize is None else sanitize
    return (*compiler.CFLAGS, *(SANITIZE_FLAGS if sanitize else ()))


def sources() -> list[Path]:
    """Every C source and header of the library, in a fixed order."""
    return sorted([*SOURCE_DIR.glob("*.c"), *SOURCE_DIR.glob("*.h")])


@functools.lru_cache(maxsize=None)
def _compiler_identity(command: tuple[str, ...]) -> bytes:
    try:
        result = subprocess.run([*command, "--version"], capture_output=True, timeout=60,
                                check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise BuildError(f"cannot run the C compiler {command[0]}: {exc}") from None
    return " ".join(command).encode() + b"\n" + result.stdout


def digest(build_flags: tuple[str, ...]) -> str:
    """The cache key of the library for ``build_flags``: sources, compiler and flags."""
    h = hashlib.sha256(_compiler_identity(tuple(compiler.find_compiler())))
    h.update("\0".join(build_flags).encode() + b"\n")
    for path in sources():
        data = path.read_bytes()
        h.update(f"{path.name} {len(data)}\n".encode())
        h.update(data)
    return h.hexdigest()[:24]


def _file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _valid(entry: Path) -> bool:
    """The entry holds a library whose bytes are the ones recorded when it was built."""
    try:
        recorded = (entry / RECORD).read_text().strip()
        return recorded == _file_digest(entry / LIBRARY)
    except OSError:
        return False


def _discard(entry: Path) -> None:
    """Move a broken entry out of the way (atomically), then delete it."""
    trash = entry.with_name(cachedir.temporary_prefix("broken") + os.urandom(4).hex())
    try:
        os.rename(entry, trash)
    except FileNotFoundError:
        return
    shutil.rmtree(trash, ignore_errors=True)


def _build_into(folder: Path, build_flags: tuple[str, ...]) -> None:
    c_files = [p for p in sources() if p.suffix == ".c"]
    compiler.compile_shared(c_files, folder / LIBRARY, include_dirs=(SOURCE_DIR,),
                            flags=build_flags, what="robocosim's C library")
    (folder / RECORD).write_text(_file_digest(folder / LIBRARY) + "\n")


def library_path(sanitize: bool | None = None) -> Path:
    """The path of the compiled library, built first if no valid cache entry has it.

    Raises
    ------
    robocosim.errors.BuildError
        No C compiler, or compiling failed (the compiler's message included).
    """
    build_flags = flags(sanitize)
    root = cachedir.cache_root() / "native"
    entry = root / digest(build_flags)
    for _ in range(3):
        if _valid(entry):
            return entry / LIBRARY
        if entry.exists():
            _discard(entry)
        root.mkdir(parents=True, exist_ok=True)
        cachedir.sweep_orphans(root)
        staging = Path(tempfile.mkdtemp(prefix=cachedir.temporary_prefix(entry.name), dir=root))
        try:
            _build_into(staging, build_flags)
            os.rename(staging, entry)
        except OSError:
            if not entry.exists():  # not lost to a concurrent build: a real failure
                raise
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    if _valid(entry):
        return entry / LIBRARY
    raise BuildError(f"robocosim's C library in {entry} is broken again after rebuilding it "
                     "(is another process writing there?)")
