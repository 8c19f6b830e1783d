"""The C compiler: found once, run with a time bound, its errors as BuildError.

Used for the plant and controller FMUs and for robocosim's own C library
(:mod:`controller.native`). ``$CC`` names another compiler command.
"""

from __future__ import annotations

import functools
import os
import shlex
import shutil
import subprocess
from pathlib import Path

from robocosim.errors import BuildError

#: Flags every shared library of robocosim is compiled with: warnings are errors, and no
#: fused multiply-add, so that C computes what the numba reference computes, to the bit.
CFLAGS = ("-Wall", "-Wextra", "-Werror", "-fvisibility=hidden", "-O2", "-shared", "-fPIC",
          "-ffp-contract=off")
COMPILE_TIMEOUT = 300.0


def find_compiler() -> list[str]:
    """The C compiler command: ``$CC`` if set, else ``cc`` or ``gcc`` on the PATH.

    Raises
    ------
    robocosim.errors.BuildError
        No compiler was found; the message says what to install.
    """
    cc = os.environ.get("CC", "").strip()
    if cc:
        command = shlex.split(cc)
        if shutil.which(command[0]):
            return command
        raise BuildError(f"the C compiler $CC={cc!r} was not found: install it or unset CC")
    for name in ("cc", "gcc"):
        path = shutil.which(name)
        if path:
            return [path]
    raise BuildError("no C compiler found (looked for $CC, cc, gcc): install gcc, "
                     "e.g. `apt-get install gcc`")


@functools.lru_cache(maxsize=None)
def identity(command: tuple[str, ...]) -> bytes:
    """The compiler ``command`` and what its ``--version`` prints: part of every cache key
    of something it compiled (another compiler, or another version of it, compiles anew)."""
    try:
        result = subprocess.run([*command, "--version"], capture_output=True, timeout=60,
                                check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise BuildError(f"cannot run the C compiler {command[0]}: {exc}") from None
    return " ".join(command).encode() + b"\n" + result.stdout


def compile_shared(sources, output: Path, *, include_dirs=(), flags=CFLAGS,
                   what: str = "a shared library") -> None:
    """Compile C ``sources`` into the shared library ``output`` (with -lm).

    Raises
    ------
    robocosim.errors.BuildError
        No compiler, the compiler could not run or did not finish within COMPILE_TIMEOUT,
        or it failed (its message included).
    """
    command = [*find_compiler(), *flags]
    for folder in include_dirs:
        command += ["-I", str(folder)]
    command += [*map(str, sources), "-o", str(output), "-lm"]
    try:
        result = subprocess.run(command, capture_output=True, text=True,
                                timeout=COMPILE_TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise BuildError(f"cannot run the C compiler {command[0]}: {exc}") from None
    if result.returncode != 0:
        raise BuildError(f"compiling {what} failed ({Path(command[0]).name} exited with "
                         f"{result.returncode}):\n{(result.stderr or result.stdout).strip()}")
