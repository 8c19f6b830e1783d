"""``robocosim check``: can this plant FMU run here, through this port map? Every check
says what it found and, when it fails, what to do about it.

The static checks (:mod:`cosim.doctor.static`) read the archive and its
modelDescription.xml only; the dynamic ones (:mod:`cosim.doctor.dynamic`) then load the
binary, always in a worker process, so that an FMU that crashes is reported instead of
ending the check. When an essential static check fails, the dynamic ones are skipped.
"""

from __future__ import annotations

from pathlib import Path

from cosim.doctor import dynamic, static
from cosim.doctor.rows import FAIL, PASS, SKIP, Options, Row, Target


def diagnose(fmu_path: str | Path, options: Options = Options()) -> list[Row]:
    """Every check of ``fmu_path``, in order (see the module docstring)."""
    rows: list[Row] = []
    target = static.checks(Path(fmu_path), options, rows)
    if target is None or any(r.status != PASS for r in rows if r.check not in static.NOT_ESSENTIAL):
        return rows + [Row(name, SKIP, "not run: fix the failed checks above first")
                       for name in dynamic.CHECKS]
    return rows + dynamic.run(target, options)


def passed(rows: list[Row]) -> bool:
    return bool(rows) and all(r.status == PASS for r in rows)


__all__ = ["diagnose", "passed", "Options", "Row", "Target", "PASS", "FAIL", "SKIP"]
