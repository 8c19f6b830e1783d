"""The bundled plant models: generated from the bundled robot descriptions, built on demand.

:data:`BUNDLED` maps each bundled model to the robot description it is generated from and
its default initial pose. Its model folder is written into the robot's cache entry, like a
derived robot's plant (:func:`fmus.generate.write_model_folder`), once per content: nothing
of it is committed, so it cannot drift from the generator. :func:`build_bundled` builds
every bundled model for every FMI version; :func:`ensure_bundled` builds one only when it is
missing, older than its sources or not in the build record (:mod:`fmus.registry`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from controller.robots import description
from controller.robots.loading import DESCRIPTIONS
from fmus import registry
from fmus.build import FMI_VERSIONS, PACKAGE_DIR, check_version, build_fmu, source_files
from robocosim.errors import BuildError

__all__ = ["BUNDLED", "MODELS", "model_folder", "bundled_model_dir", "build_bundled",
           "ensure_bundled", "default_build_dir", "BUILD_DIR_VARIABLE"]

#: model -> (bundled robot, default q_start (rad)): the paper's pose for Planar2R.
BUNDLED = {"Planar2R": ("planar2r", (math.pi / 12, math.pi / 3))}
MODELS = tuple(BUNDLED)


def model_folder(name: str) -> Path:
    """The generated model folder of the bundled model ``name``."""
    from fmus.generate import write_model_folder

    robot, start_q = BUNDLED[name]
    chain = description.read(DESCRIPTIONS / f"{robot}.toml")
    return write_model_folder(chain, fmu_name=name, start_q=start_q)


#: Environment variable naming another build directory for the bundled FMUs (the tests use
#: it to build into a temporary folder).
BUILD_DIR_VARIABLE = "ROBOCOSIM_FMU_BUILD_DIR"


def default_build_dir() -> Path:
    """``$ROBOCOSIM_FMU_BUILD_DIR`` if set, else ``fmus/build`` in this package if writable,
    else ``~/.cache/robocosim/fmus``."""
    if os.environ.get(BUILD_DIR_VARIABLE):
        return Path(os.environ[BUILD_DIR_VARIABLE])
    local = PACKAGE_DIR / "build"
    if os.access(local if local.exists() else PACKAGE_DIR, os.W_OK):
        return local
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "robocosim" / "fmus"


def bundled_model_dir(model: str = "Planar2R") -> Path:
    """The source folder of the bundled model ``model``: generated from its robot
    description into the cache (:mod:`fmus.generate.bundled`), once per content.

    Raises
    ------
    robocosim.errors.BuildError
        No such bundled model.
    """
    if model not in MODELS:
        raise BuildError(f"no bundled model {model!r}; expected one of {list(MODELS)}")
    return model_folder(model)


def _is_stale(fmu: Path, model_dir: Path) -> bool:
    if not fmu.is_file():
        return True
    return fmu.stat().st_mtime < max(p.stat().st_mtime for p in source_files(model_dir))


def _bundled_target(name: str, fmi_version: str, out_dir: Path | None) -> tuple[Path, Path]:
    model_dir = bundled_model_dir(name)
    folder = Path(out_dir) if out_dir is not None else default_build_dir()
    return model_dir, folder / FMI_VERSIONS[fmi_version] / f"{name}.fmu"


def build_bundled(out_dir: Path | str | None = None, force: bool = False,
                  windows_binary: bool = False) -> list[Path]:
    """Build every bundled model for every FMI version: ``<out_dir>/fmi2/Planar2R.fmu``, ...

    Parameters
    ----------
    out_dir : path, optional
        Build directory (default :func:`default_build_dir`).
    force : bool
        Rebuild even the FMUs that are newer than all their sources.
    windows_binary : bool
        Also cross-compile Windows DLLs where MinGW-w64 is installed (:func:`build_fmu`).

    Returns
    -------
    list of Path
        The FMUs, built or already up to date.
    """
    fmus = []
    for name in MODELS:
        for version in FMI_VERSIONS:
            model_dir, target = _bundled_target(name, version, out_dir)
            if force or _is_stale(target, model_dir):
                build_fmu(model_dir, target.parent, version, windows_binary=windows_binary)
            fmus.append(target)
    return fmus


def ensure_bundled(fmi_version: str = "2.0", *, model: str = "Planar2R",
                   out_dir: Path | str | None = None) -> Path:
    """The bundled FMU of ``model`` for ``fmi_version``, built first if missing or stale.

    Raises
    ------
    robocosim.errors.BuildError
        It had to be built and could not be.
    """
    check_version(fmi_version)
    if model not in MODELS:
        raise BuildError(f"no bundled model {model!r}; expected one of {list(MODELS)}")
    model_dir, target = _bundled_target(model, fmi_version, out_dir)
    if _is_stale(target, model_dir) or not registry.built_here(registry.sha256_file(target)):
        build_fmu(model_dir, target.parent, fmi_version)
    return target
