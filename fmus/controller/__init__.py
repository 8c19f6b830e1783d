"""The adaptive laws as a Co-Simulation FMU in C, for any derived robot.

- robocosim's C laws and robot kernels (``controller/native/c``), the very sources its
  master runs, compiled with the robot's tables printed as C (:mod:`fmus.generate.
  robot_data`);
- ``c/``: ``model.c``, which binds a law to the shared FMI glue as a sampled system
  (``DISCRETE_STEP``), the trajectories and the parameter checks;
- :mod:`fmus.controller.table`: the variable table from a law's parameters.
- :mod:`fmus.controller.folder`: the model folder generated per export.
- :func:`build_controller`: that folder compiled into ``<out_dir>/controller.fmu``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from fmus.controller.folder import IDENTIFIER, ControllerSpec, write_model_folder

__all__ = ["ControllerSpec", "IDENTIFIER", "build_controller", "write_model_folder"]


def build_controller(spec: ControllerSpec, out_dir: Path | str, fmi_version: str = "2.0",
                     windows_binary: bool = False) -> Path:
    """Compile the controller of ``spec`` into ``out_dir/controller.fmu`` (with a Windows
    DLL too if asked and MinGW-w64 is installed: :func:`fmus.build.build_fmu`).

    Raises
    ------
    BuildError
        The law or robot has no C implementation, or the compiler failed.
    """
    from fmus.build import build_fmu

    with tempfile.TemporaryDirectory(prefix="robocosim-controller-") as tmp:
        folder = write_model_folder(spec, Path(tmp) / IDENTIFIER)
        return build_fmu(folder, out_dir, fmi_version, windows_binary=windows_binary)
