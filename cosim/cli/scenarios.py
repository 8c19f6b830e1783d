"""``robocosim scenarios`` and ``robocosim scenario show NAME``."""

from __future__ import annotations

import argparse


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("scenarios", help="list the bundled scenarios")
    p.set_defaults(func=list_them)
    return p


def list_them(args) -> int:
    from cosim import scenario

    names = scenario.bundled_names()
    width = max(map(len, names))
    for name in names:
        sc = scenario.load(name)
        print(f"{name.ljust(width)}  {sc.data['description']}")
    print("\nshow one with `robocosim scenario show NAME`; run it with `robocosim run NAME`")
    return 0
