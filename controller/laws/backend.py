"""Which compiled kernels run a law: C (``controller/native``) or the numba reference.

``ROBOCOSIM_KERNELS=numba`` (or ``backend="numba"``) selects the reference.
"""

from __future__ import annotations

import os


def chosen(backend: str | None = None) -> str:
    backend = backend or os.environ.get("ROBOCOSIM_KERNELS") or "native"
    if backend not in ("native", "numba"):
        raise ValueError(f"kernel backend {backend!r}: expected 'native' or 'numba'")
    if backend == "native":
        try:
            import controller.native.laws  # noqa: F401
        except ImportError:
            return "numba"
    return backend


def law_step(params, theta, y, r, h, u, theta_next, diag, *, backend: str | None = None) -> int:
    """One law step on caller-provided buffers; the status code."""
    if chosen(backend) == "native":
        from controller.native.laws import law_step as native_step

        return native_step(params, theta, y, r, h, u, theta_next, diag)
    from controller.laws.kernels import law_step as reference_step

    return int(reference_step(params, theta, y, r, h, u, theta_next, diag))
