"""An FMU's ``documentation/index.html``: the model folder's readme.md as HTML, and the
packaging notes of the build.

The readme is rendered by a small Markdown subset (headings, paragraphs, lists, tables,
indented and fenced code, inline code and bold) whose every piece of text is HTML-escaped:
whatever a readme holds, the page has no markup but the renderer's own, no script and no
link. A whole-line HTML comment (``<!-- generated ... -->``) is left out; any other HTML in
the readme shows as text. The page is self-contained (inline CSS, nothing fetched).
"""

from __future__ import annotations

import html
import re

__all__ = ["markdown_html", "index_html"]

_HEADING = re.compile(r"(#{1,6})\s+(.*?)\s*#*\s*$")
_BULLET = re.compile(r"\s{0,3}[-*+]\s+(.*)")
_NUMBERED = re.compile(r"\s{0,3}\d{1,9}[.)]\s+(.*)")
_COMMENT = re.compile(r"\s*<!--.*-->\s*")
_RULE = re.compile(r"\s*\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*")
_CODE_SPAN = re.compile(r"(`+)(.+?)\1")
_BOLD = re.compile(r"\*\*(?=\S)(.+?)(?<=\S)\*\*")

STYLE = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;"
         "line-height:1.45;color:#222}code,pre{font-family:monospace;background:#f4f4f4}"
         "pre{padding:.6em;overflow-x:auto}table{border-collapse:collapse}"
         "th,td{border:1px solid #bbb;padding:.2em .5em;text-align:left}")


def _inline(text: str) -> str:
    """Escape ``text`` and render its code spans and bold (code spans are not parsed)."""
    out, last = [], 0
    for match in _CODE_SPAN.finditer(text):
        out.append(_BOLD.sub(r"<strong>\1</strong>", html.escape(text[last:match.start()])))
        out.append(f"<code>{html.escape(match.group(2).strip())}</code>")
        last = match.end()
    out.append(_BOLD.sub(r"<strong>\1</strong>", html.escape(text[last:])))
    return "".join(out)


def _cells(line: str) -> list[str]:
    line = line.strip()
    line = line[1:] if line.startswith("|") else line
    line = line[:-1] if line.endswith("|") else line
    return [cell.strip() for cell in line.split("|")]


def _table(rows: list[str]) -> str:
    head, body = _cells(rows[0]), [_cells(r) for r in rows[2:]]
    lines = ["<table>", "<tr>" + "".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr>"]
    lines += ["<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>" for row in body]
    return "\n".join(lines + ["</table>"])


def _list(items: list[str], numbered: bool) -> str:
    tag = "ol" if numbered else "ul"
    return "\n".join([f"<{tag}>", *(f"<li>{_inline(i)}</li>" for i in items), f"</{tag}>"])


def _code(lines: list[str]) -> str:
    return "<pre><code>" + html.escape("\n".join(lines)) + "</code></pre>"


class _Blocks:
    """Walks the readme's lines once, one block at a time."""

    def __init__(self, text: str):
        self.lines = text.expandtabs(4).splitlines()
        self.i = 0
        self.out: list[str] = []

    def peek(self, offset: int = 0) -> str | None:
        j = self.i + offset
        return self.lines[j] if j < len(self.lines) else None

    def take_while(self, keep) -> list[str]:
        taken = []
        while self.peek() is not None and keep(self.peek()):
            taken.append(self.lines[self.i])
            self.i += 1
        return taken

    def fenced(self) -> None:
        self.i += 1
        body = self.take_while(lambda s: not s.lstrip().startswith("```"))
        self.i += 1                                   # the closing fence (or the end)
        self.out.append(_code(body))

    def indented(self) -> None:
        body = self.take_while(lambda s: s.startswith("    ") or not s.strip())
        while body and not body[-1].strip():
            body.pop()
        self.out.append(_code([s[4:] for s in body]))

    def items(self, pattern: re.Pattern) -> None:
        items: list[str] = []
        while self.peek() is not None:
            line = self.peek()
            match = pattern.fullmatch(line)
            if match:
                items.append(match.group(1))
            elif items and line.startswith("  ") and line.strip():
                items[-1] += " " + line.strip()          # a continuation of the item
            else:
                break
            self.i += 1
        self.out.append(_list(items, pattern is _NUMBERED))

    def paragraph(self) -> None:
        body = [self.lines[self.i]]
        self.i += 1
        body += self.take_while(lambda s: s.strip() and not _starts_block(s))
        self.out.append(f"<p>{_inline(' '.join(s.strip() for s in body))}</p>")

    def render(self) -> str:
        while self.peek() is not None:
            line = self.peek()
            heading = _HEADING.fullmatch(line)
            if not line.strip() or _COMMENT.fullmatch(line):
                self.i += 1
            elif line.lstrip().startswith("```"):
                self.fenced()
            elif line.startswith("    "):
                self.indented()
            elif heading:
                level = len(heading.group(1))
                self.out.append(f"<h{level}>{_inline(heading.group(2))}</h{level}>")
                self.i += 1
            elif line.lstrip().startswith("|") and _RULE.fullmatch(self.peek(1) or ""):
                self.out.append(_table(self.take_while(lambda s: s.lstrip().startswith("|"))))
            elif _BULLET.fullmatch(line):
                self.items(_BULLET)
            elif _NUMBERED.fullmatch(line):
                self.items(_NUMBERED)
            else:
                self.paragraph()
        return "\n".join(self.out)


def _starts_block(line: str) -> bool:
    return bool(_HEADING.fullmatch(line) or _BULLET.fullmatch(line)
                or _NUMBERED.fullmatch(line) or line.lstrip().startswith(("```", "|"))
                or _COMMENT.fullmatch(line))


def markdown_html(text: str) -> str:
    """The HTML body of the Markdown ``text`` (the subset of the module docstring)."""
    return _Blocks(text).render()


def index_html(title: str, readme: str | None, notes: str) -> bytes:
    """The page ``documentation/index.html``: ``readme`` (Markdown, or None) and then
    ``notes`` (Markdown written by the build), under the escaped ``title``."""
    body = [markdown_html(readme)] if readme else []
    body.append(markdown_html(notes))
    page = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
            f"<title>{html.escape(title)}</title>", f"<style>{STYLE}</style>", "</head>",
            "<body>", "<!-- Generated by robocosim (fmus/build.py) from the model folder's "
            "readme.md: do not edit. -->", *body, "</body>", "</html>", ""]
    return "\n".join(page).encode("utf-8")
