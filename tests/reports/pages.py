"""Reading a written report back: its figures' data, its text, its references."""

from __future__ import annotations

import base64
import json
from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path

import numpy as np


class _Reader(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.figures: dict[str, dict] = {}
        self.references: list[tuple[str, str, str]] = []   # (tag, attribute, value)
        self.tags: list[str] = []
        self.ids: list[str] = []
        self.text: list[str] = []
        self.scripts: list[dict] = []
        self._script: dict | None = None
        self._chunks: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.append(attrs["id"])
        for name in ("src", "href", "action", "data", "poster", "srcset", "style"):
            if attrs.get(name) is not None:
                self.references.append((tag, name, attrs[name]))
        if tag == "script":
            self._script, self._chunks = attrs, []
            self.scripts.append(attrs)

    def handle_endtag(self, tag):
        if tag == "script" and self._script is not None:
            if self._script.get("class") == "figure-spec":
                self.figures[self._script["data-target"]] = json.loads("".join(self._chunks))
            self._script = None

    def handle_data(self, data):
        if self._script is None:
            self.text.append(data)
        else:
            self._chunks.append(data)


@dataclass
class Page:
    """A parsed report page."""

    html: str
    figures: dict[str, dict]
    references: list[tuple[str, str, str]]
    tags: list[str]
    ids: list[str]
    text: str
    scripts: list[dict]


def read(path: Path) -> Page:
    """Parse the page at ``path``."""
    html = Path(path).read_text(encoding="utf-8")
    reader = _Reader()
    reader.feed(html)
    reader.close()
    return Page(html, reader.figures, reader.references, reader.tags, reader.ids,
                " ".join(" ".join(reader.text).split()), reader.scripts)


def values(array) -> np.ndarray:
    """A plotly.js data array (typed-array form or list) as numpy."""
    if isinstance(array, dict):
        return np.frombuffer(base64.b64decode(array["bdata"]), dtype=array["dtype"]).astype(float)
    return np.asarray(array, dtype=float)


def trace(figure: dict, name: str) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of the trace called ``name`` in ``figure``."""
    for t in figure["data"]:
        if t.get("name") == name:
            return values(t["x"]), values(t["y"])
    raise KeyError(f"no trace {name!r}; traces: {[t.get('name') for t in figure['data']]}")


def rename_run(folder: Path, name: str) -> None:
    """Give a run folder's scenario another name in every file that holds it, as a folder
    edited by hand or received from elsewhere might (a scenario itself only takes plain
    names); the reports read whatever the folder says."""
    from robocosim.runfolder import read_json, write_json
    from robocosim.tomlio import dumps_toml, load_toml

    manifest = read_json(folder / "manifest.json")
    manifest["scenario"]["name"] = name
    write_json(folder / "manifest.json", manifest)
    metrics = read_json(folder / "metrics.json")
    metrics["scenario"] = name
    write_json(folder / "metrics.json", metrics)
    scenario = load_toml(folder / "scenario.toml", ValueError)
    scenario["name"] = name
    (folder / "scenario.toml").write_text(dumps_toml(scenario), encoding="utf-8")
