"""One self-contained HTML page: Jinja2 with autoescaping, figures drawn by inline plotly.js.

Every string that reaches the page goes through Jinja2's autoescaping (scenario names, FMU
descriptions, file names are user input). Figure specifications are embedded as JSON in
``<script type="application/json">`` with ``<``, ``>`` and ``&`` written as ``\\u00XX``, so no
value can close the element. plotly.js itself is inlined once per page: the page loads
nothing from anywhere.
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path
from typing import Any

from reports import templates

FIGURE_CONFIG = {"responsive": True, "displaylogo": False, "scrollZoom": False}


@functools.lru_cache(maxsize=1)
def plotly_js() -> str:
    """The plotly.js bundle shipped with the plotly package (read once per process)."""
    from plotly.offline import get_plotlyjs

    return get_plotlyjs().replace("</script", "<\\/script")


def script_json(value: Any) -> str:
    """JSON that is safe inside a ``<script>`` element (no ``<``, ``>`` or ``&``)."""
    text = json.dumps(value, separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def number(value: Any, digits: int = 4) -> str:
    """A number for a table: ``digits`` significant digits, '-' for missing."""
    if value is None:
        return "-"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    if isinstance(value, int):
        return str(value)
    if not math.isfinite(value):
        return str(value)
    return f"{value:.{digits}g}"


def millimetres(value: Any, digits: int = 4) -> str:
    """A length in m shown in mm."""
    return "-" if value is None else number(1e3 * value, digits)


@functools.lru_cache(maxsize=1)
def _environment():
    import jinja2

    env = jinja2.Environment(loader=jinja2.DictLoader(templates.TEMPLATES),
                             autoescape=True, undefined=jinja2.StrictUndefined,
                             trim_blocks=True, lstrip_blocks=True)
    env.filters.update(num=number, mm=millimetres, script_json=script_json)
    return env


class Figures:
    """The figures of one page, in the order they appear."""

    def __init__(self):
        self.specs: dict[str, dict] = {}

    def add(self, fig_id: str, spec: dict, title: str, caption: str = "", *,
            wide: bool = False) -> dict:
        """Register a figure; returns what the template needs to place it."""
        if fig_id in self.specs:
            raise ValueError(f"figure id {fig_id!r} used twice on one page")
        self.specs[fig_id] = spec
        return {"id": fig_id, "title": title, "caption": caption, "wide": wide}


def render(template: str, out: Path, *, title: str, figures: Figures, **context) -> Path:
    """Render ``template`` with ``context`` into the file ``out`` (written atomically)."""
    from markupsafe import Markup

    page = _environment().get_template(template).render(
        page_title=title, figure_specs=figures.specs, figure_config=FIGURE_CONFIG,
        plotly_js=Markup(plotly_js()) if figures.specs else "", **context)
    out = Path(out)
    tmp = out.with_name(f".{out.name}.tmp")
    tmp.write_text(page, encoding="utf-8")
    tmp.replace(out)
    return out
