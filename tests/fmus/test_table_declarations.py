"""The variable table's declarations beyond the plant's first ones: an output's direct
dependencies, C fields inside arrays, start values given to a build."""

from __future__ import annotations

import shutil
import tomllib

import pytest
from fmpy import read_model_description

from fmus import build, bundled
from fmus.build import build_fmu
from fmus.variables import load_model
from robocosim.errors import BuildError
from robocosim.tomlio import dumps_toml

PLANT = bundled.bundled_model_dir("Planar2R")


def copy_with(tmp_path, name: str, **changes):
    """The bundled plant's folder with the variable called `name` changed by `changes`."""
    model = tmp_path / "Model"
    shutil.copytree(PLANT, model)
    toml = model / "variables.toml"
    table = tomllib.loads(toml.read_text())
    [variable] = [v for v in table["variable"] if v["name"] == name]
    variable.update(changes)
    toml.write_text(dumps_toml(table))
    return model


def test_a_dependency_on_a_parameter_is_refused(tmp_path):
    model = copy_with(tmp_path, "x1", depends_on=["q1", "l1"])
    with pytest.raises(BuildError, match=r"variable 9 \(x1\): depends_on 'l1': expected an "
                                         r"input or a continuous state of the table"):
        load_model(model)


def test_depends_on_is_for_outputs_only(tmp_path):
    model = copy_with(tmp_path, "l1", depends_on=[])
    with pytest.raises(BuildError, match=r"\(l1\): depends_on is for outputs only"):
        load_model(model)


def test_a_c_field_must_be_a_member_designator(tmp_path):
    model = copy_with(tmp_path, "l1", c_field="a[1")
    with pytest.raises(BuildError, match=r"c_field 'a\[1': expected a C member designator"):
        load_model(model)


def test_start_values_given_to_a_build_are_compiled_in_and_written(tmp_path):
    fmu = build_fmu(PLANT, tmp_path, "2.0", start_values={"tool_mass": 1.5, "input_mode": 1})
    starts = {v.name: v.start for v in read_model_description(str(fmu)).modelVariables}
    assert float(starts["tool_mass"]) == 1.5 and int(starts["input_mode"]) == 1
    default = build_fmu(PLANT, tmp_path / "default", "2.0")
    guid = read_model_description(str(default)).guid
    assert read_model_description(str(fmu)).guid != guid   # another token


@pytest.mark.parametrize("values, message", [
    ({"tool_mass": -1.0}, r"tool_mass = -1: expected a value > 0"),
    ({"input_mode": 2}, r"input_mode = 2: expected a value <= 1"),
    ({"x1": 0.0}, r"start value for 'x1': Planar2R has no input or parameter of that name"),
])
def test_a_start_value_the_fmu_would_refuse_is_a_build_error(values, message, tmp_path):
    with pytest.raises(BuildError, match=message):
        build_fmu(PLANT, tmp_path, "2.0", start_values=values)
