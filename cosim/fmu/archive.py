"""Opening an FMU archive safely: reading its description without loading its binary,
hashing it, and extracting it into a private temporary folder.

The archive is untrusted: :mod:`cosim.fmu.zipsafe` bounds what it may declare and expand
to, :mod:`cosim.fmu.xmlsafe` what its XML may hold, :mod:`cosim.fmu.scratch` owns the
extraction folders.
"""

from __future__ import annotations

import os
import zipfile
from dataclasses import dataclass, field, replace
from pathlib import Path, PurePosixPath

from fmpy import platform, platform_tuple, read_model_description

from cosim.fmu import reuse, scratch, xmlsafe, zipsafe
from cosim.fmu.zipsafe import unsafe_member  # noqa: F401 - the archive checks, for SSP files
from fmus.registry import built_here, sha256_file as sha256_of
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
    dimensions: tuple[str, ...] = ()   # an array's (FMI 3.0 <Dimension>): sizes or names


@dataclass(frozen=True)
class UnitInfo:
    """A declared unit: SI value = ``factor`` * value + ``offset``, in SI base units."""

    name: str
    exponents: dict[str, int]      # kg, m, s, A, K, mol, cd, rad -> exponent (nonzero only)
    factor: float = 1.0
    offset: float = 0.0

    @property
    def si(self) -> str:
        """The SI unit it is a multiple of: ``{"kg": 1, "m": 2, "s": -2}`` -> "kg.m2.s-2"."""
        parts = [k if self.exponents[k] == 1 else f"{k}{self.exponents[k]}"
                 for k in _BASE if k in self.exponents]
        return ".".join(parts) or "1"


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
    scheduled_execution: str | None = None   # FMI 3.0 Scheduled Execution (not supported)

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


def read_info(path: str | os.PathLike) -> FmuInfo:
    """Read an FMU's description (the XML only: its binary is not loaded).

    The archive and its XML are checked first (:mod:`cosim.fmu.zipsafe`,
    :mod:`cosim.fmu.xmlsafe`); fmpy then reads the very bytes that were checked.

    Raises
    ------
    FmuError
        The file is missing, not a zip, beyond a bound, has an unsafe or corrupt member, or
        its modelDescription.xml is missing, unsafe or invalid.

    Notes
    -----
    Inside :func:`cosim.fmu.reuse.scope`, a description read earlier from the same bytes
    (by SHA-256) is given back with this path instead of reading the archive again.
    """
    path = Path(path).resolve()
    shared = reuse.current()
    if shared is None:
        return _read_info(path)
    try:
        before = sha256_of(path)
    except OSError:
        return _read_info(path)            # which says what is wrong with the file
    if before in shared.infos:
        return replace(shared.infos[before], path=path)
    info = _read_info(path)
    if info.sha256 == before:
        shared.infos[before] = info
    return info


def _read_info(path: Path) -> FmuInfo:
    xml, names = _checked_xml(path)
    try:
        md = read_model_description(xmlsafe.as_archive(xml), validate=False)
    except Exception as exc:  # fmpy raises plain exceptions for malformed XML
        raise FmuError(f"modelDescription.xml is invalid: {exc}", fmu=path.name) from None
    return _info_from(path, md, tuple(names))


def _checked_xml(path: Path) -> tuple[bytes, list[str]]:
    """modelDescription.xml of ``path``, checked, and the archive's member names; every
    member is inflated once to check its size and CRC."""
    with zipsafe.open_archive(path) as archive:
        names = archive.namelist()
        if xmlsafe.NAME not in names:
            raise FmuError("no modelDescription.xml at the root of the archive", fmu=path.name)
        xml = zipsafe.read_member(archive, xmlsafe.NAME, xmlsafe.MAX_XML_BYTES, path.name)
        xmlsafe.check(xml, path.name)
        for member in archive.infolist():
            if member.filename != xmlsafe.NAME:
                zipsafe.inflate(archive, member, path.name)
    return xml, names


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


def _dimensions(variable) -> tuple[str, ...]:
    """Each dimension of an array: its fixed size, or the name of the variable holding it."""
    return tuple(str(d.start) if d.start is not None else
                 (d.variable.name if d.variable is not None else f"vr {d.valueReference}")
                 for d in getattr(variable, "dimensions", None) or ())


def _info_from(path: Path, md, members: tuple[str, ...] = ()) -> FmuInfo:
    variables = {
        v.name: VariableInfo(v.name, v.valueReference, v.type, v.causality, v.variability,
                             v.unit or (v.declaredType.unit if v.declaredType else None),
                             v.start, v.description, _dimensions(v))
        for v in md.modelVariables
    }
    scheduled = getattr(md, "scheduledExecution", None)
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
        scheduled_execution=scheduled.modelIdentifier if scheduled else None,
    )


def extract(info: FmuInfo) -> Path:
    """Extract the FMU into a new private temporary folder (mode 0700) and return it.

    Every member was checked by :func:`read_info`; the archive is checked again here, since
    the file may have changed in between, and each member is written through the bounded
    :func:`cosim.fmu.zipsafe.inflate`. The caller removes the folder (:func:`remove`); see
    :mod:`cosim.fmu.scratch` for the folders of processes that died.
    """
    target = scratch.new_folder(info.path.stem)
    try:
        with zipsafe.open_archive(info.path) as archive:
            for member in archive.infolist():
                _extract_member(archive, member, target, info.name)
    except BaseException:
        remove(target)
        raise
    return target


def unpack(info: FmuInfo) -> tuple[Path, bool]:
    """The folder a plant of ``info`` runs from, and whether the plant owns it (removes it
    with :func:`remove` when closed): :func:`extract`'s new folder, or inside
    :func:`cosim.fmu.reuse.scope`, for an archive in the build record, the scope's folder
    of that SHA-256, unpacked once.

    Raises
    ------
    FmuError
        As :func:`extract`; or, unpacking for the scope, the archive's SHA-256 is no longer
        the one ``info`` was read from (the file changed in between).
    """
    shared = reuse.current()
    if shared is None or not built_here(info.sha256):
        return extract(info), True
    folder = shared.folders.get(info.sha256)
    if folder is None:
        folder = extract(info)
        now = sha256_of(info.path)
        if now != info.sha256:
            remove(folder)
            raise FmuError(f"changed since its description was read (SHA-256 {info.sha256} "
                           f"then, {now} now); expected the same archive: read it again",
                           fmu=info.name)
        shared.folders[info.sha256] = folder
    return folder, False


def _extract_member(archive: zipfile.ZipFile, member: zipfile.ZipInfo, target: Path,
                    fmu: str) -> None:
    dest = target.joinpath(*PurePosixPath(member.filename.replace("\\", "/")).parts)
    if member.is_dir():
        dest.mkdir(parents=True, exist_ok=True)
        return
    dest.parent.mkdir(parents=True, exist_ok=True)
    with open(dest, "wb") as out:
        zipsafe.inflate(archive, member, fmu, out.write)


def remove(folder: Path) -> None:
    scratch.remove(folder)


def validate(info: FmuInfo) -> list[str]:
    """fmpy's validation of the FMU (XML schema, variable names, model structure, start
    values, units); the XML only, the binary is not loaded. Empty when nothing is wrong."""
    from fmpy.validation import validate_fmu

    xml, names = _checked_xml(info.path)
    problems = [f'The file path "{n}" contains a backslash.' for n in names if "\\" in n]
    return problems + list(validate_fmu(xmlsafe.as_archive(xml)))
