"""What an FMU carries besides modelDescription.xml and its binaries: ``sources/`` (with the
FMI 3.0 buildDescription.xml), ``documentation/index.html`` with the readme and the notes of
how the FMU was packaged, ``documentation/readme.md`` and the license.
"""

from __future__ import annotations

from pathlib import Path

from fmus import sources, windows
from fmus.documentation import index_html
from fmus.license import LICENSE_TXT
from fmus.variables import ModelTable

__all__ = ["source_entries", "documentation_entries", "notes"]


def source_entries(model: ModelTable, staged: sources.Staged, fmi_version: str):
    """The archive entries of ``sources/`` (none for a model that is not self-contained)."""
    if not staged.self_contained:
        return []
    entries = [(f"sources/{name}", (staged.folder / name).read_bytes()) for name in staged.files]
    if fmi_version == "3.0":
        entries.append(("sources/buildDescription.xml",
                        sources.build_description(model.identifier, staged.c_files)))
    return entries


def _binaries(binaries: list[str], windows_missing: bool) -> list[str]:
    lines = [f"- Binary: `{binaries[0]}`, built on the platform that built the FMU."]
    if len(binaries) > 1:
        lines.append(f"- Binary: `{binaries[1]}`, Windows x86-64, cross-compiled from "
                     "`sources/` by MinGW-w64 with the same options; robocosim does not run "
                     "it, and its C library may round sin, cos and sqrt differently.")
    elif windows_missing:
        lines.append(f"- No Windows binary: the MinGW-w64 cross-compiler ({windows.COMPILER})"
                     " was not installed where this FMU was built.")
    lines.append("- Any other platform: build the binary from `sources/`.")
    return lines


def _sources(model: ModelTable, fmi_version: str, staged: sources.Staged) -> list[str]:
    if not staged.self_contained:
        return ["- Sources: none; the model's C includes files outside its folder ("
                + "; ".join(f"`{o}`" for o in staged.outside) + ")."]
    where = ("the `<SourceFiles>` of modelDescription.xml" if fmi_version == "2.0"
             else "`sources/buildDescription.xml`")
    options = " ".join(sources.COMPILER_OPTIONS)
    return [f"- Sources: `sources/` holds every file the binary was compiled from. Compile "
            f"the files listed in {where} into one shared library named `{model.identifier}` "
            f"with `sources/` and the FMI {fmi_version} headers on the include path and the "
            f"options `{options}` (without `-ffp-contract=off` a compiler may fuse "
            "multiply-adds and change the results in their last bits), for example:", "",
            f"    cd sources && cc -shared -fPIC {options} -I. -I<FMI headers> "
            f"{' '.join(staged.c_files)} -o {model.identifier}.so -lm -Wl,-rpath,'$ORIGIN'",
            ""]


def notes(model: ModelTable, fmi_version: str, staged: sources.Staged,
          step: tuple[str, float] | None, binaries: list[str],
          windows_missing: bool = False) -> str:
    """The Markdown the build adds below the readme: binaries, step rule, sources, license."""
    kinds = " and ".join(k for c, k in (("CO_SIMULATION", "Co-Simulation"),
                                         ("MODEL_EXCHANGE", "Model Exchange"))
                         if c in model.capabilities)
    lines = ["## How this FMU is packaged", "",
             f"Built by robocosim (fmus/build.py): FMI {fmi_version}, {kinds}.", "",
             *_binaries(binaries, windows_missing)]
    if "CO_SIMULATION" in model.capabilities:
        rule = (f"a whole number of `{step[0]}` ({step[1]!r} s at its start value)" if step
                else "a whole number of the model's fixed solver step")
        lines.append(f"- Co-Simulation: every communication step must be {rule}; another "
                     "step size is refused with an error. Keep the step size constant "
                     "(canHandleVariableCommunicationStepSize is false).")
    lines += _sources(model, fmi_version, staged)
    lines.append("- License: `documentation/licenses/license.txt`.")
    return "\n".join(lines) + "\n"


def documentation_entries(model: ModelTable, model_dir: Path, page_notes: str):
    """index.html (the readme and ``page_notes``), the readme itself and the license."""
    readme = model_dir / "readme.md"
    text = readme.read_text(encoding="utf-8", errors="replace") if readme.is_file() else None
    page = index_html(f"{model.identifier}: {model.description}", text, page_notes)
    entries = [("documentation/index.html", page)]
    if text is not None:
        entries.append(("documentation/readme.md", readme.read_bytes()))
    return entries + [("documentation/licenses/license.txt", LICENSE_TXT.encode())]
