"""What a summary sweep's members share in one process: inside cosim.fmu.reuse.scope an FMU
is read once and the bundled one unpacked once, a changed FMU is read and unpacked anew, an
FMU robocosim did not build is unpacked for each plant; robocosim.tomlio parses a file once
per content; and the rows of a batch run in one scope are those of members each run alone
in a fresh process."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from cosim import fmu, scenario
from cosim.fmu import archive, reuse
from cosim.master.loop import run_metrics
from cosim.sweep import summary
from cosim.sweep.definition import Member
from fmus.build import build_fmu
from fmus.bundled import bundled_model_dir
from robocosim import tomlio
from robocosim.errors import FmuOpenError
from tests.cosim.conftest import _rewrite

SHORT = {"duration": 0.5, "error_window": [0.25, 0.5]}


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("robocosim-"))


def open_and_close(path: Path) -> None:
    fmu.open_plant(fmu.read_info(path), ["tau1"], ["q1"]).close()


def metrics_of(fmu_path: Path, **overrides) -> dict:
    sc = scenario.load("controller1", {**SHORT, "plant.fmu": str(fmu_path), **overrides})
    out = run_metrics(sc)
    out.pop("wall_s")
    return out


@pytest.fixture(scope="module")
def heavier(tmp_path_factory) -> Path:
    """The bundled plant built with a tool of 1.7 kg instead of 1.2 kg: another archive in
    the build record, whose runs differ from the bundled plant's."""
    out = tmp_path_factory.mktemp("heavier")
    return build_fmu(bundled_model_dir(), out, "2.0", start_values={"tool_mass": 1.7})


def test_a_scope_reads_and_unpacks_the_bundled_fmu_once(tmp, bundled_fmus, monkeypatch):
    reads = []
    checked = archive._checked_xml
    monkeypatch.setattr(archive, "_checked_xml", lambda p: reads.append(p) or checked(p))
    with reuse.scope():
        for _ in range(3):
            open_and_close(bundled_fmus["2.0"])
            (folder,) = leftovers(tmp)                 # kept between the plants
        assert fmu.read_info(bundled_fmus["2.0"]).path == Path(bundled_fmus["2.0"]).resolve()
    assert len(reads) == 1
    assert leftovers(tmp) == []                        # removed with the scope
    open_and_close(bundled_fmus["2.0"])
    assert len(reads) == 2 and leftovers(tmp) == []    # outside a scope: as before


def test_a_changed_fmu_is_read_and_unpacked_anew_inside_a_scope(tmp, bundled_fmus, heavier,
                                                                 tmp_path):
    path = tmp_path / "Planar2R.fmu"
    path.write_bytes(Path(bundled_fmus["2.0"]).read_bytes())
    alone = {name: metrics_of(name) for name in (path, heavier)}
    assert alone[path] != alone[heavier]
    with reuse.scope():
        first = metrics_of(path)
        path.write_bytes(heavier.read_bytes())         # the same file, other bytes
        second = metrics_of(path)
        assert len(leftovers(tmp)) == 2
    assert first == alone[path]
    assert second == alone[heavier]


def test_an_fmu_changed_after_its_description_was_read_is_not_unpacked(tmp, bundled_fmus,
                                                                        heavier, tmp_path):
    path = tmp_path / "Planar2R.fmu"
    path.write_bytes(Path(bundled_fmus["2.0"]).read_bytes())
    with reuse.scope():
        info = fmu.read_info(path)
        path.write_bytes(heavier.read_bytes())
        with pytest.raises(FmuOpenError, match="changed since its description was read"):
            fmu.open_plant(info, ["tau1"], ["q1"])
        assert leftovers(tmp) == []


def test_an_fmu_not_built_here_is_unpacked_for_each_plant(tmp, bundled_fmus, tmp_path):
    foreign = _rewrite(Path(bundled_fmus["2.0"]), tmp_path / "Planar2R.fmu",
                       {"documentation/extra.txt": b"not in the build record\n"})
    with reuse.scope():
        plant = fmu.open_plant(fmu.read_info(foreign), ["tau1"], ["q1"])
        assert len(leftovers(tmp)) == 1
        plant.close()
        assert leftovers(tmp) == []


# -- TOML files, once per content --------------------------------------------------------

def test_a_toml_file_is_parsed_once_per_content_and_each_reader_gets_its_own(tmp_path,
                                                                              monkeypatch):
    parsed = []
    loads = tomlio.loads_toml
    monkeypatch.setattr(tomlio, "loads_toml", lambda *a: parsed.append(a[1]) or loads(*a))
    path = tmp_path / "gains.toml"
    path.write_text("K = 30.0\nq = [0.25, 1.0]\n")
    first = tomlio.load_toml(path, ValueError)
    first["q"].append(99.0)
    assert tomlio.load_toml(path, ValueError) == {"K": 30.0, "q": [0.25, 1.0]}
    assert len(parsed) == 1
    path.write_text("K = 31.0\nq = [0.25, 1.0]\n")     # same size, one byte changed
    assert tomlio.load_toml(path, ValueError)["K"] == 31.0
    assert len(parsed) == 2


def test_toml_files_beyond_the_bound_are_forgotten(tmp_path, monkeypatch):
    monkeypatch.setattr(tomlio, "REMEMBERED", 2)
    monkeypatch.setattr(tomlio, "_PARSED", type(tomlio._PARSED)())
    for i in range(3):
        (tmp_path / f"{i}.toml").write_text(f"i = {i}\n")
        tomlio.load_toml(tmp_path / f"{i}.toml", ValueError)
    assert len(tomlio._PARSED) == 2


# -- the rows ------------------------------------------------------------------------------

_ALONE = """
import json, sys
from cosim import scenario
from cosim.master.loop import run_metrics
for overrides in json.loads(sys.argv[1]):
    metrics = run_metrics(scenario.load("controller1", overrides))
    metrics.pop("wall_s")
    print(json.dumps(metrics))
"""


def test_a_batch_in_one_scope_gives_the_rows_of_members_run_alone(bundled_fmus):
    varied = [[0.26, 1.05], [0.25, 1.04], [0.27, 1.06]]
    members = tuple(Member(index=i, id=f"m{i}", base="controller1", label="controller1",
                           law="controller1", overrides={**SHORT, "initial.q": q},
                           varied={"initial.q": q})
                    for i, q in enumerate(varied))
    results = summary.run_batch({"members": members, "base_sha256": {"controller1": "-"}})
    assert all(r["ran"] for r in results)
    done = subprocess.run([sys.executable, "-c", _ALONE,
                           json.dumps([m.overrides for m in members])],
                          capture_output=True, text=True, check=True, timeout=300)
    alone = [json.loads(line) for line in done.stdout.splitlines()]
    for result, metrics in zip(results, alone, strict=True):
        row = result["row"]
        for key, value in metrics.items():
            if key in row:
                assert row[key] == value, key
        assert row["max_err_m"] == metrics["max_err_m"] and row["status"] == "ok"
