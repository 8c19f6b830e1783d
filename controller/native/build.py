"""Compiling robocosim's C library once, and finding it again without compiling.

Every ``.c`` file of ``controller/native/c`` is compiled into one shared library,
``librobocosim.so``, with :data:`robocosim.compiler.CFLAGS` (warnings are errors, no fused
multiply-add). The library is cached by content in
``robocosim.cachedir.cache_root() / "native" / <digest>``, the digest covering the sources
(names and bytes, headers included), the compiler's command and ``--version`` and the flags:
editing a source or changing the compiler builds a new entry, anything else finds the old
one.

An entry is a folder holding the library and the SHA-256 of its bytes
(:func:`robocosim.cachedir.cached_file`: written whole under a temporary name, rebuilt when
its bytes are not the recorded ones).

``ROBOCOSIM_NATIVE_SANITIZE=1`` builds (into its own entry) with AddressSanitizer and
UndefinedBehaviorSanitizer; the process that loads that library must have the sanitizer
runtime preloaded (``LD_PRELOAD=$(cc -print-file-name=libasan.so)``).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from robocosim import cachedir, compiler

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


def digest(build_flags: tuple[str, ...]) -> str:
    """The cache key of the library for ``build_flags``: sources, compiler and flags."""
    h = hashlib.sha256(compiler.identity(tuple(compiler.find_compiler())))
    h.update("\0".join(build_flags).encode() + b"\n")
    for path in sources():
        data = path.read_bytes()
        h.update(f"{path.name} {len(data)}\n".encode())
        h.update(data)
    return h.hexdigest()[:24]


def _build_into(folder: Path, build_flags: tuple[str, ...]) -> None:
    c_files = [p for p in sources() if p.suffix == ".c"]
    compiler.compile_shared(c_files, folder / LIBRARY, include_dirs=(SOURCE_DIR,),
                            flags=build_flags, what="robocosim's C library")


def library_path(sanitize: bool | None = None) -> Path:
    """The path of the compiled library, built first if no valid cache entry has it.

    Raises
    ------
    robocosim.errors.BuildError
        No C compiler, or compiling failed (the compiler's message included).
    """
    build_flags = flags(sanitize)
    return cachedir.cached_file(cachedir.cache_root() / "native", digest(build_flags), LIBRARY,
                                lambda folder: _build_into(folder, build_flags),
                                "robocosim's C library")
