"""The bundled plant models are generated: ``python -m fmus.generate.bundled`` rewrites them.

:data:`BUNDLED` maps each bundled model folder of ``fmus/`` to the bundled robot description
it is generated from and its default initial pose. The folders are committed (the build and
the test models that reuse their C read them from there); a test checks that they are what
the generator prints today.
"""

from __future__ import annotations

import math
import shutil
import sys
import tempfile
from pathlib import Path

from controller.robots import description
from controller.robots.derive import cache, store
from controller.robots.loading import DESCRIPTIONS
from fmus.generate import write_sources

PACKAGE_DIR = Path(__file__).resolve().parent.parent
#: model folder -> (bundled robot, default q_start (rad)): the paper's pose for Planar2R.
BUNDLED = {"Planar2R": ("planar2r", (math.pi / 12, math.pi / 3))}


def generate(name: str, out: Path) -> None:
    """Write the model folder ``name`` of :data:`BUNDLED` into ``out`` (created)."""
    robot, start_q = BUNDLED[name]
    chain = description.read(DESCRIPTIONS / f"{robot}.toml")
    folder = cache.derived_folder(chain)
    model = store.read_model(folder)
    digest = store.read_table(folder)["digest"]
    with tempfile.TemporaryDirectory() as tmp:
        _, fmu_dir = write_sources(model, digest, Path(tmp), fmu_name=name, start_q=start_q)
        out.mkdir(parents=True, exist_ok=True)
        for path in sorted(fmu_dir.iterdir()):
            shutil.copy(path, out / path.name)


def main(argv: list[str]) -> int:
    for name in argv or list(BUNDLED):
        target = PACKAGE_DIR / name
        for old in target.glob("*"):
            old.unlink()
        generate(name, target)
        print(f"wrote {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
