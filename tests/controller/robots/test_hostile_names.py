"""Names built to break out of every context generated text has (a C comment, a C string, a
Python docstring and string, an identifier, an XML attribute, TOML and Markdown) reach
nothing that runs: the textbook 2R arm with every link, joint and the robot renamed so
derives, builds, validates, loads and runs exactly as the plainly named arm, and no payload
ran (each would create a file in the test's folder)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest

from controller import robots
from controller.robots import description
from controller.robots.description import Options
from cosim import api
from cosim.cli import main
from cosim.plant.derived import export
from tests.controller.robots.arms import URDFS

TEMPLATE = (URDFS / "textbook_2r.urdf").read_text(encoding="utf-8")
PLAIN = ("textbook_2r", "base", "link1", "link2", "tip", "joint1", "joint2", "tip_mount")


def payloads(sentinel: Path) -> list[str]:
    """One name per context; each runs ``touch SENTINEL-k`` if it escapes (each at most the
    128 characters a name may have)."""
    s = [f"{sentinel}{k}" for k in range(8)]
    return [
        # the robot name: out of a C comment into a constructor
        f'c*/__attribute__((constructor)) void p(){{system("touch {s[0]}");}}/*',
        # out of a Python docstring
        f'"""; __import__("os").system("touch {s[1]}"); """',
        # out of a C string literal and a printf format
        f'x"); }} {{ system("touch {s[2]}"); snprintf(m, n, "%s%n',
        # out of a Python string, single or double quoted, or an f-string
        f"' + __import__('os').system('touch {s[3]}') + '\" + {{exec('touch')}}",
        # out of an XML attribute and element, a TOML string, Markdown and HTML
        f'tip"/><script>touch {s[4]}</script><x a="\' = 1 [x] | `',
        # an identifier: C keywords, a macro and a leading digit
        "1 int #define j1 system",
        f"j2 $(touch {s[6]}) ; touch {s[6]}",
        "mount \ufb01 \u00b2 \u00e9 \\ ?? */ //",
    ]


def urdf_with(names) -> str:
    text = TEMPLATE
    for plain, name in sorted(zip(PLAIN, names), key=lambda p: -len(p[0])):
        text = text.replace(f'"{plain}"', quoteattr(name))
    return text


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    base = tmp_path_factory.mktemp("hostile")
    sentinel = base / "R"
    names = payloads(sentinel)
    folders = {}
    for label, chosen in (("plain", PLAIN), ("hostile", names)):
        path = base / f"{label}.urdf"
        path.write_text(urdf_with(chosen), encoding="utf-8")
        options = Options(task=("x", "y"), tip=chosen[4])
        folders[label] = export(description.read(path, options), base / label)
    return base, sentinel, names, folders


def _ran(base: Path, sentinel: Path) -> list[str]:
    return sorted(p.name for p in base.iterdir() if p.name.startswith(sentinel.name))


def test_the_names_are_kept_as_text_and_the_model_is_the_plain_ones(arms):
    base, sentinel, names, folders = arms
    plain, hostile = robots.load(folders["plain"]), robots.load(folders["hostile"])
    assert hostile.name == names[0] and hostile.joint_names == (names[5], names[6])
    for field in plain.data._fields:
        a, b = getattr(plain.data, field), getattr(hostile.data, field)
        assert np.array_equal(np.asarray(a), np.asarray(b)), field
    np.testing.assert_array_equal(plain.true_parameters(plain.physical_defaults)[0],
                                  hostile.true_parameters(hostile.physical_defaults)[0])
    model = (folders["hostile"] / "model.toml").read_text(encoding="utf-8")
    assert "touch" in model                       # the names are there, as TOML strings
    assert _ran(base, sentinel) == []


def _binary_shape(fmu: Path, tmp: Path) -> tuple[list[str], list[str]]:
    """The dynamic symbols (kind and name) and the section names of an FMU's Linux binary."""
    with zipfile.ZipFile(fmu) as z:
        member = next(n for n in z.namelist() if n.endswith(".so"))
        so = Path(z.extract(member, tmp))
    symbols = subprocess.run(["nm", "-D", str(so)], capture_output=True, text=True,
                             check=True).stdout
    sections = subprocess.run(["readelf", "-SW", str(so)], capture_output=True, text=True,
                              check=True).stdout
    kinds = sorted(" ".join(line.split()[-2:]) for line in symbols.splitlines() if line)
    names = sorted(re.findall(r"\]\s+(\.\S+)", sections))
    return kinds, names


@pytest.mark.skipif(shutil.which("nm") is None or shutil.which("readelf") is None,
                    reason="binutils (nm, readelf) are not installed")
def test_the_plant_fmus_validate_and_compile_to_the_plain_arms_symbols(arms, tmp_path):
    """A name that escaped into the C would add a call (system), a constructor
    (.init_array) or a symbol: the binaries have exactly the plain arm's symbols and
    sections, and the names appear in the sources only inside escaped string literals."""
    from tests.validation import validate_fmu

    base, sentinel, names, folders = arms
    for version in ("fmi2", "fmi3"):
        hostile = next((folders["hostile"] / version).glob("*.fmu"))
        plain = next((folders["plain"] / version).glob("*.fmu"))
        assert validate_fmu(str(hostile)) == [], hostile
        got = _binary_shape(hostile, tmp_path / f"h-{version}")
        want = _binary_shape(plain, tmp_path / f"p-{version}")
        assert got == want, version
        assert not any(k.endswith(" system") for k in got[0])
    for path in (folders["hostile"] / "fmu").iterdir():
        if path.suffix in (".c", ".h"):
            text = path.read_text(encoding="utf-8")
            outside = re.sub(r'"(?:[^"\\\n]|\\[0-7]{3}|\\.)*"', '""', text)
            # outside string literals a name is only an identifier ([A-Za-z0-9_]): no call,
            # no attribute, no comment closed
            assert not re.search(r"system\s*\(|\(constructor\)|\*/__attr|\$\(touch",
                                 outside), path.name
    assert _ran(base, sentinel) == []


def test_scenario_init_and_a_run_give_the_plain_arms_bits_and_run_nothing(arms, capsys):
    base, sentinel, _, folders = arms
    series = {}
    for label in ("plain", "hostile"):
        scenario = base / f"{label}.toml"
        assert main(["scenario", "init", str(folders[label]), "--law", "controller1",
                     "--out", str(scenario)]) == 0, capsys.readouterr().err
        run = api.run(api.load_scenario(scenario, {"duration": 1.0, "error_window": [0, 1]}),
                      base / f"run-{label}")
        assert run.status == "ok"
        json.loads((run.folder / "manifest.json").read_text())
        series[label] = run.timeseries().drop(columns=["wall_s"], errors="ignore")
        assert main(["report", str(run.folder)]) == 0
    np.testing.assert_array_equal(series["plain"].to_numpy(), series["hostile"].to_numpy())
    assert _ran(base, sentinel) == []


@pytest.mark.parametrize("name, problem", [
    ("a\nb", "control character"),
    ("x" * 129, "expected at most 128"),
    ("", "name"),
])
def test_a_name_that_cannot_be_shown_on_one_line_is_refused_at_the_description(
        name, problem, tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(TEMPLATE.replace('"link1"', quoteattr(name)), encoding="utf-8")
    with pytest.raises(Exception) as err:
        description.read(path, Options(task=("x", "y")))
    assert "\n" not in str(err.value)
    assert problem in str(err.value), str(err.value)


def test_the_exported_controller_fmu_of_the_hostile_arm_builds_loads_and_runs_nothing(
        arms, capsys):
    """The controller FMU's own sources (config.h, variables.toml, robot_data.c) once held
    the robot's name in a C comment: a name closing it put a constructor into the binary."""
    from tests.validation import validate_fmu

    base, sentinel, _, folders = arms
    scenario = base / "export-hostile.toml"
    assert main(["scenario", "init", str(folders["hostile"]), "--law", "controller1",
                 "--out", str(scenario)]) == 0, capsys.readouterr().err
    exported = api.export(api.load_scenario(scenario), base / "export")
    assert validate_fmu(str(exported.controller)) == []
    with zipfile.ZipFile(exported.controller) as z:
        for name in z.namelist():
            if name.endswith((".c", ".h")):
                text = z.read(name).decode("utf-8")
                outside = re.sub(r'"(?:[^"\\\n]|\\[0-7]{3}|\\.)*"', '""', text)
                assert not re.search(r"system\s*\(|\(constructor\)|\*/__attr", outside), name
    run = api.run_system(exported.system, base / "run-export", stop_time=0.05, report=False)
    assert run.status == "ok"
    assert _ran(base, sentinel) == []
