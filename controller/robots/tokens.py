"""Token types of derived robots, importable by name.

A derived robot's token is a NamedTuple ``(n,)`` whose class name carries the model's
digest (``Robot_planar2r_36e1af5db4e32867``), because numba's disk cache keys compiled code
by the names of its argument types. The cache's index also pickles those types, by module
and name: a later process must be able to unpickle an index that mentions a robot it has
not loaded. So every token type lives in this module, made on first mention, whether by the
robot's generated kernels or by the unpickler (``getattr`` of this module).
"""

from __future__ import annotations

from typing import NamedTuple

_TYPES: dict[str, type] = {}
PREFIX = "Robot_"


def token_type(name: str) -> type:
    """The token type called ``name`` (made on first call, the same class afterwards)."""
    if not name.startswith(PREFIX) or not name.isidentifier():
        raise ValueError(f"token type name {name!r}: expected an identifier starting with "
                         f"{PREFIX!r}")
    if name not in _TYPES:
        cls = NamedTuple(name, [("n", int)])
        cls.__module__ = __name__
        cls.__doc__ = f"Token of a derived robot model ({name}): n, its number of joints."
        _TYPES[name] = cls
    return _TYPES[name]


def __getattr__(name: str):
    if name.startswith(PREFIX):
        return token_type(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
