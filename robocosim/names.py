"""Every place where a name from a description becomes part of generated text.

Names of links, joints, robots and parameters come from files robocosim does not trust (a
URDF, a robot TOML). They reach generated files only through this module:

- :func:`check_name` refuses a name that cannot be shown on one line (empty, longer than
  :data:`MAX_NAME`, or holding a control character): such a name is an error at the
  description, never carried further.
- :func:`identifier` maps a name to an identifier of the fixed alphabet ``[A-Za-z0-9_]``:
  ASCII letters, digits and ``_`` are kept, every other character becomes ``_``, and a
  leading digit (or an empty result) gets a ``_`` in front. :class:`Identifiers` makes many
  at once and refuses two names that map to the same identifier (``a-b`` and ``a.b``, or a
  name and a systematic name it collides with), so that the mapping is one-to-one where it
  is used.
- :func:`c_string` writes a C string literal that holds any text (every byte outside
  printable ASCII, and ``"``, ``\\`` and ``?``, as an octal escape).
- :func:`xml_text` and :func:`html_text` escape text for XML attributes and element
  content, and for HTML.

Generated C and Python never hold a name in a comment or docstring; generated XML, Markdown
and HTML hold it escaped for their language.
"""

from __future__ import annotations

import html
import re
import string

#: The longest name a description may give (characters).
MAX_NAME = 128
ALPHABET = frozenset(string.ascii_letters + string.digits + "_")
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")


class BadName(ValueError):
    """A name that cannot be used (the message says why)."""


def check_name(name: object, what: str = "name") -> str:
    """``name`` if it is a usable name, else :class:`BadName` saying why."""
    if not isinstance(name, str) or not name:
        raise BadName(f"{what}: expected a non-empty name, got {name!r}")
    if len(name) > MAX_NAME:
        raise BadName(f"{what}: a name of {len(name)} characters; expected at most "
                         f"{MAX_NAME}")
    if _CONTROL.search(name):
        raise BadName(f"{what}: {name!r} holds a control character (a newline, a tab, "
                         "...); expected a name on one line")
    return name


def identifier(name: str) -> str:
    """``name`` in the alphabet ``[A-Za-z0-9_]`` (see the module docstring)."""
    ident = "".join(ch if ch in ALPHABET else "_" for ch in name)
    return f"_{ident}" if not ident or ident[0].isdigit() else ident


class Identifiers:
    """A one-to-one table of identifiers: :meth:`add` refuses a second name that maps to an
    identifier already taken (by another name, or reserved)."""

    def __init__(self, reserved=()):
        self._by_ident: dict[str, str] = {r: f"the reserved name {r!r}" for r in reserved}

    def add(self, name: str, what: str = "name") -> str:
        ident = identifier(check_name(name, what))
        owner = self._by_ident.get(ident)
        if owner is not None and owner != repr(name):
            raise BadName(f"{what}: {name!r} gives the identifier {ident!r}, which "
                             f"{owner} gives too; expected names that differ in letters, "
                             "digits or _")
        self._by_ident[ident] = repr(name)
        return ident

    def __contains__(self, ident: str) -> bool:
        return ident in self._by_ident


def c_string(text: str) -> str:
    """A C string literal whose value is the UTF-8 bytes of ``text``."""
    out = []
    for byte in text.encode("utf-8"):
        ch = chr(byte)
        if 0x20 <= byte < 0x7f and ch not in '"\\?':
            out.append(ch)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def xml_text(text: str) -> str:
    """``text`` escaped for an XML attribute value or element content."""
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;").replace("'", "&apos;"))


def html_text(text: str) -> str:
    """``text`` escaped for HTML element content or a quoted attribute."""
    return html.escape(text, quote=True)
