"""``robocosim build-fmus``: compile the bundled plant FMUs (FMI 2.0 and 3.0).

Other commands build them on demand (:func:`fmus.build.ensure_bundled`); this one builds
them ahead of time, into another folder with ``--out``, or again with ``--force``.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``build-fmus`` on ``subparsers`` and return its parser."""
    parser = subparsers.add_parser(
        "build-fmus", help="compile the bundled plant FMUs",
        description="Compile the bundled plant FMUs (FMI 2.0 and 3.0, Co-Simulation and "
                    "Model Exchange) with the machine's C compiler ($CC, cc or gcc), and a "
                    "Windows DLL into each where the MinGW-w64 cross-compiler "
                    "(x86_64-w64-mingw32-gcc) is installed.")
    parser.add_argument("--force", action="store_true",
                        help="rebuild even the FMUs that are newer than their sources")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="build directory (default: fmus/build in the package); the FMUs "
                             "go to DIR/fmi2/ and DIR/fmi3/")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Build, print one line per FMU, return 0; a BuildError reaches ``main``."""
    from cosim.cli.export import note_windows
    from fmus.bundled import build_bundled

    for path in build_bundled(out_dir=args.out, force=args.force, windows_binary=True):
        print(path)
    note_windows()
    return 0
