"""Plotly figure specifications (plain JSON data for plotly.js, embedded in the page).

Arrays go in plotly.js's typed-array form (``{"dtype": "f4", "bdata": base64}``): compact
and fast to write. Text that plotly.js renders (trace names, titles) is HTML-escaped here,
because plotly.js reads a subset of HTML in it.
"""

from __future__ import annotations

import base64
import html
from typing import Any

import numpy as np

#: Trace colours, in order (plotly.js's own default colour way).
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
          "#7f7f7f", "#bcbd22", "#17becf")
WINDOW_FILL = "rgba(120, 120, 120, 0.12)"
ALERT = "#d62728"


def text(value: Any) -> str:
    """``value`` as text that plotly.js shows literally."""
    return html.escape(str(value), quote=False)


def typed(values) -> dict[str, str]:
    """A float array in plotly.js's typed-array form (non-finite values become gaps)."""
    arr = np.asarray(values, dtype=np.float64)
    with np.errstate(over="ignore"):
        out = np.where(np.isfinite(arr), arr, np.nan).astype("<f4")
    return {"dtype": "f4", "bdata": base64.b64encode(out.tobytes()).decode("ascii")}


def line(x, y, name: str, color: str, *, dash: str | None = None, width: float = 1.5,
         xaxis: str = "x", yaxis: str = "y", mode: str = "lines") -> dict[str, Any]:
    """One line trace."""
    trace = {"type": "scatter", "mode": mode, "x": typed(x), "y": typed(y), "name": text(name),
             "line": {"color": color, "width": width}, "xaxis": xaxis, "yaxis": yaxis}
    if dash:
        trace["line"]["dash"] = dash
    return trace


def markers(x, y, name: str, color: str, symbol: str = "x", *, xaxis: str = "x",
            yaxis: str = "y") -> dict[str, Any]:
    """Point markers (poles)."""
    return {"type": "scatter", "mode": "markers", "x": typed(x), "y": typed(y),
            "name": text(name), "marker": {"color": color, "symbol": symbol, "size": 9},
            "xaxis": xaxis, "yaxis": yaxis}


def band(x0: float, x1: float, label: str | None = None) -> dict[str, Any]:
    """A shaded vertical band over the whole height (e.g. the error window)."""
    shape = {"type": "rect", "xref": "x", "yref": "paper", "x0": x0, "x1": x1, "y0": 0, "y1": 1,
             "fillcolor": WINDOW_FILL, "line": {"width": 0}, "layer": "below"}
    if label:
        shape["label"] = {"text": text(label), "textposition": "top center",
                          "font": {"size": 10, "color": "#555"}}
    return shape


def vline(x: float, label: str, color: str = ALERT, at: str = "end",
          anchor: str = "auto") -> dict[str, Any]:
    """A vertical marker line (e.g. the divergence time), labelled at its top ("end") or its
    bottom ("start"); ``anchor="right"`` puts the label left of the line."""
    return {"type": "line", "xref": "x", "yref": "paper", "x0": x, "x1": x, "y0": 0, "y1": 1,
            "line": {"color": color, "width": 1.5, "dash": "dot"},
            "label": {"text": text(label), "textposition": at, "textangle": 0,
                      "xanchor": anchor,
                      "font": {"size": 10, "color": color}}}


def hline(y: float, label: str, color: str = "#444", at: str = "end") -> dict[str, Any]:
    """A horizontal reference line (e.g. a claimed error level), labelled at its right end
    ("end") or its left ("start")."""
    return {"type": "line", "xref": "paper", "yref": "y", "x0": 0, "x1": 1, "y0": y, "y1": y,
            "line": {"color": color, "width": 1, "dash": "dash"},
            "label": {"text": text(label), "textposition": at,
                      "font": {"size": 10, "color": color}}}


def figure(traces: list[dict], *, xlabel: str, ylabel: str, log_y: bool = False,
           shapes: list[dict] | None = None, height: int = 320) -> dict[str, Any]:
    """A figure: traces on one pair of axes."""
    rows = 1 + len(traces) // 4          # legend rows below the plot, about four a row
    layout = {
        "height": height + 22 * rows, "margin": {"l": 64, "r": 16, "t": 24, "b": 44 + 22 * rows},
        "xaxis": {"title": {"text": text(xlabel), "standoff": 4}, "zeroline": False},
        "yaxis": {"title": {"text": text(ylabel)}, "type": "log" if log_y else "linear",
                  "exponentformat": "power", "automargin": True},
        "legend": {"orientation": "h", "y": -48 / (height - 68), "yanchor": "top", "x": 0},
        "hovermode": "closest", "shapes": shapes or [], "paper_bgcolor": "white",
        "plot_bgcolor": "white",
    }
    for axis in ("xaxis", "yaxis"):
        layout[axis].update(showline=True, linecolor="#999", gridcolor="#e5e5e5", mirror=True)
    return {"data": traces, "layout": layout}
