"""Typed key tables: one declaration both checks a TOML table and documents it.

A :class:`Key` names one key of a table with its :class:`Kind` (the values it takes), its
unit, its default and its meaning. Validators read values only through :meth:`Key.read`,
which applies the kind and the default, and refuse keys that no declaration names
(:func:`unknown`). The reference pages in docs/ are generated from the same declarations
(:func:`markdown`), so the documentation cannot say something other than the check does.

A kind whose size depends on the robot (``Numbers("n")``: one number per joint) takes the
size from a *context* mapping passed to :meth:`Key.read` (``{"n": 2, "p_k": 3}``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Mapping, NoReturn

#: ``fail(key, message)`` raises the caller's error naming its file and the key.
Fail = Callable[[str, str], NoReturn]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: The default of a key that must be given.
REQUIRED = _Required()


class Kind:
    """What values a key takes: ``parse`` returns the checked value or raises ValueError
    with "expected ..., got ..."; ``text`` says it in the docs."""

    text = "value"

    def parse(self, value: Any, ctx: Mapping[str, int]) -> Any:
        return value

    def expected(self, value: Any, ctx: Mapping[str, int] | None = None) -> ValueError:
        return ValueError(f"expected {self.describe(ctx)}, got {_show(value)}")

    def describe(self, ctx: Mapping[str, int] | None = None) -> str:
        return self.text


def _show(value: Any) -> str:
    kind = {list: "a list", dict: "a table", str: "the string", bool: "the boolean"}.get(
        type(value), "")
    return f"{kind} {value!r}".strip()


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


@dataclass(frozen=True)
class Number(Kind):
    """A finite real number (TOML integer or float), optionally bounded."""

    positive: bool = False
    minimum: float | None = None
    maximum: float | None = None
    integer: bool = False

    def describe(self, ctx=None) -> str:
        word = "an integer" if self.integer else "a number"
        low, high = self.minimum, self.maximum
        if self.positive:
            return f"{word} > 0" if high is None else f"{word} in (0, {high:g}]"
        if low is not None and high is not None:
            return f"{word} in [{low:g}, {high:g}]"
        if low is not None:
            return f"{word} >= {low:g}"
        return f"{word} <= {high:g}" if high is not None else word

    def parse(self, value, ctx):
        if not _is_number(value) or not math.isfinite(value) or (
                self.integer and not isinstance(value, int)):
            raise self.expected(value)
        if ((self.positive and not value > 0)
                or (self.minimum is not None and value < self.minimum)
                or (self.maximum is not None and value > self.maximum)):
            raise self.expected(value)
        return int(value) if self.integer else float(value)


@dataclass(frozen=True)
class Numbers(Kind):
    """A list of finite numbers; ``length`` is a count, a context name ("n") or None."""

    length: int | str | None = None
    minimum_length: int = 1
    positive: bool = False

    def _length(self, ctx) -> int | None:
        if isinstance(self.length, str):
            return (ctx or {}).get(self.length)
        return self.length

    def describe(self, ctx=None) -> str:
        what = "positive numbers" if self.positive else "numbers"
        if self.length is None:
            return f"a list of at least {self.minimum_length} {what}"
        n = self._length(ctx)
        return f"a list of {self.length if n is None else n} {what}"

    def parse(self, value, ctx):
        n = self._length(ctx)
        if (not isinstance(value, list) or not all(_is_number(v) and math.isfinite(v)
                                                   for v in value)
                or (n is not None and len(value) != n) or len(value) < self.minimum_length
                or (self.positive and not all(v > 0 for v in value))):
            raise self.expected(value, ctx)
        return [float(v) for v in value]


@dataclass(frozen=True)
class Text(Kind):
    """A string, optionally one of ``choices``."""

    choices: tuple[str, ...] = ()

    def describe(self, ctx=None) -> str:
        if self.choices:
            return "one of " + ", ".join(f'"{c}"' for c in self.choices)
        return "a string"

    def parse(self, value, ctx):
        if isinstance(value, str) and self.choices and value not in self.choices:
            raise ValueError(f"unknown {value!r}; expected {self.describe()}")
        if not isinstance(value, str):
            raise self.expected(value)
        return value


@dataclass(frozen=True)
class PlainName(Kind):
    """A name that is safe as one component of a path (it names a folder): 1 to
    :attr:`longest` letters, digits, '_', '-' or '.', starting with a letter or a digit, so
    that it can be neither '..', nor hidden, nor absolute, nor hold a folder separator."""

    longest: int = 100

    def describe(self, ctx=None) -> str:
        return (f"a plain name (1 to {self.longest} letters, digits, '_', '-' or '.', "
                f"starting with a letter or a digit)")

    def parse(self, value, ctx):
        if not (isinstance(value, str) and len(value) <= self.longest
                and _PLAIN.fullmatch(value)):
            raise self.expected(value)
        return value


_PLAIN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*", re.ASCII)


@dataclass(frozen=True)
class Strings(Kind):
    """A non-empty list of strings, none repeated."""

    def describe(self, ctx=None) -> str:
        return "a non-empty list of strings"

    def parse(self, value, ctx):
        if (not isinstance(value, list) or not value
                or not all(isinstance(v, str) for v in value)):
            raise self.expected(value)
        if len(set(value)) != len(value):
            raise ValueError(f"lists a value twice: {value!r}")
        return list(value)


@dataclass(frozen=True)
class Flag(Kind):
    """true or false."""

    def describe(self, ctx=None) -> str:
        return "true or false"

    def parse(self, value, ctx):
        if not isinstance(value, bool):
            raise self.expected(value)
        return value


@dataclass(frozen=True)
class OneOf(Kind):
    """One of a few literal values of any TOML type (e.g. true, false or "auto")."""

    values: tuple = ()

    def describe(self, ctx=None) -> str:
        shown = [_literal(v) for v in self.values]
        return ", ".join(shown[:-1]) + f" or {shown[-1]}" if len(shown) > 1 else shown[0]

    def parse(self, value, ctx):
        if not any(type(value) is type(v) and value == v for v in self.values):
            raise self.expected(value)
        return value


def _literal(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return f'"{value}"' if isinstance(value, str) else repr(value)


@dataclass(frozen=True)
class Table(Kind):
    """A TOML table; ``of`` says in the docs what it holds."""

    of: str = "keys"

    def describe(self, ctx=None) -> str:
        return f"a table of {self.of}"

    def parse(self, value, ctx):
        if not isinstance(value, dict):
            raise self.expected(value)
        return value


@dataclass(frozen=True)
class Key:
    """One key of a table.

    Attributes
    ----------
    name : str
        The key within its table (``duration``; ``fmu`` in ``[plant]``).
    kind : Kind
        The values it takes.
    meaning : str
        One sentence for the docs.
    unit : str
        SI unit of the value ("" for none).
    default : object
        The value taken when the key is absent, or :data:`REQUIRED`.
    default_text : str, optional
        How the docs state a default that the validator computes (then ``default`` is None).
    """

    name: str
    kind: Kind
    meaning: str
    unit: str = ""
    default: Any = REQUIRED
    default_text: str | None = None

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def read(self, table: Mapping, fail: Fail, where: str = "",
             ctx: Mapping[str, int] | None = None) -> Any:
        """The checked value of this key in ``table`` (its default when absent).

        ``where`` prefixes the key in messages (``"plant."``); ``fail`` raises.
        """
        if self.name not in table:
            if self.required:
                fail(where + self.name, f"missing; expected {self.kind.describe(ctx)}")
            return self.default
        try:
            return self.kind.parse(table[self.name], ctx or {})
        except ValueError as exc:
            fail(where + self.name, str(exc))

    def docs_default(self) -> str:
        if self.required:
            return "required"
        if self.default_text is not None:
            return self.default_text
        if isinstance(self.default, str):
            return f'"{self.default}"'
        if isinstance(self.default, bool):
            return "true" if self.default else "false"
        if isinstance(self.default, dict) and not self.default:
            return "{}"
        return repr(self.default) if self.default is not None else "none"


def unknown(table: Mapping, keys: Iterable[Key], fail: Fail, where: str = "",
            extra: Iterable[str] = ()) -> None:
    """Refuse a key of ``table`` that no declaration (nor ``extra``) names."""
    names = [k.name for k in keys] + list(extra)
    for name in table:
        if name not in names:
            fail(where + name, f"unknown key; expected one of {sorted(names)}")


def read_all(table: Mapping, keys: Iterable[Key], fail: Fail, where: str = "",
             ctx: Mapping[str, int] | None = None) -> dict[str, Any]:
    """Every key of ``keys`` read from ``table``, after refusing unknown ones."""
    keys = list(keys)
    unknown(table, keys, fail, where)
    return {k.name: k.read(table, fail, where, ctx) for k in keys}


def markdown(keys: Iterable[Key], prefix: str = "") -> str:
    """The keys as a Markdown table: key, type, unit, default, meaning."""
    rows = ["| key | type | unit | default | meaning |", "|---|---|---|---|---|"]
    for k in keys:
        cells = [f"`{prefix}{k.name}`", k.kind.describe(), k.unit or "-", k.docs_default(),
                 k.meaning]
        rows.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(rows) + "\n"
