"""The ``robocosim`` command line.

Each subcommand is a module of this package with ``add_parser(subparsers)``, which
registers its options, sets ``func`` to a ``run(args) -> int`` and returns its parser. ``main(argv)`` is
testable in-process; ``entrypoint()`` only calls it.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import os
import sys
import traceback

from robocosim.errors import BuildError, RobocosimError

#: Control characters as escapes: an error names what the user or an FMU wrote (a key, a
#: logged line), and must stay one line whatever that holds.
_ESCAPES = {c: repr(chr(c))[1:-1] for c in (*range(32), 127)}


def one_line(exc: RobocosimError) -> str:
    """The error's message on one line (a compiler's own output excepted)."""
    text = str(exc)
    return text if isinstance(exc, BuildError) else text.translate(_ESCAPES)

#: Subcommand modules, in the order ``robocosim --help`` lists them.
SUBCOMMANDS = ("run", "serve", "paper", "sweep", "export", "scenarios", "scenario_show",
               "robot", "inspect_fmu", "check", "build_fmus", "report", "analyze", "design")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="robocosim",
        description="Co-simulate adaptive task-space robot controllers against plant FMUs.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in SUBCOMMANDS:
        command = importlib.import_module(f"cosim.cli.{name}").add_parser(sub)
        command.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                             help="show tracebacks on errors")
    return parser


@functools.lru_cache(maxsize=1)
def _parser() -> argparse.ArgumentParser:
    """The parser of :func:`main`, built once per process (parsing leaves it as it was)."""
    return build_parser()


def main(argv: list[str] | None = None) -> int:
    """Run the CLI on ``argv``; return the exit code (0 ok, 1 run failed, 2 bad input)."""
    args = _parser().parse_args(argv)
    try:
        return int(args.func(args))
    except RobocosimError as exc:
        if args.debug:
            traceback.print_exc()
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:              # the reader went away (robocosim inspect X | head)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


def entrypoint() -> None:
    sys.exit(main(sys.argv[1:]))
