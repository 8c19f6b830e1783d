"""The reference docs: generated pages match the code, links resolve, and every place the
architecture page cites for an equation exists."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

from cosim.cli import reference

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_generated_pages_match_the_code():
    stale = [path.name for path, text in reference.generated(DOCS).items()
             if not path.is_file() or path.read_text(encoding="utf-8") != text]
    assert not stale, f"regenerate with: python -m cosim.cli.reference docs ({stale})"


def test_check_mode_reports_a_stale_page(tmp_path, capsys):
    for path, text in reference.generated(DOCS).items():
        (tmp_path / path.name).write_text(text, encoding="utf-8")
    assert reference.main([str(tmp_path), "--check"]) == 0
    page = tmp_path / "scenario-keys.md"
    page.write_text(page.read_text().replace("| `duration` |", "| `length` |"))
    assert reference.main([str(tmp_path), "--check"]) == 1
    assert "scenario-keys.md: differs from the code" in capsys.readouterr().err


def test_every_scenario_key_and_gain_is_documented():
    text = (DOCS / "scenario-keys.md").read_text()
    from controller import laws
    from cosim.scenario import keys

    for table, prefix in ((keys.TOP, ""), (keys.PLANT, "plant."), (keys.INITIAL, "initial."),
                          (keys.LIMITS, "limits."), (keys.REALTIME, "realtime."),
                          (keys.SERVE, "serve.")):
        for key in table:
            assert f"| `{prefix}{key.name}` |" in text
    for spec in laws.LAWS.values():
        assert f'law.name = "{spec.name}"' in text
        for gain in spec.gains:
            assert f"| `law.{gain.name}` |" in text


PAGES = sorted(DOCS.glob("*.md")) + [DOCS.parent / "README.md"]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_relative_links_resolve(page):
    text = page.read_text()
    links = re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", text)
    for target in links:
        assert (page.parent / target).exists(), f"{page.name} links to missing {target}"


def test_equation_places_of_the_architecture_page_exist():
    text = (DOCS / "architecture.md").read_text()
    cited = re.findall(r"`([a-z_.]+)`: ((?:`\w+`(?:, )?)+)", text)
    assert len(cited) >= 15
    for module, names in cited:
        mod = importlib.import_module(module)
        for name in re.findall(r"`(\w+)`", names):
            assert hasattr(mod, name), f"{module} has no {name}"
