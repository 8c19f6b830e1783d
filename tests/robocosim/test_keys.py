"""Typed key declarations: reading applies the kind and the default, refuses unknown keys,
and the docs table says what the check does."""

from __future__ import annotations

import pytest

from robocosim.keys import (REQUIRED, Flag, Key, Number, Numbers, Strings, Table, Text,
                            markdown, read_all)


class Refused(Exception):
    pass


def fail(key, message):
    raise Refused(f"{key}: {message}")


KEYS = (Key("duration", Number(positive=True), "length", "s"),
        Key("step", Number(positive=True), "period", "s", default=0.005),
        Key("q", Numbers("n"), "angles", "rad"),
        Key("mode", Text(("a", "b")), "mode", default="a"),
        Key("quiet", Flag(), "no output", default=False))


def test_values_are_checked_and_defaults_filled():
    got = read_all({"duration": 2, "q": [0, 1]}, KEYS, fail, ctx={"n": 2})
    assert got == {"duration": 2.0, "step": 0.005, "q": [0.0, 1.0], "mode": "a",
                   "quiet": False}
    assert isinstance(got["duration"], float)


@pytest.mark.parametrize("table, message", [
    ({"q": [0, 1]}, "duration: missing; expected a number > 0"),
    ({"duration": -1, "q": [0, 1]}, "duration: expected a number > 0, got -1"),
    ({"duration": True, "q": [0, 1]}, "duration: expected a number > 0, got the boolean True"),
    ({"duration": float("nan"), "q": [0, 1]}, "duration: expected a number > 0, got nan"),
    ({"duration": 1, "q": [0, 1, 2]}, r"q: expected a list of 2 numbers, got a list \[0, 1, 2\]"),
    ({"duration": 1, "q": [0, "x"]}, "q: expected a list of 2 numbers"),
    ({"duration": 1, "q": [0, 1], "mode": "c"}, "mode: unknown 'c'; expected one of \"a\", \"b\""),
    ({"duration": 1, "q": [0, 1], "quiet": 1}, "quiet: expected true or false, got 1"),
    ({"duration": 1, "q": [0, 1], "colour": 1}, r"colour: unknown key; expected one of \["),
])
def test_bad_values_name_the_key_and_what_was_expected(table, message):
    with pytest.raises(Refused, match=message):
        read_all(table, KEYS, fail, ctx={"n": 2})


@pytest.mark.parametrize("kind, good, bad", [
    (Number(minimum=0.0, maximum=1.0), 0.5, 1.5),
    (Number(integer=True, minimum=1), 3, 2.5),
    (Strings(), ["a", "b"], ["a", "a"]),
    (Table(), {"a": 1}, [1]),
])
def test_each_kind_accepts_and_refuses(kind, good, bad):
    assert kind.parse(good, {}) == good
    with pytest.raises(ValueError):
        kind.parse(bad, {})


def test_markdown_states_type_unit_and_default():
    text = markdown(KEYS, "x.")
    assert "| `x.duration` | a number > 0 | s | required | length |" in text
    assert "| `x.step` | a number > 0 | s | 0.005 | period |" in text
    assert "| `x.mode` | one of \"a\", \"b\" | - | \"a\" | mode |" in text
    assert "| `x.quiet` | true or false | - | false | no output |" in text
    assert KEYS[0].default is REQUIRED
