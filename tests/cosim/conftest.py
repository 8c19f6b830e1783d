"""Fixtures of the vendor-FMU tests: test FMUs built from tests/cosim/models once per session,
crafted broken archives, the hostile corpus of tests/cosim/fmu/hostile.py, and a temporary
folder of a test's own for extraction folders (``tmp``).

Models without their own variables.toml (Planar2RME, ErrorAt1s, CrashAt05s, StatefulArm,
SleepAt05s, SpinAt05s, StallThenCrash, SlowStepAt05s) are the bundled plant with another
config.h or model.c; they get the bundled plant's generated variables.toml copied beside them here, in
a temporary folder that also holds the generated Planar2R model folder, whose equations
their C sources include (``#include "../Planar2R/model.c"``), and copies of the arm's tables
and kernels (compiled beside them).
VendorArm embeds the bundled arm and gets ``arm_indices.h``: where its payload's physical
parameters are in the arm's ``physical`` array.
"""

from __future__ import annotations

import shutil
import tempfile
import zipfile
from pathlib import Path

import pytest

from fmus.build import build_fmu
from fmus.bundled import bundled_model_dir
from fmus.generate import KERNEL_FILES
from fmus.variables import load_model
from tests.cosim.fmu import hostile

MODELS_DIR = Path(__file__).resolve().parent / "models"
VENDOR_PORTS = MODELS_DIR / "VendorArm" / "ports.toml"
#: Test model -> the FMI version it is built for.
MODELS = {"VendorArm": "3.0", "Planar2RME": "2.0", "ErrorAt1s": "2.0", "CrashAt05s": "2.0",
          "StatefulArm": "2.0", "SleepAt05s": "2.0", "SpinAt05s": "2.0",
          "StallThenCrash": "2.0", "Gain": "2.0", "SlowStepAt05s": "2.0"}


@pytest.fixture(scope="session")
def test_fmus(tmp_path_factory) -> dict[str, Path]:
    """Model name -> its FMU, built for this session."""
    sources, out = tmp_path_factory.mktemp("test-models"), tmp_path_factory.mktemp("test-fmus")
    bundled = bundled_model_dir("Planar2R")
    shutil.copytree(bundled, sources / "Planar2R")
    fmus = {}
    for name, version in MODELS.items():
        folder = sources / name
        shutil.copytree(MODELS_DIR / name, folder)
        if not (folder / "variables.toml").exists():
            shutil.copy(bundled / "variables.toml", folder)
        if name != "Gain":  # the arm's tables and kernels, compiled beside the model
            for part in ("robot_data.c", "robot_data.h", *KERNEL_FILES):
                shutil.copy(bundled / part, folder)
        if name == "VendorArm":
            (folder / "arm_indices.h").write_text(_arm_indices(bundled))
        fmus[name] = build_fmu(folder, out, version)
    return fmus


def _arm_indices(bundled: Path) -> str:
    """``#define ARM_TOOL_MASS k`` ...: the payload's entries of the arm's physical array."""
    table = load_model(bundled)
    lines = ["/* Written by tests/cosim/conftest.py: where the payload's parameters are. */"]
    for name in ("tool_mass", "tool_length", "tool_com", "tool_inertia", "tool_iyy"):
        field = table.variable(name).designator           # physical[k]
        lines.append(f"#define ARM_{name.upper()} {field[len('physical['):-1]}")
    return "\n".join(lines) + "\n"


def _rewrite(source: Path, target: Path, members: dict[str, bytes | None]) -> Path:
    """A copy of the archive ``source`` with ``members`` replaced (None: removed) or added."""
    with zipfile.ZipFile(source) as old, zipfile.ZipFile(target, "w") as new:
        for item in old.infolist():
            if item.filename not in members:
                new.writestr(item, old.read(item.filename))
        for name, data in members.items():
            if data is not None:
                new.writestr(name, data)
    return target


@pytest.fixture(scope="session")
def broken_fmus(bundled_fmus, tmp_path_factory) -> dict[str, Path]:
    """Crafted archives made from the bundled FMI 2.0 plant: ``truncated`` (its first half),
    ``traversal`` (an extra entry ``../escaped.txt``), ``missing_variable`` (xd2 renamed in
    its modelDescription.xml, so that the bundled port map names a variable it lacks)."""
    good, out = Path(bundled_fmus["2.0"]), tmp_path_factory.mktemp("broken-fmus")
    data = good.read_bytes()
    truncated = out / "truncated.fmu"
    truncated.write_bytes(data[: len(data) // 2])
    traversal = _rewrite(good, out / "traversal.fmu", {"../escaped.txt": b"outside\n"})
    with zipfile.ZipFile(good) as archive:
        xml = archive.read("modelDescription.xml").decode()
    assert xml.count('name="xd2"') == 1
    missing = _rewrite(good, out / "missing_variable.fmu",
                       {"modelDescription.xml": xml.replace('name="xd2"',
                                                            'name="xd2_measured"').encode()})
    return {"truncated": truncated, "traversal": traversal, "missing_variable": missing}


@pytest.fixture(scope="session")
def hostile_fmus(bundled_fmus, tmp_path_factory) -> dict[str, Path]:
    """The hostile corpus (:func:`tests.cosim.fmu.hostile.corpus`) made from the bundled
    FMI 2.0 plant."""
    return hostile.corpus(Path(bundled_fmus["2.0"]), tmp_path_factory.mktemp("hostile-fmus"))


@pytest.fixture
def tmp(tmp_path, monkeypatch):
    """A temporary folder of its own for this process and every process it starts."""
    folder = tmp_path / "tmp"
    folder.mkdir()
    monkeypatch.setenv("TMPDIR", str(folder))
    monkeypatch.setattr(tempfile, "tempdir", str(folder))
    return folder
