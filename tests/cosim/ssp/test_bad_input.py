"""Bad SSP input: each gets one clear error naming the element, before anything runs."""

from __future__ import annotations

import re
import zipfile

import pytest

from cosim import api
from cosim.cli import main
from cosim.ssp.model import Component, Connection, Connector
from cosim.ssp.read import open_ssp
from cosim.ssp.write import write_ssp
from robocosim.errors import SspError
from tests.cosim.ssp.conftest import rewrite_ssp

SSD = "SystemStructure.ssd"


def refused(ssp, match: str, tmp_path) -> None:
    with pytest.raises(SspError, match=match):
        api.run_system(ssp, tmp_path / "run", report=False)
    assert not (tmp_path / "run").exists()


def test_a_missing_fmu_is_named_with_what_the_archive_holds(exported, tmp_path):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", remove=("resources/plant.fmu",))
    refused(ssp, r"component 'plant': its FMU 'resources/plant.fmu' is not in x.ssp; the "
                 r"archive holds \['resources/controller.fmu'\]", tmp_path)


def test_a_connection_to_an_unknown_connector_is_named(exported, tmp_path):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", {SSD: (
        'endElement="controller" endConnector="q1"', 'endElement="controller" endConnector="q9"')})
    refused(ssp, r"connection plant.q1 -> controller.q9: component 'controller' has no "
                 r"connector 'q9'; expected one of \['q1', ", tmp_path)


def test_a_connector_the_fmu_lacks_is_named(exported, tmp_path):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", {SSD: (
        '<ssd:Connector name="xd2" kind="output">', '<ssd:Connector name="xd3" kind="output">')})
    refused(ssp, r"component 'plant': connector 'xd3': plant.fmu has no variable of that name",
            tmp_path)


def test_a_unit_mismatch_on_a_connection_is_named(exported, tmp_path):
    with open_ssp(exported().system) as archive:
        s = archive.system
        links = tuple(Connection(("plant", "x1"), ("controller", "q1")) if c.end ==
                      ("controller", "q1") else c for c in s.connections)
        from dataclasses import replace

        fmus = {c.source: archive.path_of(c.source) for c in s.components}
        ssp = write_ssp(replace(s, connections=links), fmus, tmp_path / "x.ssp")
    refused(ssp, r"connection plant.x1 -> controller.q1: unit mismatch: 'm' against 'rad'",
            tmp_path)


def test_a_connector_unit_other_than_the_fmus_is_named(exported, tmp_path):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", {SSD: (
        '<ssd:Connector name="q1" kind="output">\n            <ssc:Real unit="rad" />',
        '<ssd:Connector name="q1" kind="output">\n            <ssc:Real unit="m" />')})
    refused(ssp, r"component 'plant': connector 'q1': unit 'm', but plant.fmu declares 'rad'",
            tmp_path)


def test_an_algebraic_loop_of_direct_feedthrough_is_named(exported, test_fmus, tmp_path):
    gains = [Component(name, "resources/gain.fmu", tuple(
        Connector(n, kind, "Real", "N.m") for n, kind in (("u1", "input"), ("y1", "output"))))
        for name in ("a", "b")]
    with open_ssp(exported().system) as archive:
        s = archive.system
        from dataclasses import replace

        loop = (Connection(("a", "y1"), ("b", "u1")), Connection(("b", "y1"), ("a", "u1")))
        system = replace(s, components=(*s.components, *gains),
                         connections=s.connections + loop)
        fmus = {c.source: archive.path_of(c.source) for c in s.components}
        ssp = write_ssp(system, {**fmus, "resources/gain.fmu": test_fmus["Gain"]},
                        tmp_path / "x.ssp")
    refused(ssp, r"algebraic loop of direct feedthrough: (a.y1 -> b.u1, which b.y1 depends on; "
                 r"b.y1 -> a.u1, which a.y1 depends on|b.y1 -> a.u1, which a.y1 depends on; "
                 r"a.y1 -> b.u1, which b.y1 depends on);", tmp_path)


def test_undeclared_dependencies_count_as_feedthrough(exported, tmp_path):
    """Without ``dependencies`` FMI reads the plant's outputs as depending on its inputs."""
    with zipfile.ZipFile(exported().plant) as fmu:
        xml = fmu.read("modelDescription.xml").decode()
    stripped = re.sub(r' dependencies="[^"]*"', "", xml)
    plant = rewrite_ssp(exported().plant, tmp_path / "plant.fmu",
                        {"modelDescription.xml": (xml, stripped)})
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", remove=("resources/plant.fmu",),
                      add={"resources/plant.fmu": plant.read_bytes()})
    refused(ssp, r"algebraic loop of direct feedthrough: controller.tau1 -> plant.tau1, which "
                 r"plant.q1 depends on; plant.q1 -> controller.q1, which controller.tau1 "
                 r"depends on; .*an output without declared dependencies depends on every "
                 r"input", tmp_path)


@pytest.mark.parametrize("old, new, message", [
    ('<ssv:Parameter name="K[1,1]">\n      <ssv:Real value="30.0" unit="N.m.s/rad" />',
     '<ssv:Parameter name="K[1,1]">\n      <ssv:Integer value="30" />',
     r"parameter 'K\[1,1\]' of component 'controller' \(in resources/controller.ssv\): "
     r"expected an ssv:Real value \(controller.fmu declares K\[1,1\] as Real\), got "
     r"ssv:Integer"),
    ('<ssv:Real value="10.0" unit="1/s" />', '<ssv:Real value="ten" unit="1/s" />',
     r"parameter 'alpha' of component 'controller' .*: value 'ten' is not a valid Real"),
    ('<ssv:Parameter name="projection.enabled">\n      <ssv:Integer value="0" />',
     '<ssv:Parameter name="projection.enabled">\n      <ssv:Boolean value="false" />',
     r"parameter 'projection.enabled' .*: expected an ssv:Integer value"),
    ('<ssv:Parameter name="projection.enabled">\n      <ssv:Integer value="0" />',
     '<ssv:Parameter name="projection.enabled">\n      <ssv:Integer value="18446744073709551616" />',
     r"parameter 'projection.enabled' .*: value '18446744073709551616' does not fit a 32-bit "
     r"Integer"),
    ('<ssv:Parameter name="projection.enabled">\n      <ssv:Integer value="0" />',
     '<ssv:Parameter name="projection.enabled">\n      <ssv:Integer value="2147483648" />',
     r"does not fit a 32-bit Integer \(expected -2147483648 to 2147483647\)"),
    ('<ssv:Real value="10.0" unit="1/s" />', '<ssv:Real value="nan" unit="1/s" />',
     r"parameter 'alpha' of component 'controller' .*: value 'nan': expected a finite Real"),
])
def test_a_parameter_value_of_the_wrong_type_is_named(old, new, message, exported, tmp_path):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp",
                      {"resources/controller.ssv": (old, new)})
    refused(ssp, message, tmp_path)


def test_an_unsafe_archive_member_is_refused_before_extraction(exported, tmp_path):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", add={"../escaped.txt": b"x"})
    refused(ssp, r"archive member '../escaped.txt' climbs out of the archive", tmp_path)
    assert not (tmp_path / "escaped.txt").exists()


def test_an_entity_expansion_in_the_ssd_is_refused(exported, tmp_path):
    bomb = ('<?xml version="1.0"?>\n<!DOCTYPE s [<!ENTITY a "aaaaaaaaaa">'
            '<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;">]>\n<s>&b;</s>\n')
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", remove=(SSD,),
                      add={SSD: bomb.encode()})
    refused(ssp, r"SystemStructure.ssd: not well-formed or unsafe XML", tmp_path)


def test_cli_prints_one_error_line_and_exits_2(exported, tmp_path, capsys):
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", remove=("resources/plant.fmu",))
    assert main(["run", str(ssp), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: component 'plant': its FMU") and err.count("\n") == 1


@pytest.mark.parametrize("flag", [["--step", "0.01"], ["--max-data-bytes", "1e6"]])
def test_options_of_the_other_kind_of_run_are_refused(flag, capsys):
    assert main(["run", "controller1", *flag]) == 2
    assert capsys.readouterr().err == ("error: --step, --stop-time and --max-data-bytes apply "
                                       "to SSP systems; for a scenario use --set step=..., "
                                       "--set duration=... or --set max_data_bytes=...\n")


@pytest.mark.parametrize("stop, limit, problem", [
    ("1e30", None, r"the run would write about .* rows of .* columns\); the limit is 2 GB "
                   r"\(--max-data-bytes\)"),
    ("10.0", 1000.0, r"the limit is 1 kB \(--max-data-bytes\)"),
])
def test_an_ssp_run_over_its_data_budget_is_refused_before_it_starts(stop, limit, problem,
                                                                     exported, tmp_path):
    """stopTime="1e30" wrote 3.4 GB in 300 s before: now refused, nothing written."""
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp",
                      {SSD: ('stopTime="10.0"', f'stopTime="{stop}"')})
    with pytest.raises(SspError, match=problem):
        api.run_system(ssp, tmp_path / "run", report=False, max_data_bytes=limit)
    assert not (tmp_path / "run").exists()


def test_a_system_of_more_components_than_the_bound_is_refused(exported, tmp_path):
    import re as _re
    with zipfile.ZipFile(exported().system) as z:
        ssd = z.read(SSD).decode()
    one = _re.search(r"<ssd:Component .*?</ssd:Component>", ssd, _re.S).group(0)
    many = "".join(one.replace('name="plant"', f'name="p{k}"') for k in range(65))
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp", {SSD: (one, one + many)})
    refused(ssp, r"ssd:Elements: 67 components; expected at most 64", tmp_path)


@pytest.mark.parametrize("source, problem", [
    ("/etc/passwd", "outside the archive"),
    ("../../../../../../../../etc/passwd", "outside the archive"),
    ("file:///etc/passwd", "outside the archive"),
    ("resources/missing.ssv", "the archive has no such file"),
    ("resources", "expected a regular file of the archive"),
])
def test_a_binding_source_outside_the_archive_is_refused_unread(source, problem, exported,
                                                               tmp_path):
    """An SSV reference resolves to a member of the archive or is refused: nothing outside
    it is opened (/etc/passwd, a path climbing out with ../)."""
    ssp = rewrite_ssp(exported().system, tmp_path / "x.ssp",
                      {SSD: ('source="resources/controller.ssv"', f'source="{source}"')})
    message = (f"parameter binding source outside the archive, {source!r}: expected a file "
               "of the archive" if problem == "outside the archive" else
               f"parameter binding source {source!r}: {problem}")
    refused(ssp, re.escape(message), tmp_path)
