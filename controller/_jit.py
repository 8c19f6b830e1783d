"""The one JIT decorator the numeric kernels use, and where their compiled code is cached.

The control laws and robot models are small numba kernels: a law step costs about a
microsecond compiled, against tens of microseconds in numpy on 2x2 matrices. Numba's own
cache invalidates an entry only when the source file of *that* function changes, but a law
inlines the robot model it drives, and the master's cycle inlines the law. The cache
therefore lives in a folder named after a digest of every kernel source (this file,
``robots/`` and ``laws/``), so that editing any kernel recompiles everything that depends
on it. Set ``NUMBA_CACHE_DIR`` to choose another place.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

import numba

KERNEL_SOURCES = ("_jit.py", "robots/*.py", "laws/*.py")


def _source_digest() -> str:
    root = Path(__file__).resolve().parent
    digest = hashlib.sha256(numba.__version__.encode())
    paths = sorted({p for pattern in KERNEL_SOURCES for p in root.glob(pattern)})
    for path in paths:
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _cache_dir() -> str:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "robocosim", "numba", _source_digest())


if not os.environ.get("NUMBA_CACHE_DIR"):
    os.environ["NUMBA_CACHE_DIR"] = _cache_dir()
    numba.config.reload_config()

#: ``@jit`` compiles in nopython mode, caches to disk, and lets floating-point errors give
#: inf/nan as numpy does (never ZeroDivisionError), so that divergence is detected and
#: reported by the caller instead of raising inside a kernel.
jit = functools.partial(numba.njit, cache=True, error_model="numpy")


def compiled_for(dispatcher, *args):
    """The compiled entry point of ``dispatcher`` for the types of ``args``.

    Calling a numba dispatcher resolves the argument types on every call, which costs
    microseconds for tuple arguments (a law's parameters). A loop that calls one kernel
    with the same argument types millions of times resolves them once here and calls the
    returned function directly; it must keep passing arguments of exactly these types.
    """
    dispatcher(*args)  # compile (or load from the cache) for these types
    signature = tuple(dispatcher.typeof_pyval(a) for a in args)
    return dispatcher.get_overload(signature)
