"""An FMU's ``sources/``: the C files it is compiled from, laid out flat, and how to build them.

:func:`stage` copies into one folder the model folder's ``*.c`` and ``*.h``, the shared glue
of ``fmus/common`` for the FMI version and the generated ``modelDescription.h``. The build
compiles that folder and nothing else, from inside it, so the ``sources/`` shipped are by
construction what the binary was made from, and anyone with a C compiler and the FMI headers
(which the standard leaves out) rebuilds it: the FMI 2.0 ``<SourceFiles>`` list and the FMI
3.0 ``sources/buildDescription.xml`` (:func:`build_description`) name the files to compile.

A model whose sources include a file outside its folder (``#include "../Other/model.c"``,
as some test models do) is not self-contained: it is compiled from the staged folder with its
own folder on the include path, and its FMU carries no ``sources/``, since they would not
build. Two files of one name (in the model folder and the glue, or a model file named like
the generated header) are refused: flat, one would hide the other.
"""

from __future__ import annotations

import re
import shutil
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from robocosim.errors import BuildError

__all__ = ["Staged", "stage", "build_description", "FMI_HEADERS", "COMPILER_OPTIONS",
           "LANGUAGE"]

#: The headers an importer brings (the standard keeps them out of sources/).
FMI_HEADERS = frozenset({"fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h",
                         "fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h"})
#: The options that the results depend on: optimisation, and no fused multiply-add (the C
#: laws are held to robocosim's numba laws to the bit); the FMI functions are the only
#: symbols exported (robocosim's robot kernels, RC_API, stay hidden inside an FMU).
COMPILER_OPTIONS = ("-O2", "-ffp-contract=off", "-fvisibility=hidden", "-DRC_API=")
#: The sources use C11 (_Static_assert, _Generic).
LANGUAGE = "C11"
GENERATED_HEADER = "modelDescription.h"
_QUOTED_INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)


@dataclass(frozen=True)
class Staged:
    """A staged sources folder: every file, the ones to compile, and whether it builds alone
    (``outside`` lists the includes that leave it)."""

    folder: Path
    files: tuple[str, ...]
    c_files: tuple[str, ...]
    outside: tuple[str, ...]

    @property
    def self_contained(self) -> bool:
        return not self.outside


def _model_files(model_dir: Path) -> list[Path]:
    return [p for p in sorted(model_dir.iterdir())
            if p.suffix in (".c", ".h") and p.is_file()]


def stage(model_dir: Path, common: list[Path], header: str, folder: Path) -> Staged:
    """Copy the model's C files, the glue ``common`` and the generated ``header`` into
    ``folder`` (created).

    Raises
    ------
    BuildError
        Two files of one name.
    """
    own = _model_files(model_dir)
    names: dict[str, Path] = {}
    for path in own + common:
        if path.name in names or path.name == GENERATED_HEADER:
            other = names.get(path.name)
            raise BuildError(
                f"{model_dir}: {path.name} " + (f"is both {other} and {path}" if other else
                "is the header the build generates from variables.toml") +
                "; the FMU's sources/ is one flat folder: expected another name")
        names[path.name] = path
    folder.mkdir(parents=True, exist_ok=True)
    for name, path in names.items():
        shutil.copyfile(path, folder / name)
    (folder / GENERATED_HEADER).write_text(header, encoding="utf-8")
    files = tuple(sorted([*names, GENERATED_HEADER], key=str.lower))
    outside = []
    for name in files:
        text = (folder / name).read_text(encoding="utf-8", errors="replace")
        outside += [f"{name}: {target}" for target in _QUOTED_INCLUDE.findall(text)
                    if target not in names and target != GENERATED_HEADER
                    and target not in FMI_HEADERS]
    c_files = tuple(sorted((n for n in names if n.endswith(".c")), key=str.lower))
    return Staged(folder, files, c_files, tuple(outside))


def build_description(identifier: str, c_files: tuple[str, ...]) -> bytes:
    """The FMI 3.0 ``sources/buildDescription.xml`` of a staged folder: one build
    configuration for every platform, the files to compile, the options, libm."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    config = ET.SubElement(root, "BuildConfiguration", {
        "modelIdentifier": identifier,
        "description": "Compile every source file into one shared library "
                       f"{identifier}.{{so,dylib,dll}} with sources/ and the FMI 3.0 headers "
                       "on the include path"})
    files = ET.SubElement(config, "SourceFileSet", {
        "language": LANGUAGE, "compiler": "gcc", "compilerOptions": " ".join(COMPILER_OPTIONS)})
    for name in c_files:
        ET.SubElement(files, "SourceFile", {"name": name})
    ET.SubElement(files, "IncludeDirectory", {"name": "."})
    ET.SubElement(config, "Library", {
        "name": "m", "external": "true",
        "description": "The C math library, where the platform has one apart from its C "
                       "library (gcc: -lm)"})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n"
