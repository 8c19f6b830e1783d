"""Every kind of FMU robocosim builds (the bundled plant, a derived robot's plant, the
controller; FMI 2.0 and 3.0) builds again from its own sources/ alone: in an empty folder,
with only a C compiler and the FMI headers fmpy ships, following the file list of its
modelDescription.xml (FMI 2.0) or sources/buildDescription.xml (FMI 3.0). The result is the
shipped binary byte for byte, and steps to the same bits; fmpy's own CMake build of the
sources steps to the same bits too."""

from __future__ import annotations

import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.simulation import instantiate_fmu

from fmus import sources
from fmus.build import find_compiler, fmi_headers
from fmus.generate import identifier, plant_folder
from tests.controller.robots.arms import derived

STEPS = 200


@pytest.fixture(scope="module")
def kinds(bundled_fmus, controller_builds) -> dict[str, Path]:
    """Kind and FMI version -> an FMU of that kind built by robocosim."""
    arm = derived("vertical_2r")
    _, folder = plant_folder(arm.chain)
    out = {f"bundled-{v}": Path(bundled_fmus[v]) for v in ("2.0", "3.0")}
    for version, sub in (("2.0", "fmi2"), ("3.0", "fmi3")):
        out[f"derived-{version}"] = folder / sub / f"{identifier(arm.chain.name)}.fmu"
        out[f"controller-{version}"] = controller_builds.get("controller1", version).path
    return out


KINDS = [f"{k}-{v}" for k in ("bundled", "derived", "controller") for v in ("2.0", "3.0")]


def build_set(fmu: Path) -> tuple[list[str], list[str]]:
    """(files to compile, compiler options) as the FMU states them: FMI 3.0's
    buildDescription.xml, FMI 2.0's <SourceFiles> and the options of documentation/."""
    md = read_model_description(str(fmu))
    file_set = md.buildConfigurations[0].sourceFileSets[0]
    if md.fmiVersion == "3.0":
        with zipfile.ZipFile(fmu) as archive:
            text = archive.read("sources/buildDescription.xml").decode()
        options = text.split('compilerOptions="')[1].split('"')[0].split()
    else:
        with zipfile.ZipFile(fmu) as archive:
            page = archive.read("documentation/index.html").decode()
        options = list(sources.COMPILER_OPTIONS)
        assert " ".join(options) in page                  # the page names them
    return list(file_set.sourceFiles), options


def rebuild(fmu: Path, folder: Path) -> Path:
    """The binary compiled from ``fmu``'s sources/ alone, in the empty ``folder``."""
    folder.mkdir()
    with zipfile.ZipFile(fmu) as archive:
        for name in archive.namelist():
            if name.startswith("sources/") and not name.endswith("/"):
                (folder / name.removeprefix("sources/")).write_bytes(archive.read(name))
    files, options = build_set(fmu)
    assert sorted(files) == sorted(p.name for p in folder.glob("*.c"))   # every C file listed
    identifier_ = read_model_description(str(fmu)).coSimulation.modelIdentifier
    library = folder.parent / f"{identifier_}.so"
    subprocess.run([*find_compiler(), "-shared", "-fPIC", *options, "-I.",
                    "-I", str(fmi_headers()), *files, "-o", str(library), "-lm",
                    "-Wl,--disable-new-dtags,-rpath,$ORIGIN"],
                   cwd=folder, check=True, capture_output=True, timeout=300)
    return library


def shipped_binary(unzipdir: Path) -> Path:
    return next((unzipdir / "binaries").glob("*/*.so"))


def trace(unzipdir: Path, steps: int = STEPS) -> np.ndarray:
    """Every Float64 output at t_0 .. t_steps (as bits) with every Float64 input set to its
    start value plus a small swing before each step; h is the default experiment's step."""
    md = read_model_description(str(unzipdir))
    fmu = instantiate_fmu(str(unzipdir), md, "CoSimulation")
    v2 = md.fmiVersion == "2.0"
    if v2:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    get, set_ = (fmu.getReal, fmu.setReal) if v2 else (fmu.getFloat64, fmu.setFloat64)
    real = ("Real", "Float64")
    ins = [v for v in md.modelVariables if v.causality == "input" and v.type in real]
    outs = [v.valueReference for v in md.modelVariables
            if v.causality == "output" and v.type in real]
    h = float(md.defaultExperiment.stepSize)
    rows = [get(outs)]
    for k in range(steps):
        swing = [float(v.start) + 0.01 * np.sin(0.05 * k + i) for i, v in enumerate(ins)]
        set_([v.valueReference for v in ins], swing)
        fmu.doStep(k * h, h)
        rows.append(get(outs))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows).view(np.uint64)


@pytest.mark.parametrize("kind", KINDS)
def test_each_fmu_builds_from_its_sources_alone_to_the_shipped_bits(kind, kinds, tmp_path):
    fmu = kinds[kind]
    library = rebuild(fmu, tmp_path / "empty")
    shipped = Path(extract(str(fmu), unzipdir=str(tmp_path / "shipped")))
    assert library.read_bytes() == shipped_binary(shipped).read_bytes()
    rebuilt = Path(extract(str(fmu), unzipdir=str(tmp_path / "rebuilt")))
    shutil.copyfile(library, shipped_binary(rebuilt))
    expected = trace(shipped)
    assert expected.shape == (STEPS + 1, expected.shape[1]) and expected.shape[1] >= 4
    assert len(np.unique(expected[:, 0])) > 10                     # the outputs move
    np.testing.assert_array_equal(trace(rebuilt), expected)


@pytest.mark.skipif(shutil.which("cmake") is None, reason="fmpy's build needs cmake")
@pytest.mark.parametrize("kind", ["bundled-2.0", "controller-3.0"])
def test_fmpys_own_build_of_the_sources_steps_to_the_same_bits(kind, kinds, tmp_path):
    from fmpy.build import build_platform_binary

    fmu = kinds[kind]
    shipped = Path(extract(str(fmu), unzipdir=str(tmp_path / "shipped")))
    rebuilt = Path(extract(str(fmu), unzipdir=str(tmp_path / "rebuilt")))
    shutil.rmtree(rebuilt / "binaries")
    (tmp_path / "cmake").mkdir()
    build_platform_binary(str(rebuilt), build_dir=str(tmp_path / "cmake"))
    assert shipped_binary(rebuilt).is_file()                       # CMake's, not ours
    np.testing.assert_array_equal(trace(rebuilt), trace(shipped))


@pytest.mark.parametrize("kind", KINDS)
def test_binaries_load_their_neighbours_first(kind, kinds, tmp_path):
    readelf = shutil.which("readelf")
    if readelf is None:
        pytest.skip("readelf (binutils) is not installed")
    binary = shipped_binary(Path(extract(str(kinds[kind]), unzipdir=str(tmp_path / "x"))))
    dynamic = subprocess.run([readelf, "-d", str(binary)], capture_output=True, text=True,
                             check=True).stdout
    assert "(RPATH)" in dynamic and "Library rpath: [$ORIGIN]" in dynamic
