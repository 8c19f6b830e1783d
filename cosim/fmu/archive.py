"""Opening an FMU archive safely: reading its description without loading its binary,
hashing it, and extracting it into a private temporary folder.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import stat
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from fmpy import platform, platform_tuple, read_model_description

from robocosim.errors import FmuOpenError as FmuError


@dataclass(frozen=True)
class VariableInfo:
    """One model variable as the port-map checks need it."""

    name: str
    value_reference: int
    type: str          # "Real" (FMI 2.0) / "Float64" (FMI 3.0), "Integer", "Int32", ...
    causality: str
    variability: str
    unit: str | None
    start: object
    description: str | None


@dataclass(frozen=True)
class UnitInfo:
    """A declared unit: SI value = ``factor`` * value + ``offset``, in SI base units."""

    name: str
    exponents: dict[str, int]      # kg, m, s, A, K, mol, cd, rad -> exponent (nonzero only)
    factor: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class FmuInfo:
    """What an FMU says about itself, read from modelDescription.xml only."""

    path: Path
    sha256: str
    fmi_version: str
    model_name: str
    guid: str
    description: str | None
    generation_tool: str | None
    co_simulation: str | None        # model identifier of the CS interface, if any
    model_exchange: str | None       # model identifier of the ME interface, if any
    can_get_set_state: bool
    default_step: float | None
    variables: dict[str, VariableInfo] = field(repr=False)
    n_states: int = 0                    # continuous states (Model Exchange)
    n_event_indicators: int = 0          # event indicators declared (FMI 2.0)
    units: dict[str, UnitInfo] = field(default_factory=dict, repr=False)   # with a BaseUnit
    members: tuple[str, ...] = field(default=(), repr=False)               # archive entries
    #: output -> the variables ModelStructure says it depends on directly; None where the
    #: FMU declares none, which FMI reads as depending on every input
    dependencies: dict[str, tuple[str, ...] | None] = field(default_factory=dict, repr=False)

    @property
    def name(self) -> str:
        return self.path.name

    @property
    def interfaces(self) -> list[str]:
        return [k for k, v in (("CoSimulation", self.co_simulation),
                               ("ModelExchange", self.model_exchange)) if v]

    def identifier(self, interface: str) -> str | None:
        """The model identifier of ``interface`` ("CoSimulation" or "ModelExchange")."""
        return self.co_simulation if interface == "CoSimulation" else self.model_exchange

    def binary(self, interface: str) -> str:
        """The archive path of this platform's shared library for ``interface``."""
        folder = platform_tuple if self.fmi_version.startswith("3") else platform
        suffix = (".dylib" if "darwin" in folder else
                  ".dll" if folder.startswith("win") or "windows" in folder else ".so")
        return f"binaries/{folder}/{self.identifier(interface)}{suffix}"


def sha256_of(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _open_zip(path: Path) -> zipfile.ZipFile:
    if not path.is_file():
        raise FmuError("no such file (expected an .fmu archive)", fmu=str(path))
    try:
        archive = zipfile.ZipFile(path)
        bad = archive.testzip()
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise FmuError(f"not a readable zip archive ({exc}); expected an FMU (a zip with "
                       f"modelDescription.xml)", fmu=path.name) from None
    if bad is not None:
        raise FmuError(f"archive member {bad!r} is corrupt (CRC mismatch)", fmu=path.name)
    return archive


def unsafe_member(info: zipfile.ZipInfo) -> str | None:
    """Why extracting ``info`` could write outside the target folder, or None."""
    name = info.filename.replace("\\", "/")
    pure = PurePosixPath(name)
    if pure.is_absolute() or (len(name) > 1 and name[1] == ":"):
        return "is an absolute path"
    if ".." in pure.parts:
        return "climbs out of the archive with '..'"
    mode = info.external_attr >> 16
    if stat.S_ISLNK(mode):
        return "is a symbolic link"
    return None


def read_info(path: str | os.PathLike) -> FmuInfo:
    """Read an FMU's description (the XML only: its binary is not loaded).

    Raises
    ------
    FmuError
        The file is missing, not a zip, has an unsafe or corrupt member, or its
        modelDescription.xml is missing or invalid.
    """
    path = Path(path).resolve()
    with _open_zip(path) as archive:
        names = archive.namelist()
        for member in archive.infolist():
            why = unsafe_member(member)
            if why:
                raise FmuError(f"archive member {member.filename!r} {why}; refusing to open it",
                               fmu=path.name)
    if "modelDescription.xml" not in names:
        raise FmuError("no modelDescription.xml at the root of the archive", fmu=path.name)
    try:
        md = read_model_description(str(path), validate=False)
    except Exception as exc:  # fmpy raises plain exceptions for malformed XML
        raise FmuError(f"modelDescription.xml is invalid: {exc}", fmu=path.name) from None
    return _info_from(path, md, tuple(names))


_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


def _units(md) -> dict[str, UnitInfo]:
    out = {}
    for unit in md.unitDefinitions or ():
        base = unit.baseUnit
        if unit.name and base is not None:
            exponents = {k: int(getattr(base, k)) for k in _BASE if getattr(base, k)}
            out[unit.name] = UnitInfo(unit.name, exponents, float(base.factor),
                                      float(base.offset))
    return out


def _info_from(path: Path, md, members: tuple[str, ...] = ()) -> FmuInfo:
    variables = {
        v.name: VariableInfo(v.name, v.valueReference, v.type, v.causality, v.variability,
                             v.unit or (v.declaredType.unit if v.declaredType else None),
                             v.start, v.description)
        for v in md.modelVariables
    }
    cs, me = md.coSimulation, md.modelExchange
    default = md.defaultExperiment
    return FmuInfo(
        path=path,
        sha256=sha256_of(path),
        fmi_version=md.fmiVersion,
        model_name=md.modelName,
        guid=md.guid,
        description=md.description,
        generation_tool=md.generationTool,
        co_simulation=cs.modelIdentifier if cs else None,
        model_exchange=me.modelIdentifier if me else None,
        can_get_set_state=bool(cs and cs.canGetAndSetFMUstate),
        default_step=float(default.stepSize) if default and default.stepSize else None,
        variables=variables,
        n_states=int(md.numberOfContinuousStates or 0),
        n_event_indicators=int(md.numberOfEventIndicators or 0),
        units=_units(md),
        members=members,
        dependencies={u.variable.name: None if u.dependencies is None
                      else tuple(d.name for d in u.dependencies) for u in md.outputs},
    )


def extract(info: FmuInfo) -> Path:
    """Extract the FMU into a new private temporary folder (mode 0700) and return it.

    Every member was checked by :func:`read_info`; they are checked again here, since the
    file may have changed in between. The caller removes the folder (:func:`remove`).
    """
    target = Path(tempfile.mkdtemp(prefix=f"robocosim-{info.path.stem}-"))
    try:
        with _open_zip(info.path) as archive:
            for member in archive.infolist():
                why = unsafe_member(member)
                if why:
                    raise FmuError(f"archive member {member.filename!r} {why}; refusing to "
                                   f"extract it", fmu=info.name)
                archive.extract(member, target)
    except BaseException:
        remove(target)
        raise
    return target


def remove(folder: Path) -> None:
    shutil.rmtree(folder, ignore_errors=True)


def validate(info: FmuInfo) -> list[str]:
    """fmpy's validation of the FMU (XML schema, variable names, model structure, start
    values, units); the XML only, the binary is not loaded. Empty when nothing is wrong."""
    from fmpy.validation import validate_fmu

    return list(validate_fmu(str(info.path)))
