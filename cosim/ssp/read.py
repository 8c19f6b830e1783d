"""Reading an SSP archive: safe extraction, then the SSD and its parameter sets as a
:class:`~cosim.ssp.model.System`.

The archive is untrusted: members with absolute paths, ``..`` or symbolic links are refused
before anything is extracted, so are the declared sizes an FMU's archive may not have (zip
bombs: :mod:`cosim.fmu.zipsafe`), it is extracted into a private temporary folder, and the XML is
parsed with defusedxml (no entity expansion, no external references). Every malformed element
is an :class:`~robocosim.errors.SspError` naming it.
"""

from __future__ import annotations

import os
import stat

import zipfile
from pathlib import Path, PurePosixPath

from defusedxml import ElementTree as SafeET
from defusedxml.common import DefusedXmlException

from cosim.fmu import scratch, zipsafe
from cosim.fmu.archive import unsafe_member
from cosim.ssp.model import (KINDS, OSP, OSP_TYPE, ROBOCOSIM, ROBOCOSIM_TYPE, SSC, SSD,
                             SSD_NAME, SSV, TYPES, Component, Connection, Connector, Parameter,
                             System, Unit)
from robocosim.errors import FmuOpenError, SspError

__all__ = ["SspArchive", "open_ssp"]


class SspArchive:
    """An extracted SSP archive: ``system``, and ``path_of(source)`` for its members.

    Use as a context manager, or call :meth:`close` to remove the extracted files.
    """

    def __init__(self, path: Path, folder: Path, system: System, members: tuple[str, ...]):
        self.path, self.folder, self.system, self.members = path, folder, system, members

    def path_of(self, source: str) -> Path:
        """The extracted file of the archive path ``source``."""
        return self.folder / PurePosixPath(source)

    def close(self) -> None:
        scratch.remove(self.folder)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: The most components a system may have (each is an FMU instance, opened in turn).
MAX_COMPONENTS = 64

def _fail(where: str, message: str):
    raise SspError(f"{where}: {message}")


def _extract(path: Path) -> tuple[Path, tuple[str, ...]]:
    try:
        archive = zipfile.ZipFile(path)
    except FileNotFoundError:
        raise SspError(f"{path}: no such file (expected an .ssp archive)") from None
    except (zipfile.BadZipFile, OSError) as exc:
        raise SspError(f"{path}: not a readable zip archive ({exc}); expected an .ssp file") \
            from None
    with archive:
        for member in archive.infolist():
            why = unsafe_member(member)
            if why:
                _fail(str(path), f"archive member {member.filename!r} {why}; refusing it")
        try:                        # the bounds of an FMU's archive: no zip bomb
            zipsafe.check_members(archive, path.name)
        except FmuOpenError as exc:
            raise SspError(str(exc)) from None
        folder = scratch.new_folder(f"ssp_{path.stem}")   # owned, like an FMU's
        try:
            archive.extractall(folder)
        except (zipfile.BadZipFile, OSError, EOFError) as exc:
            scratch.remove(folder)
            raise SspError(f"{path}: cannot extract ({exc})") from None
        return folder, tuple(m.filename for m in archive.infolist() if not m.is_dir())


def _parse(path: Path, where: str):
    try:
        return SafeET.parse(path).getroot()
    except FileNotFoundError:
        _fail(where, "missing from the archive")
    except (SafeET.ParseError, DefusedXmlException) as exc:
        _fail(where, f"not well-formed or unsafe XML ({exc})")


def _number(text: str | None, where: str, attribute: str, default=None) -> float | None:
    if text is None:
        if default is None:
            _fail(where, f"missing attribute {attribute}; expected a number")
        return default
    try:
        return float(text)
    except ValueError:
        _fail(where, f"{attribute}={text!r}: expected a number")


def _connector(node, where: str) -> Connector:
    name, kind = node.get("name"), node.get("kind")
    if not name:
        _fail(where, "a connector without a name")
    where = f"{where}: connector {name!r}"
    if kind not in KINDS:
        _fail(where, f"kind {kind!r}: expected one of {list(KINDS)}")
    typed = [child for child in node if child.tag.startswith(f"{{{SSC}}}")
             and child.tag.split("}")[1] in TYPES]
    if not typed:
        return Connector(name, kind)
    return Connector(name, kind, typed[0].tag.split("}")[1], typed[0].get("unit"))


def parameter_set(root, where: str) -> tuple[Parameter, ...]:
    """The parameters of an ``ssv:ParameterSet`` element."""
    if root.tag != f"{{{SSV}}}ParameterSet":
        _fail(where, f"root element {root.tag!r}: expected ssv:ParameterSet")
    out = []
    for node in root.iter(f"{{{SSV}}}Parameter"):
        name = node.get("name")
        typed = [c for c in node if c.tag.startswith(f"{{{SSV}}}")]
        if not name or len(typed) != 1 or typed[0].tag.split("}")[1] not in TYPES:
            _fail(where, f"parameter {name!r}: expected a name and one of ssv:Real, "
                         "ssv:Integer, ssv:Boolean, ssv:String")
        kind, value = typed[0].tag.split("}")[1], typed[0].get("value")
        if value is None:
            _fail(where, f"parameter {name!r}: ssv:{kind} without a value")
        out.append(Parameter(name, kind, value, where, typed[0].get("unit")))
    return tuple(out)


def _member(folder: Path, source: str, where: str) -> Path:
    """The archive member a reference names: a relative path of the archive (no ``..``, not
    absolute, no URI) that is a regular file in the extracted folder; else SspError."""
    path = PurePosixPath(source)
    if (path.is_absolute() or ".." in path.parts or ":" in source or "\\" in source
            or not path.parts):
        _fail(where, f"parameter binding source outside the archive, {source!r}: expected "
                     "a file of the archive (a relative path inside it)")
    target = folder.joinpath(*path.parts)
    try:
        info = os.lstat(target)
    except OSError:
        _fail(where, f"parameter binding source {source!r}: the archive has no such file")
    if not stat.S_ISREG(info.st_mode):
        _fail(where, f"parameter binding source {source!r}: expected a regular file of the "
                     "archive")
    return target


def _bindings(node, folder: Path, where: str) -> tuple[Parameter, ...]:
    out: list[Parameter] = []
    for binding in node.iter(f"{{{SSD}}}ParameterBinding"):
        source = binding.get("source")
        if source:
            if binding.get("prefix"):
                _fail(where, f"parameter binding {source!r}: a prefix is not supported")
            out += parameter_set(_parse(_member(folder, source, where), source), source)
        else:
            inline = binding.find(f"{{{SSD}}}ParameterValues/{{{SSV}}}ParameterSet")
            if inline is not None:
                out += parameter_set(inline, f"{where}: inline parameter values")
    return tuple(out)


def _components(system_node, folder: Path) -> tuple[Component, ...]:
    elements = system_node.find(f"{{{SSD}}}Elements")
    if elements is not None and len(elements) > MAX_COMPONENTS:
        _fail(f"{SSD_NAME}: ssd:Elements", f"{len(elements)} components; expected at most "
                                           f"{MAX_COMPONENTS}")
    out = []
    for node in [] if elements is None else list(elements):
        tag = node.tag.split("}")[1]
        name = node.get("name")
        where = f"{SSD_NAME}: component {name!r}"
        if tag != "Component":
            _fail(where, f"ssd:{tag}: only components (FMUs) are supported, not sub-systems")
        if not name or not node.get("source"):
            _fail(where, "expected a name and a source (the FMU's path in the archive)")
        connectors = tuple(_connector(c, where) for c in node.iter(f"{{{SSD}}}Connector"))
        out.append(Component(name, node.get("source"), connectors,
                             _bindings(node, folder, where)))
    names = [c.name for c in out]
    for name in names:
        if names.count(name) > 1:
            _fail(f"{SSD_NAME}: component {name!r}", "the name is used twice")
    return tuple(out)


def _connections(system_node) -> tuple[Connection, ...]:
    out = []
    for node in system_node.iter(f"{{{SSD}}}Connection"):
        keys = ("startElement", "startConnector", "endElement", "endConnector")
        values = [node.get(k) for k in keys]
        where = f"{SSD_NAME}: connection {values[0]}.{values[1]} -> {values[2]}.{values[3]}"
        if not all(values):
            _fail(where, f"expected the attributes {', '.join(keys)}")
        lt = node.find(f"{{{SSC}}}LinearTransformation")
        factor = offset = None
        if lt is not None:
            factor = _number(lt.get("factor"), where, "factor", 1.0)
            offset = _number(lt.get("offset"), where, "offset", 0.0)
        out.append(Connection((values[0], values[1]), (values[2], values[3]), factor, offset))
    return tuple(out)


def _units(root) -> dict[str, Unit]:
    out = {}
    for node in root.iter(f"{{{SSC}}}Unit"):
        base = node.find(f"{{{SSC}}}BaseUnit")
        where = f"{SSD_NAME}: unit {node.get('name')!r}"
        attrs = {} if base is None else dict(base.attrib)
        try:
            exponents = {k: int(v) for k, v in attrs.items() if k not in ("factor", "offset")}
        except ValueError:
            _fail(where, f"BaseUnit exponents {attrs}: expected integers")
        out[node.get("name")] = Unit(node.get("name"), {k: v for k, v in exponents.items() if v},
                                     _number(attrs.get("factor"), where, "factor", 1.0),
                                     _number(attrs.get("offset"), where, "offset", 0.0))
    return out


def _experiment(root) -> tuple[float, float | None, float | None]:
    node = root.find(f"{{{SSD}}}DefaultExperiment")
    if node is None:
        return 0.0, None, None
    where = f"{SSD_NAME}: DefaultExperiment"
    step = None
    for annotation in node.iter(f"{{{SSC}}}Annotation"):
        fixed = annotation.find(f"{{{OSP}}}Algorithm/{{{OSP}}}FixedStepAlgorithm")
        if annotation.get("type") == OSP_TYPE and fixed is not None:
            step = _number(fixed.get("baseStepSize"), where, "baseStepSize")
    return (_number(node.get("startTime"), where, "startTime", 0.0),
            _number(node.get("stopTime"), where, "stopTime", None) if node.get("stopTime")
            else None, step)


def _origin(root) -> dict:
    """robocosim's annotation of an exported system: scenario, law, robot, error window."""
    for annotation in root.findall(f"{{{SSD}}}Annotations/{{{SSC}}}Annotation"):
        origin = annotation.find(f"{{{ROBOCOSIM}}}Origin")
        if annotation.get("type") == ROBOCOSIM_TYPE and origin is not None:
            window = origin.get("errorWindow")
            try:
                pair = tuple(float(t) for t in window.split()) if window else None
            except ValueError:
                pair = None
            return {"scenario": origin.get("scenario"), "law": origin.get("law"),
                    "robot": origin.get("robot"),
                    "error_window": pair if pair and len(pair) == 2 else None}
    return {}


def open_ssp(path: str | Path) -> SspArchive:
    """Extract and read the SSP archive ``path``.

    Raises
    ------
    SspError
        Not a readable archive, an unsafe member, a missing or malformed SSD or SSV.
    """
    path = Path(path).resolve()
    folder, members = _extract(path)
    try:
        root = _parse(folder / SSD_NAME, f"{path.name}: {SSD_NAME}")
        if root.tag != f"{{{SSD}}}SystemStructureDescription":
            _fail(SSD_NAME, f"root element {root.tag!r}: expected ssd:SystemStructureDescription")
        node = root.find(f"{{{SSD}}}System")
        if node is None:
            _fail(SSD_NAME, "no ssd:System element")
        start, stop, step = _experiment(root)
        system = System(node.get("name") or root.get("name") or path.stem,
                        _components(node, folder), _connections(node), _units(root),
                        node.get("description") or "", start, stop, step, **_origin(root))
    except BaseException:
        scratch.remove(folder)
        raise
    return SspArchive(path, folder, system, members)
