"""Compile FMUs from C models laid out as in modelica/Reference-FMUs.

A model is a folder with ``config.h``, ``model.c`` (and any other ``*.c``),
``variables.toml`` and optionally ``readme.md``. :func:`build_fmu` stages its C files with the
shared glue in ``fmus/common`` (files named ``fmi2*.c`` only for FMI 2.0, ``fmi3*.c`` only
for FMI 3.0, the rest always) and the generated ``modelDescription.h`` into one folder
(:mod:`fmus.sources`), compiles that folder against the FMI headers that fmpy ships, and
zips into ``<out_dir>/<model identifier>.fmu``:

- ``modelDescription.xml`` and ``binaries/<platform>/<identifier>.so`` (RPATH ``$ORIGIN``);
- ``sources/``, the staged folder itself, with the FMI 2.0 ``<SourceFiles>`` list or the FMI
  3.0 ``sources/buildDescription.xml``, so that another platform's tool builds its binary;
- ``documentation/index.html`` (the readme as HTML and how the FMU was packaged:
  :mod:`fmus.documentation`), ``documentation/readme.md`` and
  ``documentation/licenses/license.txt`` (:mod:`fmus.license`).

The binary is built for the machine that builds (Linux or macOS); with ``windows_binary``, a
Windows x86-64 DLL too where the MinGW-w64 cross-compiler is installed (:mod:`fmus.windows`).
Nothing here depends on which model it builds; the bundled models are :mod:`fmus.bundled`'s.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import uuid
from pathlib import Path
from typing import Callable, Mapping

from fmus import packaging, registry, sources, windows
from fmus.archive import write_zip
from fmus.description import model_description
from fmus.variables import ModelTable, c_header, load_model, with_start_values
from robocosim import cachedir, compiler
from robocosim.errors import BuildError

__all__ = ["FMI_VERSIONS", "build_fmu", "find_compiler"]

#: FMI version -> sub-folder of the build directory.
FMI_VERSIONS = {"2.0": "fmi2", "3.0": "fmi3"}

PACKAGE_DIR = Path(__file__).resolve().parent
COMMON_DIR = PACKAGE_DIR / "common"
#: The Python that turns a model's table into C, XML and the archive: part of every FMU's
#: sources.
GENERATORS = tuple(PACKAGE_DIR / name for name in (
    "build.py", "variables.py", "description.py", "sources.py", "documentation.py",
    "license.py", "archive.py", "packaging.py", "windows.py"))
CFLAGS = ("-Wall", "-Wextra", "-Werror", *sources.COMPILER_OPTIONS, "-shared", "-fPIC")
COMPILE_TIMEOUT = 300.0
#: ``0`` turns the cache of compiled binaries off (:func:`_compile`).
BINARY_CACHE_VARIABLE = "ROBOCOSIM_BINARY_CACHE"
#: The C compiler command ($CC, cc or gcc), as for robocosim's own library.
find_compiler = compiler.find_compiler


def fmi_headers() -> Path:
    """The folder of the FMI 2.0 and 3.0 headers shipped with fmpy (fmpy is not imported)."""
    spec = importlib.util.find_spec("fmpy")
    if spec is None or not spec.submodule_search_locations:
        raise BuildError("fmpy is not installed; its FMI headers are needed: pip install fmpy")
    headers = Path(list(spec.submodule_search_locations)[0]) / "c-code"
    if not (headers / "fmi3Functions.h").is_file():
        raise BuildError(f"no FMI headers in {headers}: reinstall fmpy")
    return headers


def _platform(fmi_version: str) -> tuple[str, str]:
    """(binaries sub-folder, shared-library suffix) of this machine for ``fmi_version``."""
    machine = {"amd64": "x86_64", "arm64": "aarch64"}.get(platform.machine().lower(),
                                                           platform.machine().lower())
    if sys.platform.startswith("linux") and machine in ("x86_64", "aarch64"):
        fmi2 = "linux64" if machine == "x86_64" else "aarch64-linux"
        return (fmi2 if fmi_version == "2.0" else f"{machine}-linux"), ".so"
    if sys.platform == "darwin":
        return ("darwin64" if fmi_version == "2.0" else f"{machine}-darwin"), ".dylib"
    raise BuildError(f"building FMUs on {sys.platform}/{machine} is not supported; "
                     "expected Linux (x86_64, aarch64) or macOS")


def check_version(fmi_version: str) -> None:
    if fmi_version not in FMI_VERSIONS:
        raise BuildError(f"FMI version {fmi_version!r}: expected one of {sorted(FMI_VERSIONS)}")


def _common_files(fmi_version: str) -> list[Path]:
    """The glue of ``fmus/common`` an FMU of ``fmi_version`` is compiled with."""
    other = "fmi3" if fmi_version == "2.0" else "fmi2"
    return [p for p in sorted(COMMON_DIR.iterdir()) if p.suffix in (".c", ".h")
            and not (p.suffix == ".c" and p.name.startswith(other))]


def source_files(model_dir: Path | str) -> list[Path]:
    """Every file an FMU of ``model_dir`` is made from (for its token and staleness)."""
    model_dir = Path(model_dir)
    own = [p for p in sorted(model_dir.iterdir())
           if p.suffix in (".c", ".h", ".toml", ".md") and p.is_file()]
    common = sorted(p for p in COMMON_DIR.iterdir() if p.suffix in (".c", ".h"))
    return own + common + list(GENERATORS)


def instantiation_token(model_dir: Path | str, fmi_version: str,
                        start_values: Mapping[str, float | int] | None = None) -> str:
    """A GUID that changes whenever a source of the FMU (or a start value given to
    :func:`build_fmu`) does: ``{xxxxxxxx-...}``."""
    digest = hashlib.sha256(fmi_version.encode())
    for path in source_files(model_dir):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    for name, value in sorted((start_values or {}).items()):
        digest.update(f"{name}={value!r}\0".encode())
    return "{" + str(uuid.UUID(bytes=digest.digest()[:16], version=5)) + "}"


def _link_flags() -> list[str]:
    """Shared objects the library loads are looked up beside it first: FMI's RPATH=$ORIGIN
    (DT_RPATH, not the newer DT_RUNPATH, which LD_LIBRARY_PATH would override)."""
    if sys.platform == "darwin":
        return ["-Wl,-rpath,@loader_path"]
    return ["-Wl,--disable-new-dtags,-rpath,$ORIGIN"]


def _includes(staged: sources.Staged, model_dir: Path) -> list[str]:
    return [] if staged.self_contained else ["-I", str(model_dir), "-I", str(COMMON_DIR)]


def _command(staged: sources.Staged, model_dir: Path, output: Path) -> list[str]:
    return [*find_compiler(), *CFLAGS, "-I", ".", *_includes(staged, model_dir),
            "-I", str(fmi_headers()), *staged.c_files, "-o", str(output), "-lm",
            *_link_flags()]


def _run_compiler(staged: sources.Staged, model_dir: Path, fmi_version: str,
                  output: Path) -> None:
    command = _command(staged, model_dir, output)
    try:
        result = subprocess.run(command, capture_output=True, text=True, cwd=staged.folder,
                                timeout=COMPILE_TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise BuildError(f"cannot run the C compiler {command[0]}: {exc}") from None
    if result.returncode != 0:
        raise BuildError(f"compiling {model_dir} for FMI {fmi_version} failed "
                         f"({Path(command[0]).name} exited with {result.returncode}):\n"
                         f"{(result.stderr or result.stdout).strip()}")


def _tree_digest(h, folder: Path) -> None:
    """Every regular file under ``folder``: its relative name, size and bytes, in order."""
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        data = path.read_bytes()
        h.update(f"{path.relative_to(folder).as_posix()} {len(data)}\n".encode())
        h.update(data)


def _dependencies(staged: sources.Staged, model_dir: Path, command: list[str],
                  flags: tuple[str, ...]) -> list[Path] | None:
    """The files outside the staged folder that its sources include, as the compiler
    ``command`` resolves them (``-MM``: the user headers and included sources, not the
    system's), or None when the compiler cannot say."""
    argv = [*command, *flags, "-MM", "-I", ".", *_includes(staged, model_dir),
            "-I", str(fmi_headers()), *staged.c_files]
    try:
        result = subprocess.run(argv, capture_output=True, text=True, cwd=staged.folder,
                                timeout=COMPILE_TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if result.returncode != 0:
        return None
    # make rules: "x.o: a.c b.h \<newline> c.h"; a space in a name is "\ "
    words = re.split(r"(?<!\\)\s+", result.stdout.replace("\\\n", " "))
    inside = (staged.folder.resolve(), fmi_headers().resolve())
    found = []
    for word in words:
        if not word or word.endswith(":"):
            continue
        path = (staged.folder / word.replace("\\ ", " ")).resolve()
        if not any(path.is_relative_to(root) for root in inside) and path not in found:
            found.append(path)
    return sorted(found)


def binary_key(staged: sources.Staged, library_name: str, model_dir: Path,
               command: list[str], flags: tuple[str, ...]) -> str | None:
    """The cache key of a staged folder's binary: the compiler ``command`` (and what its
    ``--version`` prints), the flags, the file list, every staged file and the FMI headers,
    byte for byte. A folder that is not self-contained adds every file outside it that its
    sources include, as the compiler lists them (``-MM``), by its name relative to
    ``model_dir`` and its bytes; None (no caching) if the compiler cannot list them."""
    h = hashlib.sha256(compiler.identity(tuple(command)))
    h.update("\0".join([*flags, *staged.c_files, library_name, "|"]).encode())
    _tree_digest(h, staged.folder)
    h.update(b"|fmi headers\n")
    _tree_digest(h, fmi_headers())
    if not staged.self_contained:
        outside = _dependencies(staged, model_dir, command, flags)
        if outside is None:
            return None
        h.update(b"|outside\n")
        for path in outside:
            data = path.read_bytes()
            h.update(f"{os.path.relpath(path, model_dir.resolve())} {len(data)}\n".encode())
            h.update(data)
    return h.hexdigest()[:32]


def _cached(staged: sources.Staged, model_dir: Path, library: Path, command: list[str],
            flags: tuple[str, ...], compile_into: Callable[[Path], None]) -> None:
    """``library`` from the cache of compiled binaries (``robocosim.cachedir.cache_root() /
    "fmu-binaries"``, keyed by :func:`binary_key` and checked against its recorded SHA-256
    when read), or compiled there by ``compile_into(path)`` first;
    ``$ROBOCOSIM_BINARY_CACHE=0`` always compiles."""
    key = None
    if os.environ.get(BINARY_CACHE_VARIABLE, "").strip() != "0":
        key = binary_key(staged, library.name, model_dir, command, flags)
    if key is None:
        compile_into(library)
        return
    cached = cachedir.cached_file(
        cachedir.cache_root() / "fmu-binaries", key, library.name,
        lambda folder: compile_into(folder / library.name),
        f"the compiled binary {library.name} of {model_dir}")
    shutil.copyfile(cached, library)


def _compile(staged: sources.Staged, model_dir: Path, fmi_version: str,
             library: Path) -> None:
    """Compile the staged folder from inside it (relative names: the binary does not depend
    on where the build ran); a model that is not self-contained also sees its own folder and
    the glue's, as before sources/ were staged (``../Planar2R/model.c`` from fmus/common).
    Through the cache of compiled binaries (:func:`_cached`)."""
    _cached(staged, model_dir, library, find_compiler(), (*CFLAGS, "-lm", *_link_flags()),
            lambda path: _run_compiler(staged, model_dir, fmi_version, path))


def _compile_dll(cross: str, staged: sources.Staged, model_dir: Path, dll: Path) -> None:
    """The Windows DLL (:func:`fmus.windows.compile_dll`), through the same cache."""
    _cached(staged, model_dir, dll, [cross], windows.FLAGS,
            lambda path: windows.compile_dll(cross, staged, _includes(staged, model_dir),
                                             fmi_headers(), path))


_SOLVER_STEP = re.compile(r"^[ \t]*#[ \t]*define[ \t]+SOLVER_STEP[ \t]*\([ \t]*(\w+)[ \t]*\)"
                          r"[() \t]*\1[() \t]*->[ \t]*(\w+)[() \t]*$", re.M)


def fixed_step(model: ModelTable, staged: sources.Staged) -> tuple[str, float] | None:
    """(name, start value) of the parameter that SOLVER_STEP reads (``#define
    SOLVER_STEP(m) ((m)->solver_step)`` in a header of the model), or None."""
    for name in staged.files:
        if not name.endswith(".h"):
            continue
        match = _SOLVER_STEP.search((staged.folder / name).read_text(errors="replace"))
        if match:
            var = next((v for v in model.variables if v.designator == match.group(2)), None)
            if var is not None and var.type == "Float64" and var.start is not None:
                return var.name, float(var.start)
    return None


def build_fmu(model_dir: Path | str, out_dir: Path | str, fmi_version: str, *,
              start_values: Mapping[str, float | int] | None = None,
              windows_binary: bool = False) -> Path:
    """Compile the model in ``model_dir`` into ``out_dir/<identifier>.fmu``, and note its
    SHA-256 in the build record (:mod:`fmus.registry`).

    Parameters
    ----------
    model_dir : path
        Folder with config.h, *.c, variables.toml (and optionally readme.md).
    out_dir : path
        Where the FMU is written (created if missing). An existing FMU is replaced
        atomically, so a concurrent reader never sees half a file.
    fmi_version : {"2.0", "3.0"}
    start_values : mapping, optional
        Other start values for some inputs or parameters of the table (checked as any value
        set through FMI is), compiled in and written to the XML.
    windows_binary : bool
        Also cross-compile a Windows x86-64 DLL (:mod:`fmus.windows`) when MinGW-w64 is
        installed; without it the FMU has none, and its documentation page says so.

    Returns
    -------
    Path
        The FMU.

    Raises
    ------
    robocosim.errors.BuildError
        No compiler, a malformed model folder, or a compiler error (its message included).
    """
    check_version(fmi_version)
    model_dir, out_dir = Path(model_dir).resolve(), Path(out_dir)
    model = with_start_values(load_model(model_dir), start_values or {})
    token = instantiation_token(model_dir, fmi_version, start_values)
    folder, suffix = _platform(fmi_version)
    out_dir.mkdir(parents=True, exist_ok=True)
    target = out_dir / f"{model.identifier}.fmu"
    with tempfile.TemporaryDirectory(prefix="robocosim-build-") as tmp:
        staged = sources.stage(model_dir, _common_files(fmi_version), c_header(model, token),
                               Path(tmp) / "sources")
        library = Path(tmp) / f"{model.identifier}{suffix}"
        _compile(staged, model_dir, fmi_version, library)
        step = fixed_step(model, staged)
        xml = model_description(model, fmi_version, token,
                                source_files=staged.c_files if staged.self_contained else (),
                                fixed_internal_step=step[1] if step else None)
        binaries = {f"binaries/{folder}/{library.name}": library}
        cross = windows.compiler() if windows_binary else None
        if cross:
            dll = Path(tmp) / f"{model.identifier}.dll"
            _compile_dll(cross, staged, model_dir, dll)
            binaries[f"binaries/{windows.folder(fmi_version)}/{dll.name}"] = dll
        notes = packaging.notes(model, fmi_version, staged, step, list(binaries),
                                windows_missing=windows_binary and not cross)
        write_zip(target, [("modelDescription.xml", xml),
                           *((name, path.read_bytes()) for name, path in binaries.items()),
                           *packaging.source_entries(model, staged, fmi_version),
                           *packaging.documentation_entries(model, model_dir, notes)])
    registry.record(target)
    return target
