"""What an FMU carries besides its binary, and what it declares: documentation/index.html
(the readme, escaped), the license, sources/ (or why not), the step-size declarations, the
file modes; and the build's refusals of a model folder it cannot package."""

from __future__ import annotations

import os
import shutil
import stat
import zipfile
from html.parser import HTMLParser
from pathlib import Path

import pytest
from fmpy import read_model_description
from tests.validation import validate_fmu

from fmus import build, bundled
from fmus.build import build_fmu
from fmus.documentation import index_html, markdown_html
from robocosim.errors import BuildError

DECAY = Path(__file__).parent / "models" / "Decay"
GAIN = Path(__file__).parents[1] / "cosim" / "models" / "Gain"


class Page(HTMLParser):
    """The tags and the text of an HTML page."""

    def __init__(self, data: str):
        super().__init__()
        self.tags, self.text = [], []
        self.feed(data)

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)

    def handle_data(self, data):
        self.text.append(data)


def members(fmu) -> dict[str, bytes]:
    with zipfile.ZipFile(fmu) as archive:
        return {i.filename: archive.read(i) for i in archive.infolist()}


def model_copy(tmp_path, source=DECAY, name="Model") -> Path:
    folder = tmp_path / name
    shutil.copytree(source, folder)
    return folder


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_every_fmu_carries_its_documentation_page_readme_and_license(version, bundled_fmus,
                                                                    controller_builds):
    for fmu in (bundled_fmus[version], controller_builds.get("controller1", version).path):
        files = members(fmu)
        page = Page(files["documentation/index.html"].decode())
        readme = files["documentation/readme.md"].decode()
        title = next(line for line in readme.splitlines() if line.startswith("# "))[2:]
        assert title in "".join(page.text) and "h1" in page.tags and "script" not in page.tags
        assert "How this FMU is packaged" in "".join(page.text)
        license_ = files["documentation/licenses/license.txt"].decode()
        assert "BSD 3-Clause License" in license_ and "robocosim" in license_
        assert validate_fmu(str(fmu)) == []


def test_the_readme_reaches_the_page_escaped(tmp_path):
    model = model_copy(tmp_path)
    (model / "readme.md").write_bytes(
        "<!-- Generated: do not edit. -->\n# Decay <b>bold</b> & co\n\n"
        "A paragraph with `<script>alert(1)</script>` and <script>alert(2)</script>, "
        "**strong**, \u00e9.\n\n<u>before</u> `a span`\n\n| a | b |\n|---|---|\n| <i>x</i> | `y` |\n\n- one\n- two\n\n"
        "    code <here>\n\n```\n<img src=x onerror=alert(3)>\n```\n".encode()
        + b"Bytes that are not UTF-8: \xff\xfe\n")
    files = members(build_fmu(model, tmp_path / "out", "2.0"))
    html = files["documentation/index.html"].decode()
    page = Page(html)
    assert set(page.tags) <= {"html", "head", "meta", "title", "style", "body", "h1", "h2",
                              "p", "code", "strong", "table", "tr", "th", "td", "ul", "li",
                              "pre"}
    assert "<script>" not in html and "<img" not in html and "<b>" not in html
    assert "&lt;script&gt;alert(2)&lt;/script&gt;" in html
    assert "<code>&lt;script&gt;alert(1)&lt;/script&gt;</code>" in html
    assert "<h1>Decay &lt;b&gt;bold&lt;/b&gt; &amp; co</h1>" in html
    assert "<p>&lt;u&gt;before&lt;/u&gt; <code>a span</code></p>" in html
    assert "<td>&lt;i&gt;x&lt;/i&gt;</td><td><code>y</code></td>" in html
    assert "<pre><code>code &lt;here&gt;</code></pre>" in html
    assert "Generated: do not edit" not in html
    assert "\u00e9" in html and "\ufffd" in html            # not UTF-8: replaced, not fatal
    assert files["documentation/readme.md"].endswith(b"\xff\xfe\n")   # the readme as it is


def test_a_model_without_a_readme_still_gets_a_page(tmp_path):
    files = members(build_fmu(DECAY, tmp_path, "3.0"))
    assert "documentation/readme.md" not in files
    assert "How this FMU is packaged" in files["documentation/index.html"].decode()


def test_markdown_blocks():
    out = markdown_html("## T\n\n1. a\n   more\n2. b\n\ntext\nwraps\n\n* x\n")
    assert out == ("<h2>T</h2>\n<ol>\n<li>a more</li>\n<li>b</li>\n</ol>\n"
                   "<p>text wraps</p>\n<ul>\n<li>x</li>\n</ul>")
    assert index_html("<t>", None, "x").decode().count("<title>&lt;t&gt;</title>") == 1


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_sources_are_listed_where_the_version_says(version, bundled_fmus):
    files = members(bundled_fmus[version])
    c_files = sorted(n.removeprefix("sources/") for n in files if n.startswith("sources/")
                     and n.endswith(".c"))
    md = read_model_description(str(bundled_fmus[version]))
    assert sorted(md.buildConfigurations[0].sourceFileSets[0].sourceFiles) == c_files
    assert "sources/modelDescription.h" in files and "sources/fmi2Functions.h" not in files
    other = "fmi3" if version == "2.0" else "fmi2"
    assert not any(n.startswith(f"sources/{other}") for n in files)
    assert ("sources/buildDescription.xml" in files) == (version == "3.0")
    xml = files["modelDescription.xml"].decode()
    assert ("<SourceFiles>" in xml) == (version == "2.0")


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_step_size_declarations_say_what_the_fmu_does(version, bundled_fmus, controller_builds,
                                                      tmp_path):
    plant = read_model_description(str(bundled_fmus[version])).coSimulation
    ctrl = read_model_description(str(controller_builds.get("controller1", version).path))
    for cs in (plant, ctrl.coSimulation):
        assert cs.canHandleVariableCommunicationStepSize is False
    if version == "3.0":
        assert float(plant.fixedInternalStepSize) == 0.001                 # solver_step
        assert float(ctrl.coSimulation.fixedInternalStepSize) == 0.005     # sample_period
        slower = build_fmu(bundled.bundled_model_dir(), tmp_path, "3.0",
                           start_values={"solver_step": 0.0025})
        assert float(read_model_description(str(slower)).coSimulation
                     .fixedInternalStepSize) == 0.0025
    else:
        assert "fixedInternalStepSize" not in members(bundled_fmus[version])[
            "modelDescription.xml"].decode()


def test_the_fixed_step_is_the_parameter_solver_step_reads_or_none(tmp_path):
    model = model_copy(tmp_path, GAIN)
    md = read_model_description(str(build_fmu(model, tmp_path / "a", "3.0")))
    step = next(float(v.start) for v in md.modelVariables if v.name == "solver_step")
    assert float(md.coSimulation.fixedInternalStepSize) == step
    config = model / "config.h"
    text = config.read_text()
    assert "#define SOLVER_STEP(m) ((m)->solver_step)" in text
    config.write_text(text.replace("#define SOLVER_STEP(m) ((m)->solver_step)",
                                   "#define SOLVER_STEP(m) (0.001)"))   # no parameter: none
    fmu = build_fmu(model, tmp_path / "b", "3.0")
    assert read_model_description(str(fmu)).coSimulation.fixedInternalStepSize is None


def test_a_model_including_files_outside_its_folder_ships_no_sources(tmp_path):
    model = model_copy(tmp_path)
    (tmp_path / "shared.h").write_text("#define DECAY_SHARED 1\n")
    source = model / "model.c"
    source.write_text('#include "../shared.h"\n' + source.read_text())
    files = members(build_fmu(model, tmp_path / "out", "3.0"))
    assert not any(n.startswith("sources/") for n in files)
    page = files["documentation/index.html"].decode()
    assert "Sources: none" in page and "model.c: ../shared.h" in page


@pytest.mark.parametrize("name", ["instance.c", "model.h", "modelDescription.h"])
def test_a_model_file_named_like_the_glue_or_the_generated_header_is_refused(name, tmp_path):
    model = model_copy(tmp_path)
    (model / name).write_text("/* shadows the glue */\n")
    with pytest.raises(BuildError, match=rf"{name}.*sources/ is one flat folder"):
        build_fmu(model, tmp_path / "out", "2.0")
    assert not (tmp_path / "out" / "Decay.fmu").exists()


def test_every_archive_written_has_one_file_mode_and_entry_mode(tmp_path, monkeypatch):
    from cosim import api

    previous = os.umask(0o027)
    try:
        built = build_fmu(DECAY, tmp_path / "built", "2.0")
        e = api.export(api.load_scenario("controller1"), tmp_path / "export")
    finally:
        os.umask(previous)
    for path in (built, e.controller, e.plant, e.system):
        assert stat.S_IMODE(path.stat().st_mode) == 0o640, path       # 0666 less the umask
        with zipfile.ZipFile(path) as archive:
            assert {i.external_attr >> 16 for i in archive.infolist()} == {0o644}
            assert {i.date_time for i in archive.infolist()} == {(1980, 1, 1, 0, 0, 0)}
    assert not list((tmp_path / "export").glob(".*partial"))
