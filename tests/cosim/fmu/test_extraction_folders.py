"""Extraction folders (/tmp/robocosim-<model>-p<pid>-*) never outlive their FMU: the owner
removes them on every path, a crash included (check, run --isolate, in-process), and the
folders of processes that were killed are removed at the next start."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from cosim import fmu
from cosim.cli import main
from cosim.doctor import Options, diagnose
from cosim.fmu import scratch
from cosim.fmu.archive import extract

SHORT = ["--set", "duration=1.0", "--set", "error_window=[0.5, 1.0]", "--quiet"]


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("robocosim-"))


def test_a_plant_removes_its_folder_when_closed_or_when_it_fails_to_open(tmp, bundled_fmus):
    plant = fmu.open_plant(fmu.read_info(bundled_fmus["2.0"]), ["tau1"], ["q1"])
    (folder,) = leftovers(tmp)
    assert f"-p{os.getpid()}-" in folder
    plant.close()
    with pytest.raises(Exception):
        fmu.open_plant(fmu.read_info(bundled_fmus["2.0"]), ["tau1"], ["no_such_output"])
    assert leftovers(tmp) == []


def test_check_of_a_crashing_fmu_leaves_no_folder(tmp, test_fmus):
    rows = diagnose(test_fmus["CrashAt05s"], Options(run_steps=40, cost_steps=100))
    assert any("crashed (signal SIGSEGV)" in r.detail for r in rows)
    assert leftovers(tmp) == []


def test_an_isolated_run_whose_fmu_crashes_leaves_no_folder(tmp, test_fmus, tmp_path):
    code = main(["run", "controller1", "--plant", str(test_fmus["CrashAt05s"]), "--isolate",
                 "--out", str(tmp_path / "run"), *SHORT])
    assert code == 1
    assert leftovers(tmp) == []


def test_an_in_process_crash_leaves_no_folder(tmp, test_fmus, tmp_path):
    command = [sys.executable, "-c", "from cosim.cli import entrypoint; entrypoint()", "run",
               "controller1", "--plant", str(test_fmus["CrashAt05s"]), "--set",
               "plant.isolate=false", "--out", str(tmp_path / "run"), *SHORT]
    done = subprocess.run(command, capture_output=True, timeout=300)
    assert done.returncode == -signal.SIGSEGV
    assert leftovers(tmp) == []


_KILLED = """
import os, signal, sys
from cosim import fmu
from cosim.fmu.archive import extract
extract(fmu.read_info(sys.argv[1]))
os.kill(os.getpid(), signal.SIGKILL)
"""


def test_folders_of_killed_processes_are_removed_at_the_next_start(tmp, bundled_fmus):
    done = subprocess.run([sys.executable, "-c", _KILLED, str(bundled_fmus["2.0"])],
                          timeout=120)
    assert done.returncode == -signal.SIGKILL
    (stale,) = leftovers(tmp)
    alive = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        kept = tmp / f"robocosim-Other-p{alive.pid}-abc"      # a live owner's
        kept.mkdir()
        (kept / ".robocosim-owner").write_text(f"{alive.pid}\n")
        foreign = tmp / "robocosim-Foreign-p999999999-xyz"     # no marker: not ours
        foreign.mkdir()
        info = fmu.read_info(bundled_fmus["2.0"])
        fresh = extract(info)                                  # the next start
        try:
            assert not (tmp / stale).exists()
            assert kept.is_dir() and foreign.is_dir()
        finally:
            scratch.remove(fresh)
    finally:
        alive.kill()
        alive.wait()
    assert scratch.remove_stale() == 1 and not kept.exists() and foreign.is_dir()
