"""A Windows x86-64 binary of an FMU, cross-compiled with MinGW-w64 where it is installed.

Debian ships the cross-compiler (``apt-get install gcc-mingw-w64-x86-64-win32``: the command
``x86_64-w64-mingw32-gcc``). :func:`compile_dll` compiles an FMU's staged ``sources/`` with it,
with the options of the native build, into ``<identifier>.dll`` linked against Windows' own
C runtime (msvcrt.dll) and KERNEL32.dll only (libgcc linked in). The DLL is reproducible: no
time stamp, the fixed default image base of 64-bit DLLs. robocosim cannot run it here: it is
compiled from the same sources as the Linux binary, and its results can differ from them in
the last bits where the two C libraries' sin, cos or sqrt do.

Without the cross-compiler an FMU simply has no Windows binary, and its documentation page
says so; nothing fails.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from fmus import sources
from robocosim.errors import BuildError

__all__ = ["COMPILER", "INSTALL_HINT", "compiler", "folder", "compile_dll"]

#: The MinGW-w64 cross-compiler for 64-bit Windows, as Debian names it.
COMPILER = "x86_64-w64-mingw32-gcc"
INSTALL_HINT = "apt-get install gcc-mingw-w64-x86-64-win32"
#: The native build's options; libgcc linked in, symbols stripped, no time stamp, the fixed
#: default image base (0x180000000): the same sources give the same bytes.
FLAGS = ("-Wall", "-Wextra", "-Werror", *sources.COMPILER_OPTIONS, "-shared", "-static-libgcc",
         "-s", "-Wl,--no-insert-timestamp,--disable-auto-image-base")
TIMEOUT = 300.0


def compiler() -> str | None:
    """The cross-compiler's path, or None when it is not installed."""
    return shutil.which(COMPILER)


def folder(fmi_version: str) -> str:
    """The binaries sub-folder of 64-bit Windows: ``win64`` (FMI 2.0), ``x86_64-windows``."""
    return "win64" if fmi_version == "2.0" else "x86_64-windows"


def compile_dll(command: str, staged: sources.Staged, includes: list[str], fmi_headers: Path,
                library: Path) -> None:
    """Compile ``staged`` with the cross-compiler ``command`` into ``library``.

    Raises
    ------
    BuildError
        The compiler failed (its message included).
    """
    argv = [command, *FLAGS, "-I", ".", *includes, "-I", str(fmi_headers), *staged.c_files,
            "-o", str(library)]
    try:
        result = subprocess.run(argv, capture_output=True, text=True, cwd=staged.folder,
                                timeout=TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise BuildError(f"cannot run the Windows cross-compiler {command}: {exc}") from None
    if result.returncode != 0:
        raise BuildError(f"cross-compiling {library.name} for Windows failed ({COMPILER} "
                         f"exited with {result.returncode}):\n"
                         f"{(result.stderr or result.stdout).strip()}")
