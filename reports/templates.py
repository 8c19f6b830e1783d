"""The Jinja2 templates of the reports (autoescaped; see :mod:`reports.page`)."""

from __future__ import annotations

BASE = r"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="robocosim reports">
<title>{{ page_title }}</title>
<style>
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1d1d1f;
       margin: 0; background: #f6f6f4; }
main { max-width: 1180px; margin: 0 auto; padding: 18px 24px 48px; background: white; }
h1 { font-size: 1.55em; margin: 0.2em 0 0.1em; }
h2 { font-size: 1.2em; margin: 1.6em 0 0.4em; padding-top: 0.4em; border-top: 1px solid #ddd; }
h3 { font-size: 1.0em; margin: 1em 0 0.2em; }
p.lead { color: #444; margin-top: 0.2em; }
table { border-collapse: collapse; margin: 0.4em 0 0.8em; font-size: 0.92em; }
th, td { border-bottom: 1px solid #e3e3e3; padding: 4px 10px 4px 0; text-align: left;
         vertical-align: top; }
th { color: #555; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.kv th { width: 13em; }
code, .mono { font-family: ui-monospace, "DejaVu Sans Mono", monospace; font-size: 0.9em;
              word-break: break-all; }
.banner { padding: 10px 14px; border-radius: 6px; margin: 10px 0 6px; font-weight: 600; }
.banner.ok { background: #e7f4ea; color: #1e5b2c; }
.banner.diverged, .banner.failed { background: #fbe4e4; color: #8a1c1c; }
.banner.incomplete, .banner.warning { background: #fff3d6; color: #6b4b00; }
.verdict { font-weight: 700; white-space: nowrap; }
.verdict.reproduced { color: #1e6b30; }
.verdict.not-reproduced { color: #a01d1d; }
.verdict.partly { color: #8a5a00; }
.verdict.not-assessed { color: #666; }
.figs { display: grid; grid-template-columns: repeat(auto-fit, minmax(520px, 1fr));
        gap: 8px 18px; }
figure { margin: 6px 0 10px; }
figure.wide { grid-column: 1 / -1; }
figcaption { font-size: 0.86em; color: #555; }
figcaption b { color: #222; }
.plot { width: 100%; min-height: 200px; }
nav.toc { font-size: 0.9em; margin: 8px 0; }
nav.toc a { margin-right: 14px; }
ul.fails li { margin-bottom: 4px; }
footer { margin-top: 2em; font-size: 0.85em; color: #666; }
</style>
</head>
<body>
<main>
{% block body %}{% endblock %}
<footer>Written by <code>robocosim</code> reports from the files of the run folder{% if suite is defined %}s{% endif %}; nothing was rerun to make this page. Works offline: plotly.js is embedded, nothing is loaded from the network.</footer>
</main>
{% for fig_id, spec in figure_specs.items() %}
<script type="application/json" class="figure-spec" data-target="{{ fig_id }}">{{ spec|script_json|safe }}</script>
{% endfor %}
{% if figure_specs %}
<script>{{ plotly_js }}</script>
<script>
(function () {
  var config = {{ figure_config|script_json|safe }};
  document.querySelectorAll("script.figure-spec").forEach(function (el) {
    var spec = JSON.parse(el.textContent);
    var target = document.getElementById(el.dataset.target);
    Plotly.newPlot(target, spec.data, spec.layout, config).then(function () {
      target.dataset.drawn = "yes";
    });
  });
})();
</script>
{% endif %}
</body>
</html>
"""

MACROS = r"""
{% macro kv_table(rows) %}
<table class="kv">
{% for label, value in rows %}
<tr><th>{{ label }}</th><td>{{ value }}</td></tr>
{% endfor %}
</table>
{% endmacro %}

{% macro grid(header, rows, numeric=()) %}
<table>
<tr>{% for h in header %}<th>{{ h }}</th>{% endfor %}</tr>
{% for row in rows %}
<tr>{% for cell in row %}<td{% if loop.index0 in numeric %} class="num"{% endif %}>{{ cell }}</td>{% endfor %}</tr>
{% endfor %}
</table>
{% endmacro %}

{% macro figure_block(fig, wide=False) %}
<figure{% if wide %} class="wide"{% endif %}>
<h3>{{ fig.title }}</h3>
<div class="plot" id="{{ fig.id }}"></div>
{% if fig.caption %}<figcaption>{{ fig.caption }}</figcaption>{% endif %}
</figure>
{% endmacro %}
"""

RUN = r"""{% extends "base.html" %}
{% from "macros.html" import kv_table, grid, figure_block %}
{% block body %}
<p class="lead">robocosim run report</p>
<h1>{{ run.name }}</h1>
<p class="lead">{{ run.description }}</p>
<div class="banner {{ run.status }}">{{ run.status_text }}</div>
{% for warning in warnings %}<div class="banner warning">{{ warning }}</div>{% endfor %}
<nav class="toc">{% for anchor, label in toc %}<a href="#{{ anchor }}">{{ label }}</a>{% endfor %}</nav>
<h2 id="run">The run</h2>
{{ kv_table(header_rows) }}
<h3>Law and gains</h3>
{{ kv_table(gain_rows) }}
{% for section in sections %}
<h2 id="{{ section.anchor }}">{{ section.title }}</h2>
{% if section.intro %}<p>{{ section.intro }}</p>{% endif %}
<div class="figs">
{% for fig in section.figures %}{{ figure_block(fig, fig.wide) }}{% endfor %}
</div>
{% endfor %}
{% if analysis %}
<h2 id="analysis">Linear analysis</h2>
<p>{{ analysis.intro }}</p>
<div class="figs">
{% for fig in analysis.figures %}{{ figure_block(fig, fig.wide) }}{% endfor %}
</div>
{{ grid(analysis.compare_header, analysis.compare_rows, numeric=(1, 2, 3)) }}
{% if analysis.design_rows %}<h3>Design used by the analysis</h3>{{ kv_table(analysis.design_rows) }}{% endif %}
<h3>Poles (per task axis)</h3>
{{ grid(analysis.pole_header, analysis.pole_rows, numeric=(1, 2, 3)) }}
<h3>Where the linear picture does not hold</h3>
{% if analysis.fails %}
<ul class="fails">{% for sentence in analysis.fails %}<li>{{ sentence }}</li>{% endfor %}</ul>
{% else %}<p>The analysis lists no departure from the linear picture for this run.</p>{% endif %}
{% endif %}
<h2 id="metrics">Metrics</h2>
{{ grid(("metric", "value", "unit", "meaning"), metric_rows, numeric=(1,)) }}
{% if parameter_rows %}
<h3>Parameter estimates at the end of the run</h3>
{{ grid(("parameter", "meaning", "initial", "final", "true", "final - true"), parameter_rows, numeric=(2, 3, 4, 5)) }}
{% endif %}
<h2 id="plant">Plant and environment</h2>
{{ kv_table(plant_rows) }}
{% endblock %}
"""

SUITE = r"""{% extends "base.html" %}
{% from "macros.html" import kv_table, grid, figure_block %}
{% block body %}
<p class="lead">robocosim suite report</p>
<h1>{{ heading }}</h1>
<p class="lead">Suite folder {{ folder }}</p>
{% for paragraph in intro %}<p>{{ paragraph }}</p>{% endfor %}
<div class="banner {{ summary.css }}">{{ summary.text }}</div>
{% for warning in warnings %}<div class="banner warning">{{ warning }}</div>{% endfor %}
<nav class="toc"><a href="#claims">Claims against measurements</a><a href="#runs">Runs</a><a href="#errors">Errors of every law</a><a href="#evidence">Evidence</a><a href="#rules">Verdict rules</a></nav>
<h2 id="claims">The paper's claims against what was measured</h2>
<table>
<tr><th>claim (paper, Sec. V)</th><th>measure</th><th>measured</th><th>verdict</th><th>evidence</th></tr>
{% for claim, links in claims %}
<tr><td>{{ claim.text }}</td><td>{{ claim.measure }}</td><td>{{ claim.measured }}</td><td><span class="verdict {{ claim.css }}">{{ claim.verdict }}</span><br>{{ claim.why }}</td><td>{{ links }}</td></tr>
{% endfor %}
</table>
<h2 id="runs">Runs</h2>
{{ grid(run_header, run_rows, numeric=(3, 4, 5, 6, 7, 8)) }}
<p>{{ run_note }}</p>
{% if laws %}
<h3>The laws</h3>
{{ kv_table(laws) }}
{% endif %}
{% if linear_rows %}
<h3>Linear analysis (where the run folder holds analysis.json)</h3>
{{ grid(linear_header, linear_rows, numeric=(1, 2, 3, 4)) }}
{% endif %}
<h2 id="errors">Tracking error of every law</h2>
<div class="figs">{% for fig in overview %}{{ figure_block(fig, True) }}{% endfor %}</div>
<h2 id="evidence">Evidence for the comparisons</h2>
<div class="figs">{% for fig in evidence %}{{ figure_block(fig, fig.wide) }}{% endfor %}</div>
<h2 id="rules">How the verdicts are decided</h2>
<p>These rules are fixed in the code that writes this page (reports/claims.py) and are applied to the measured numbers as they are; nothing is tuned to the paper.</p>
<ul>{% for rule in rules %}<li>{{ rule }}</li>{% endfor %}</ul>
{% endblock %}
"""

SWEEP = r"""{% extends "base.html" %}
{% from "macros.html" import kv_table, grid, figure_block %}
{% block body %}
<p class="lead">robocosim sweep report</p>
<h1>{{ heading }}</h1>
<p class="lead">{{ description }}</p>
<div class="banner {{ banner_class }}">{{ banner }}</div>
{{ kv_table(header_rows) }}
<h2 id="laws">Per law</h2>
{{ grid(law_header, law_rows, numeric=(2, 3, 4, 5, 6, 7, 8, 9)) }}
<p>{{ error_note }}</p>
<div class="figs">{% for fig in law_figures %}{{ figure_block(fig, fig.wide) }}{% endfor %}</div>
{% if point_rows %}
<h2 id="grid">Per grid point</h2>
{{ grid(point_header, point_rows, numeric=point_numeric) }}
{% endif %}
{% if heatmaps %}
<h2 id="heatmaps">Over the grid</h2>
<div class="figs">{% for fig in heatmaps %}{{ figure_block(fig, fig.wide) }}{% endfor %}</div>
{% endif %}
{% if bad_rows %}
<h2 id="not-ok">Members that did not end ok</h2>
{{ grid(("member", "base", "status", "at [s]", "message"), bad_rows, numeric=(3,)) }}
{% if bad_more %}<p>… and {{ bad_more }} more (see results.csv).</p>{% endif %}
{% endif %}
<h2 id="definition">The sweep file</h2>
<pre class="mono">{{ sweep_text }}</pre>
{% endblock %}
"""


TEMPLATES = {"base.html": BASE, "macros.html": MACROS, "run.html": RUN, "suite.html": SUITE,
             "sweep.html": SWEEP}
