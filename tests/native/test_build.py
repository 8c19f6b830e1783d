"""The C library is compiled once into the cache and found again without compiling; a broken
entry is rebuilt; builds that race all end with a good library. The compiler is a stand-in
here (it writes a file), so these tests are about the cache, not about C."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from controller.native import build
from robocosim import cachedir
from robocosim.cachedir import CACHE_VARIABLE
from robocosim.errors import BuildError

LIBRARY_BYTES = b"\x7fELF" + bytes(range(256)) * 64


@pytest.fixture
def compiles(monkeypatch, tmp_path) -> list:
    """A cache of the test's own and a stand-in compiler; the list of its runs."""
    monkeypatch.setenv(CACHE_VARIABLE, str(tmp_path / "cache"))
    runs = []

    def compile_shared(sources, output, *, include_dirs=(), flags=(), what=""):
        runs.append(tuple(flags))
        time.sleep(0.2)  # long enough for concurrent builds to overlap
        Path(output).write_bytes(LIBRARY_BYTES)

    monkeypatch.setattr(build.compiler, "compile_shared", compile_shared)
    return runs


def _leftovers(path: Path) -> list[str]:
    return sorted(p.name for p in path.parent.parent.iterdir() if p.name.startswith("."))


def test_a_second_load_finds_the_library_without_compiling(compiles):
    first = build.library_path(sanitize=False)
    modified = first.stat().st_mtime_ns
    assert build.library_path(sanitize=False) == first
    assert len(compiles) == 1 and first.stat().st_mtime_ns == modified
    assert first.read_bytes() == LIBRARY_BYTES
    assert first.parent.parent == Path(os.environ[CACHE_VARIABLE]) / "native"


@pytest.mark.parametrize("damage", ["truncate", "delete", "delete the record"])
def test_a_broken_entry_is_rebuilt(compiles, damage):
    path = build.library_path(sanitize=False)
    if damage == "truncate":
        path.write_bytes(LIBRARY_BYTES[:100])
    elif damage == "delete":
        path.unlink()
    else:
        (path.parent / build.RECORD).unlink()
    assert build.library_path(sanitize=False) == path
    assert len(compiles) == 2 and path.read_bytes() == LIBRARY_BYTES
    assert _leftovers(path) == []


def test_builds_that_race_all_end_with_the_same_good_library(compiles):
    paths, errors = [], []

    def load():
        try:
            paths.append(build.library_path(sanitize=False))
        except Exception as exc:  # reported below
            errors.append(exc)

    threads = [threading.Thread(target=load) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and len(set(paths)) == 1
    assert len(compiles) >= 2  # they did overlap
    assert paths[0].read_bytes() == LIBRARY_BYTES and _leftovers(paths[0]) == []


def test_sanitized_and_plain_builds_are_separate_entries(compiles):
    plain = build.library_path(sanitize=False)
    sanitized = build.library_path(sanitize=True)
    assert plain != sanitized
    assert "-fsanitize=address,undefined" in compiles[1]
    assert "-fsanitize=address,undefined" not in compiles[0]
    assert set(compiles[0]) >= {"-Werror", "-ffp-contract=off"}


def test_the_key_covers_every_source(monkeypatch, tmp_path):
    copy = tmp_path / "c"
    shutil.copytree(build.SOURCE_DIR, copy)
    monkeypatch.setattr(build, "SOURCE_DIR", copy)
    before = build.digest(build.flags(False))
    header = copy / "vec.h"
    header.write_text(header.read_text() + "\n")
    assert build.digest(build.flags(False)) != before
    assert build.digest(build.flags(True)) != build.digest(build.flags(False))


def test_what_a_killed_build_left_behind_is_removed_by_the_next(compiles, tmp_path):
    root = tmp_path / "cache" / "native"
    dead = root / ".0123456789abcdef01234567.999999999.x1y2z3"  # no such pid
    dead.mkdir(parents=True)
    (dead / build.LIBRARY).write_bytes(LIBRARY_BYTES[:10])
    path = build.library_path(sanitize=False)
    assert not dead.exists() and _leftovers(path) == []


def test_a_failed_compile_raises_and_leaves_no_entry(monkeypatch, tmp_path):
    monkeypatch.setenv(CACHE_VARIABLE, str(tmp_path / "cache"))

    def compile_shared(sources, output, **kwargs):
        raise BuildError("compiling robocosim's C library failed (cc exited with 1)")

    monkeypatch.setattr(build.compiler, "compile_shared", compile_shared)
    with pytest.raises(BuildError, match="exited with 1"):
        build.library_path(sanitize=False)
    assert list((tmp_path / "cache" / "native").iterdir()) == []


def test_two_processes_building_at_once_both_load_a_good_library(tmp_path):
    """With the real compiler: two fresh interpreters, one empty cache, started together."""
    code = ("from controller.native import build, library; import numpy as np; "
            "lib = library.library(); out = np.empty(64, dtype=np.int64); "
            "assert lib.rc_robot_layout(out.ctypes.data, 64) > 1; "
            "print(build.library_path())")
    env = {**os.environ, CACHE_VARIABLE: str(tmp_path / "cache")}
    env.pop(build.SANITIZE_VARIABLE, None)
    children = [subprocess.Popen([sys.executable, "-c", code], env=env, cwd=tmp_path,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                for _ in range(2)]
    results = [child.communicate(timeout=300) + (child.returncode,) for child in children]
    assert [r[2] for r in results] == [0, 0], [r[1] for r in results]
    paths = {Path(r[0].strip()) for r in results}
    assert len(paths) == 1
    path = paths.pop()
    assert cachedir._valid(path.parent, build.LIBRARY) and _leftovers(path) == []
