"""The layout's contracts (pyproject.toml, [tool.importlinter]) hold: dependencies point one
way and no module imports its sibling back (docs/architecture.md); and no import cycle is
left, not even one through a package's ``__init__``, which the sibling contract does not see
(a module of a package importing its own package back, at the top or inside a function)."""

from __future__ import annotations

from pathlib import Path

import grimp
import pytest
from importlinter.cli import lint_imports

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("robocosim", "controller", "fmus", "cosim", "reports")


def test_import_contracts_are_kept(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    code = lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True)
    out = capsys.readouterr().out
    assert "2 kept, 0 broken" in out, out
    assert code == 0


def import_cycles(graph: grimp.ImportGraph) -> list[tuple[str, ...]]:
    """One shortest cycle per set of modules that import each other round, each as a chain
    whose first and last module are the same.

    Every import counts, top-level or inside a function. ``from pkg import name`` imports the
    module ``pkg.name`` when there is one, else the package ``pkg`` (its ``__init__``).
    """
    cycles, seen = [], set()
    for importer in sorted(graph.modules):
        for imported in sorted(graph.find_modules_directly_imported_by(importer)):
            back = graph.find_shortest_chain(importer=imported, imported=importer)
            if back is None:
                continue
            cycle = (importer, *back)
            if frozenset(cycle) not in seen:
                seen.add(frozenset(cycle))
                cycles.append(cycle)
    return cycles


def describe(graph: grimp.ImportGraph, cycle: tuple[str, ...]) -> str:
    """``a -> b (b imported at a:12) -> a (...)``: where each step of ``cycle`` is."""
    steps = [cycle[0]]
    for importer, imported in zip(cycle, cycle[1:]):
        lines = [d["line_number"] for d in graph.get_import_details(importer=importer,
                                                                    imported=imported)]
        steps.append(f"{imported} (line {', '.join(map(str, lines))} of {importer})")
    return " -> ".join(steps)


def test_no_module_imports_its_own_package_or_any_module_back():
    graph = grimp.build_graph(*PACKAGES, cache_dir=None)
    cycles = import_cycles(graph)
    assert not cycles, "import cycles:\n" + "\n".join(describe(graph, c) for c in cycles)


def planted(tmp_path: Path, monkeypatch, name: str, files: dict[str, str]) -> grimp.ImportGraph:
    """The import graph of a package ``name`` written under ``tmp_path`` from ``files``."""
    for relative, text in files.items():
        path = tmp_path / name / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    return grimp.build_graph(name, cache_dir=None)


PLANTED_CYCLES = {
    # The shape of issue 25: the façade opens lazily, the worker imports the façade lazily.
    "lazy_through_init": {
        "__init__.py": "def open_plant():\n    from lazy_through_init.isolated import Plant\n"
                       "    return Plant()\n",
        "isolated.py": "from lazy_through_init import worker\n\nclass Plant:\n    pass\n",
        "worker.py": "def serve():\n    from lazy_through_init import open_plant\n"
                     "    return open_plant()\n",
    },
    # A relative import at the top of a module, of a name its package's __init__ defines.
    "relative_at_top": {
        "__init__.py": "from relative_at_top.a import A\nLIMIT = 3\n",
        "a.py": "from . import LIMIT\n\nA = LIMIT\n",
    },
    # A module two levels down importing the top package back, inside a function.
    "deep_module": {
        "__init__.py": "from deep_module.sub.leaf import f\n",
        "sub/__init__.py": "",
        "sub/leaf.py": "def f():\n    import deep_module\n    return deep_module\n",
    },
}


@pytest.mark.parametrize("name", sorted(PLANTED_CYCLES))
def test_the_cycle_detector_finds_a_cycle_planted_through_a_package_init(name, tmp_path,
                                                                        monkeypatch):
    files = PLANTED_CYCLES[name]
    graph = planted(tmp_path, monkeypatch, name, files)
    cycles = import_cycles(graph)
    assert len(cycles) == 1, cycles
    cycle = cycles[0]
    assert cycle[0] == cycle[-1], cycle
    members = {f"{name}.{f[:-3]}".replace("/", ".").removesuffix(".__init__") for f in files
               if files[f]}
    assert set(cycle) == members, cycle


def test_the_cycle_detector_passes_a_package_whose_modules_share_a_module(tmp_path,
                                                                         monkeypatch):
    # The fixed shape: the façade and the worker import a third module; the worker imports
    # its sibling logger through the package (``from pkg import logger`` is the module).
    graph = planted(tmp_path, monkeypatch, "shared_module", {
        "__init__.py": "from shared_module.opening import open_plant\n"
                       "def isolated():\n    from shared_module import worker\n",
        "opening.py": "def open_plant():\n    return 1\n",
        "logger.py": "LINES = []\n",
        "worker.py": "from shared_module import logger\n\ndef serve():\n"
                     "    from shared_module.opening import open_plant\n    return open_plant()\n",
    })
    assert graph.direct_import_exists(importer="shared_module.worker",
                                      imported="shared_module.logger")
    assert import_cycles(graph) == []
