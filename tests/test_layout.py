"""The layout's contracts (pyproject.toml, [tool.importlinter]) hold: dependencies point one
way and no module imports its sibling back (docs/architecture.md)."""

from __future__ import annotations

from pathlib import Path

from importlinter.cli import lint_imports

ROOT = Path(__file__).resolve().parents[1]


def test_import_contracts_are_kept(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    code = lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True)
    out = capsys.readouterr().out
    assert "2 kept, 0 broken" in out, out
    assert code == 0
