"""SSP systems: robocosim's scenarios exported as two FMUs wired by an SSP file, and SSP
systems of several FMUs run by robocosim's own master.

- :func:`cosim.ssp.export.export`: a scenario -> controller.fmu, plant.fmu, system.ssp.
- :func:`open_system`: an .ssp file read (defusedxml) and checked against its FMUs.
- :func:`run_system`: the checked system run in dependency order into a run folder.
"""

from __future__ import annotations

from pathlib import Path

from cosim.ssp.check import BoundSystem, bind
from cosim.ssp.read import open_ssp
from cosim.ssp.runner import Timing, run_system, timing

__all__ = ["BoundSystem", "Timing", "open_system", "run_system", "timing"]


def open_system(path: str | Path) -> BoundSystem:
    """Read the SSP archive ``path`` and check it against its FMUs; the caller closes
    ``result.archive`` (its extracted files).

    Raises
    ------
    SspError
        The archive, its SSD or SSV files, or their agreement with the FMUs.
    """
    archive = open_ssp(path)
    try:
        return bind(archive)
    except BaseException:
        archive.close()
        raise
