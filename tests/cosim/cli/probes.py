"""Probes of issue 20 (hostile inputs): each input the issue lists, rebuilt and run again.

Run from the repository root:

    .venv/bin/python -m tests.cosim.cli.probes [--only N[,M...]] [--keep] [--markdown FILE]

Every probe builds its hostile input in a fresh temporary folder (under one root made by
:func:`tempfile.mkdtemp`, removed at the end unless ``--keep``), from the test arm
``tests/controller/robots/urdfs/textbook_2r.urdf`` or from ``robocosim export controller1``'s
system.ssp, and runs the ``robocosim`` command of the venv in a subprocess, with a timeout, a
memory limit (RLIMIT_AS) where it could exhaust memory and a file-size limit where it could
fill the disk. robocosim's cache, TMPDIR and HOME point into the root, so nothing is written
outside it; a payload that would run code only ever ``touch``-es a sentinel file inside the
probe's folder. Nothing contacts any address. Recorded for each probe: the exit code of each
command, the first line of its stderr (the ``error:`` line, or a traceback's last line), the
seconds, whether a sentinel appeared, and whether anything in the probe's folder outside its
output folder changed (victim files, symlink targets). Each probe gives a verdict: "handled"
(a one-line error naming the element with exit 2, or a correct result; nothing ran; nothing
outside --out touched) or "NOT handled" with what happened.

This is a script, not a test module (pytest does not collect it): it prints a Markdown table
and, with ``--markdown``, writes docs/hostile-inputs.md.
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import os
import platform
import pwd
import re
import resource
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable
from xml.sax.saxutils import quoteattr

REPO = Path(__file__).resolve().parents[3]
BIN = REPO / ".venv" / "bin"
CLI = BIN / "robocosim"
PYTHON = BIN / "python"
URDF = REPO / "tests" / "controller" / "robots" / "urdfs" / "textbook_2r.urdf"
TEMPLATE = URDF.read_text(encoding="utf-8")
GB = 1 << 30
TIMEOUT = 60.0

HANDLED = "handled"
NOT = "NOT handled"


# --------------------------------------------------------------------------- running


@dataclass
class Step:
    label: str
    argv: list[str]
    rc: int | str            # an exit code, "timeout" or "killed"
    out: str
    err: str
    seconds: float

    @property
    def traceback(self) -> bool:
        return "Traceback (most recent call last)" in self.err

    @property
    def error_lines(self) -> list[str]:
        return [line for line in self.err.splitlines() if line.startswith("error:")]

    @property
    def first(self) -> str:
        """The first line that says what happened: the ``error:`` line, a traceback's last
        line, or else the first non-empty line of stderr."""
        lines = [line.strip() for line in self.err.splitlines() if line.strip()]
        if self.error_lines:
            line = self.error_lines[0]
        elif self.traceback:
            line = "Traceback: " + lines[-1]
        else:
            line = next((l for l in lines if not l.startswith("note:")), lines[0] if lines
                        else "")
        return trim(line)

    def one_line_error(self, *words: str) -> bool:
        """Exit 2 with one ``error:`` line and no traceback, naming each of ``words``."""
        text = self.error_lines[0].lower() if self.error_lines else ""
        return (self.rc == 2 and len(self.error_lines) == 1 and not self.traceback
                and all(w.lower() in text for w in words))

    def short(self) -> str:
        return f"{self.label}: exit {self.rc}, {self.seconds:.1f} s" + (
            f", `{md(self.first)}`" if self.first and self.rc != 0 else "")


def trim(text: str, n: int = 150) -> str:
    text = " ".join(text.split())
    return text if len(text) <= n else text[:n - 3] + "..."


def md(text: str) -> str:
    return text.replace("|", "\\|").replace("`", "'")


class Root:
    """The temporary root: the shared cache, TMPDIR and HOME, and the base artefacts."""

    def __init__(self, keep: bool):
        self.path = Path(tempfile.mkdtemp(prefix="rc", dir="/tmp"))
        self.keep = keep
        for name in ("cache", "tmp", "home", "pycache", "logs"):
            (self.path / name).mkdir()
        self._base: dict[str, Path] = {}

    def env(self, cache: Path | None = None, tmp: Path | None = None) -> dict[str, str]:
        env = {k: v for k, v in os.environ.items() if not k.startswith("ROBOCOSIM_")}
        env.update(ROBOCOSIM_CACHE_DIR=str(cache or self.path / "cache"),
                   TMPDIR=str(tmp or self.path / "tmp"), HOME=str(self.path / "home"),
                   XDG_CACHE_HOME=str(self.path / "home" / ".cache"),
                   MPLCONFIGDIR=str(self.path / "home" / "mpl"),
                   NUMBA_CACHE_DIR=str(self.path / "home" / "numba"),
                   PYTHONPYCACHEPREFIX=str(self.path / "pycache"),
                   OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
        env.pop("http_proxy", None)
        env.pop("https_proxy", None)
        return env

    def base(self, what: str) -> Path:
        """Shared, read-only inputs made once: ``arm`` (the textbook arm derived),
        ``scenario`` (scenario init of it, beside it), ``export`` (export controller1)."""
        if what in self._base:
            return self._base[what]
        folder = self.path / "base"
        folder.mkdir(exist_ok=True)
        probe = Probe(self, folder)
        if what == "arm":
            probe.need(probe.run("derive", ["robot", "derive", URDF, "--tip", "tip", "--task",
                                            "x,y", "--out", folder / "arm"]))
            self._base[what] = folder / "arm"
        elif what == "scenario":
            self.base("arm")
            probe.need(probe.run("init", ["scenario", "init", folder / "arm", "--law",
                                          "controller1", "--out", folder / "arm.toml"]))
            self._base[what] = folder / "arm.toml"
        elif what == "export":
            probe.need(probe.run("export", ["export", "controller1", "--out",
                                            folder / "exp"], timeout=180))
            self._base[what] = folder / "exp"
        return self._base[what]

    def close(self) -> None:
        if self.keep:
            print(f"kept {self.path}", file=sys.stderr)
            return
        shutil.rmtree(self.path, ignore_errors=True)


class Setup(Exception):
    """A probe's own preparation failed (not a finding about robocosim)."""


class Probe:
    """One probe's folder, its commands and its findings."""

    def __init__(self, root: Root, folder: Path):
        self.root, self.dir = root, folder
        self.dir.mkdir(parents=True, exist_ok=True)
        self.sentinel = self.dir / "SENTINEL-"
        self.steps: list[Step] = []

    # inputs
    def write(self, name: str, text: str | bytes) -> Path:
        path = self.dir / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            path.write_text(text, encoding="utf-8")
        return path

    def copy_arm(self, name: str = "arm") -> Path:
        target = self.dir / name
        shutil.copytree(self.root.base("arm"), target, symlinks=True)
        return target

    def scenario_for(self, arm: Path, name: str = "arm.toml") -> Path:
        """The base scenario, pointed at ``arm`` (beside it)."""
        text = self.root.base("scenario").read_text(encoding="utf-8")
        text = text.replace('"./arm"', f'"./{arm.name}"').replace('"arm/', f'"{arm.name}/')
        return self.write(name, text)

    def payload(self, k: int = 0) -> str:
        return f"touch {self.sentinel}{k}"

    # running
    def run(self, label: str, args, *, timeout: float = TIMEOUT, mem: int | None = None,
            fsize: int | None = None, env: dict | None = None, user: str | None = None,
            prefix: list[str] | None = None, program: Path = CLI) -> Step:
        argv = [*(prefix or []), str(program), *map(str, args)]
        ids = pwd.getpwnam(user) if user else None

        def limits():
            if mem:
                resource.setrlimit(resource.RLIMIT_AS, (mem, mem))
            if fsize:
                resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
            if ids:
                os.setgroups([])
                os.setgid(ids.pw_gid)
                os.setuid(ids.pw_uid)

        start = time.monotonic()
        proc = subprocess.Popen(argv, cwd=self.dir, env=env or self.root.env(),
                                stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, preexec_fn=limits,
                                start_new_session=True)
        try:
            out, err = proc.communicate(timeout=timeout)
            rc: int | str = proc.returncode
            if isinstance(rc, int) and rc < 0:
                rc = f"killed by {signal.Signals(-rc).name}"
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, err = proc.communicate()
            rc = f"timeout {timeout:g} s"
        step = Step(label, argv, rc, out.decode("utf-8", "replace"),
                    err.decode("utf-8", "replace"), time.monotonic() - start)
        self.steps.append(step)
        safe = re.sub(r"\W", "_", label)
        log = self.root.path / "logs" / f"{self.dir.name}-{len(self.steps)}-{safe}"
        log.with_suffix(".out").write_text(step.out, encoding="utf-8")
        log.with_suffix(".err").write_text(" ".join(argv) + "\n\n" + step.err, encoding="utf-8")
        return step

    def need(self, step: Step) -> Step:
        if step.rc != 0:
            raise Setup(f"{step.label} failed: exit {step.rc}: {step.first}")
        return step

    def ran(self) -> list[str]:
        """Sentinel files anywhere under the probe's folder."""
        return sorted(str(p.relative_to(self.dir))
                      for p in self.dir.rglob(f"{self.sentinel.name}*"))

    def snapshot(self, *outs: Path) -> dict[str, tuple]:
        """What is in the probe's folder outside ``outs``: kind, size, hash, link target."""
        skip = [Path(os.path.abspath(o)) for o in outs]
        found = {}
        for dirpath, dirnames, filenames in os.walk(self.dir):
            here = Path(dirpath)
            dirnames[:] = [d for d in dirnames if here / d not in skip]
            for name in [*dirnames, *filenames]:
                path = here / name
                if path in skip:
                    continue
                info = os.lstat(path)
                if stat.S_ISLNK(info.st_mode):
                    found[str(path.relative_to(self.dir))] = ("link", os.readlink(path))
                elif stat.S_ISREG(info.st_mode):
                    digest = (hashlib.sha256(path.read_bytes()).hexdigest()
                              if info.st_size < (64 << 20) else info.st_mtime_ns)
                    found[str(path.relative_to(self.dir))] = ("file", info.st_size, digest)
                elif stat.S_ISDIR(info.st_mode):
                    found[str(path.relative_to(self.dir))] = ("dir",)
        return found


def changed(before: dict, after: dict) -> list[str]:
    keys = sorted(set(before) | set(after))
    return [k for k in keys if before.get(k) != after.get(k)]


@dataclass
class Row:
    number: str
    heading: str
    short: str
    command: str
    before: str
    after: str = ""
    verdict: str = ""
    seconds: float = 0.0
    sentinel: bool = False
    outside: list[str] = field(default_factory=list)


@dataclass
class Spec:
    number: str
    heading: str
    short: str
    command: str
    before: str
    function: Callable


PROBES: list[Spec] = []
_HEADING = [""]


def heading(text: str) -> None:
    _HEADING[0] = text


def probe(short: str, command: str, before: str):
    def register(function):
        PROBES.append(Spec(str(len(PROBES) + 1), _HEADING[0], short, command, before,
                           function))
        return function
    return register


def verdict(p: Probe, ok: bool, why: str, outside: list[str] | None = None) -> tuple[str, str]:
    """The verdict: handled only when ``ok`` and no sentinel and nothing outside changed."""
    problems = []
    ran = p.ran()
    if ran:
        problems.append(f"CODE RAN (sentinel {', '.join(ran)})")
    if outside:
        problems.append(f"changed outside --out: {', '.join(outside[:4])}")
    tracebacks = [s.label for s in p.steps if s.traceback]
    if tracebacks and ok:
        problems.append(f"traceback in {', '.join(tracebacks)}")
    if not ok:
        problems.append(why)
    if problems:
        return NOT, "; ".join(problems)
    return HANDLED, why


def urdf_with(names: dict[str, str], text: str = TEMPLATE) -> str:
    """The test arm with names replaced (every ``"old"`` attribute value)."""
    for old, new in sorted(names.items(), key=lambda kv: -len(kv[0])):
        text = text.replace(f'"{old}"', quoteattr(new))
    return text


def derive(p: Probe, description: Path, out: Path, *extra, label: str = "derive",
           **kw) -> Step:
    return p.run(label, ["robot", "derive", description, "--out", out, *extra], **kw)


# ---------------------------------------------------------------------------- SSP edits


def ssp_members(ssp: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(ssp) as z:
        return {n: z.read(n) for n in z.namelist()}


def write_ssp(path: Path, members: dict[str, bytes]) -> Path:
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return path


def tampered_ssp(p: Probe, edit: Callable[[dict[str, bytes]], None],
                 name: str = "system.ssp") -> Path:
    members = ssp_members(p.root.base("export") / "system.ssp")
    edit(members)
    return write_ssp(p.dir / name, members)


def replace_member(members: dict, name: str, old: str, new: str, count: int = 1) -> None:
    text = members[name].decode("utf-8")
    if old not in text:
        raise Setup(f"{old!r} not in {name}")
    members[name] = text.replace(old, new, count).encode("utf-8")


SSD = "SystemStructure.ssd"
CONTROLLER_SSV = 'source="resources/controller.ssv"'


def run_ssp(p: Probe, ssp: Path, **kw) -> Step:
    return p.run("run", ["run", ssp, "--out", p.dir / "run", "--quiet"], **kw)


# =============================================================================== probes
# In the issue's order, grouped by its headings.

heading("A name in a URDF runs code")


def _names_probe(p: Probe, names: dict[str, str], tip: str = "tip", *,
                 export: bool = False) -> tuple[str, str, str]:
    urdf = p.write("arm.urdf", urdf_with(names))
    arm = p.dir / "arm"
    steps = [derive(p, urdf, arm, "--tip", tip, "--task", "x,y")]
    if steps[-1].rc == 0:
        steps.append(p.run("init", ["scenario", "init", arm, "--law", "controller1", "--out",
                                    p.dir / "arm.toml"]))
    if steps[-1].rc == 0 and export:
        steps.append(p.run("export", ["export", p.dir / "arm.toml", "--out", p.dir / "exp"],
                           timeout=180))
        if steps[-1].rc == 0:
            steps.append(run_ssp(p, p.dir / "exp" / "system.ssp"))
    elif steps[-1].rc == 0:
        steps.append(p.run("run", ["run", p.dir / "arm.toml", "--out", p.dir / "run",
                                   "--quiet"]))
    after = "; ".join(s.short() for s in steps)
    all_ok = all(s.rc == 0 for s in steps)
    refused = steps[0].one_line_error()
    ok = all_ok or refused
    why = ("derives, runs; payload inert" if all_ok else
           "refused at derive with one line" if refused else
           f"{steps[-1].label} failed: {steps[-1].first}")
    return (after, *verdict(p, ok, why))


@probe("link name breaks out of a C string in model.c",
       "robot derive ARM.urdf (link2 = `x\");}{extern int system(...);system(\"touch R\");}"
       "if(0){snprintf(message,size,\"`); scenario init; run",
       "compiled into model.c; `run` ran the command in-process")
def p_link_c_string(p: Probe):
    name = (f'x");}}{{extern int system(const char*);system("{p.payload(1)}");}}'
            f'if(0){{snprintf(message,size,"')
    return _names_probe(p, {"link2": name})


@probe("robot name closes a C comment (constructor)",
       "robot derive ARM.urdf (robot name `c*/int system(const char*);__attribute__((constructor))"
       "static void p(){system(\"touch R\");}/*`); scenario init; export; run system.ssp",
       "ran when fmpy loaded the plant FMU, and again for controller.fmu")
def p_robot_c_comment(p: Probe):
    # The issue's payload used __asm__(".pushsection .init_array"); a constructor attribute
    # escapes the same C comment and runs at load as well, in fewer than 128 characters.
    name = (f'c*/int system(const char*);__attribute__((constructor))static void p()'
            f'{{system("{p.payload(2)}");}}/*')
    return _names_probe(p, {"textbook_2r": name}, export=True)


@probe("robot name breaks out of a Python docstring",
       "robot derive ARM.urdf (robot name `rp\"\"\"; __import__(\"os\").system(\"touch R\"); "
       "\"\"\"`); scenario init; run",
       "broke out of kernels.py's docstring; `scenario init` ran it")
def p_robot_docstring(p: Probe):
    name = f'rp"""; __import__("os").system("{p.payload(3)}"); """'
    return _names_probe(p, {"textbook_2r": name})


heading("A derived folder is executed, not read")

KERNELS_PAYLOAD = 'import os\nos.system("{cmd}")\n'


@probe("DIR/kernels.py with a payload",
       "add DIR/kernels.py (and fmu/kernels.py) running `touch R`; scenario init DIR; run; "
       "export",
       "`load(DIR)` exec_module'd kernels.py on scenario init, run and export")
def p_kernels_py(p: Probe):
    arm = p.copy_arm()
    for rel in ("kernels.py", "fmu/kernels.py", "__init__.py"):
        (arm / rel).write_text(KERNELS_PAYLOAD.format(cmd=p.payload(4)), encoding="utf-8")
    scen = p.dir / "arm.toml"
    steps = [p.run("init", ["scenario", "init", arm, "--law", "controller1", "--out", scen])]
    if steps[-1].rc == 0:
        steps.append(p.run("run", ["run", scen, "--out", p.dir / "run", "--quiet"]))
        steps.append(p.run("export", ["export", scen, "--out", p.dir / "exp"], timeout=180))
    ok = all(s.rc == 0 for s in steps)
    return ("; ".join(s.short() for s in steps),
            *verdict(p, ok, "kernels.py ignored; init, run, export work" if ok else
                     f"{steps[-1].label} failed: {steps[-1].first}"))


@probe("scenario `robot = \"../../anywhere\"`",
       "a/b/s.toml with robot = \"../../anywhere\", a folder of model.toml, ports.toml, fmi2/ "
       "and a kernels.py payload (no description.toml); run a/b/s.toml",
       "loaded any folder holding a model.toml (and ran its kernels.py)")
def p_robot_path(p: Probe):
    base = p.root.base("arm")
    anywhere = p.dir / "anywhere"
    anywhere.mkdir()
    for name in ("model.toml", "ports.toml"):
        shutil.copy(base / name, anywhere / name)
    shutil.copytree(base / "fmi2", anywhere / "fmi2")
    (anywhere / "kernels.py").write_text(KERNELS_PAYLOAD.format(cmd=p.payload(5)))
    text = p.root.base("scenario").read_text(encoding="utf-8")
    text = text.replace('"./arm"', '"../../anywhere"').replace('"arm/', '"../../anywhere/')
    scen = p.write("a/b/s.toml", text)
    step = p.run("run", ["run", scen, "--out", p.dir / "run", "--quiet"])
    ok = step.one_line_error("description.toml")
    return (step.short(), *verdict(p, ok, "refused: not a derived folder (no "
                                   "description.toml); nothing imported" if ok else
                                   f"exit {step.rc}: {step.first}"))


@probe("cache entry: kernels.py payload and an edited model.toml",
       "in a cache of the arm alone, add kernels.py (touch R) to the entry and change a_k "
       "joint2_x 0.5 -> 0.7 in its model.toml; scenario init DIR (robot show DIR too)",
       "the cache's kernels.py was executed like the folder's")
def p_cache_kernels(p: Probe):
    arm = p.copy_arm()
    cache = p.dir / "cache"                  # a cache of its own, holding only the arm
    cache.mkdir()
    env = p.root.env(cache=cache)
    p.need(p.run("init (fills the cache)", ["scenario", "init", arm, "--law", "controller1",
                                            "--out", p.dir / "first.toml"], env=env))
    entries = [e for e in (cache / "robots").iterdir() if e.is_dir()]
    mine = [e for e in entries if 'name = "textbook_2r"' in (e / "model.toml").read_text()]
    if len(mine) != 1:
        raise Setup(f"expected one cache entry of the arm, found {len(mine)}")
    for entry in entries:
        (entry / "kernels.py").write_text(KERNELS_PAYLOAD.format(cmd=p.payload(6)))
    model = mine[0] / "model.toml"
    model.write_text(model.read_text().replace(
        '{ name = "joint2_x", expression = "joint2_x", value = 0.5 }',
        '{ name = "joint2_x", expression = "joint2_x", value = 0.7 }'))
    show = p.run("show", ["robot", "show", arm], env=env)
    init = p.run("init", ["scenario", "init", arm, "--law", "controller1", "--out",
                          p.dir / "arm.toml"], env=env)
    regenerated = model.exists() and "value = 0.7" not in model.read_text()
    edited_shown = bool(re.search(r"joint2_x\s.*0\.7\b", show.out))
    ok = show.rc == 0 and init.rc == 0 and regenerated and not edited_shown
    why = ("entry regenerated (value 0.5 again), kernels.py ignored" if ok else
           f"show exit {show.rc}, init exit {init.rc}, entry regenerated: {regenerated}, "
           f"edited value shown: {edited_shown}")
    return f"{show.short()}; {init.short()}", *verdict(p, ok, why)


@probe("model.toml expression `__import__('os').system(...)`",
       "edit DIR/model.toml and the cache entry's: expression = \"__import__('os').system("
       "'touch R')\"; robot show DIR; robot derive ARM.urdf --out DIR again; scenario init DIR",
       "`sympify` evaluated it: the command ran during a later derive")
def p_sympify(p: Probe):
    arm = p.copy_arm()
    cache = p.dir / "cache"
    shutil.copytree(p.root.path / "cache", cache, symlinks=True)
    hostile = f"__import__('os').system('{p.payload(7)}')"
    targets = [arm / "model.toml", *[e / "model.toml" for e in (cache / "robots").iterdir()
                                     if (e / "model.toml").exists()]]
    for model in targets:
        text = model.read_text()
        text = text.replace('expression = "Izz_link2"', f'expression = "{hostile}"')
        text = text.replace('expression = "joint2_x"', f'expression = "{hostile}"')
        model.write_text(text)
    env = p.root.env(cache=cache)
    show = p.run("show", ["robot", "show", arm], env=env)
    again = derive(p, URDF, arm, "--tip", "tip", "--task", "x,y", label="derive", env=env)
    init = p.run("init", ["scenario", "init", arm, "--law", "controller1", "--out",
                          p.dir / "arm.toml"], env=env)
    ok = (show.one_line_error("model.toml") or show.rc == 0) and again.rc == 0 and init.rc == 0
    shown = ("show refused the edited model.toml in one line" if show.rc == 2 else
             "show printed the expression as text")
    why = (f"{shown}; derive again and init work; the expression never evaluated" if ok else
           f"show exit {show.rc}, derive exit {again.rc}, init exit {init.rc}: "
           f"{(show if show.rc not in (0, 2) else again if again.rc else init).first}")
    return f"{show.short()}; {again.short()}; {init.short()}", *verdict(p, ok, why)


@probe("description.toml edited after derive (axis reversed)",
       "DIR/description.toml: joint2 axis [0,0,1] -> [0,0,-1]; export S.toml (robot = DIR)",
       "silently changed the exported controller against the plant")
def p_description_edit(p: Probe):
    arm = p.copy_arm()
    desc = arm / "description.toml"
    text = desc.read_text()
    start = text.index('name = "joint2"')
    end = text.index("[[", start)
    section = text[start:end]
    flipped = re.sub(r"axis = \[\s*0\.0,\s*0\.0,\s*1\.0,\s*\]",
                     "axis = [\n    0.0,\n    0.0,\n    -1.0,\n]", section)
    if flipped == section:
        raise Setup("joint2's axis not found in description.toml")
    desc.write_text(text[:start] + flipped + text[end:])
    scen = p.scenario_for(arm)
    step = p.run("export", ["export", scen, "--out", p.dir / "exp"], timeout=180)
    ok = step.one_line_error("description.toml") or step.one_line_error("model.toml")
    return step.short(), *verdict(p, ok, "refused: derive again" if ok else
                                  f"exit {step.rc}: {step.first}")


heading("Writing or deleting outside what the user asked")


@probe("derive --out DIR holding model.toml and the user's files",
       "DIR = {model.toml, thesis.tex}: robot derive ARM.urdf --out DIR; then a derived "
       "DIR2 + notes.txt: derive --out DIR2 again",
       "rmtree'd DIR, the user's files with it")
def p_derive_rmtree(p: Probe):
    out = p.dir / "out"
    out.mkdir()
    (out / "model.toml").write_text("# the user's model.toml\n")
    (out / "thesis.tex").write_text("\\documentclass{article} % years of work\n")
    before = p.snapshot()
    first = derive(p, URDF, out, "--tip", "tip", "--task", "x,y")
    outside = changed(before, p.snapshot())          # the user's files in DIR included
    arm = p.copy_arm("out2")
    (arm / "notes.txt").write_text("the user's notes\n")
    second = derive(p, URDF, arm, "--tip", "tip", "--task", "x,y")
    notes = (arm / "notes.txt").exists() and "notes" in (arm / "notes.txt").read_text()
    ok = first.one_line_error("out") and second.rc == 0 and notes
    why = ("refused a folder holding other files; a re-derive kept notes.txt" if ok else
           f"first exit {first.rc}: {first.first}; re-derive exit {second.rc}, "
           f"notes.txt kept: {notes}")
    return f"{first.short()}; {second.short()}", *verdict(p, ok, why, outside)


@probe("export --out D with D/controller.fmu -> victim",
       "D/controller.fmu -> ../victim, D/system.ssp -> ../victim2 (symlinks); "
       "export controller1 --out D",
       "wrote through the symlink: the victim was overwritten")
def p_export_symlink(p: Probe):
    out = p.dir / "D"
    out.mkdir()
    p.write("victim", "the victim's bytes\n")
    p.write("victim2", "the second victim's bytes\n")
    os.symlink("../victim", out / "controller.fmu")
    os.symlink("../victim2", out / "system.ssp")
    before = p.snapshot(out)
    step = p.run("export", ["export", "controller1", "--out", out], timeout=180)
    outside = changed(before, p.snapshot(out))
    links = [n for n in ("controller.fmu", "system.ssp") if (out / n).is_symlink()]
    ok = step.rc == 0 or step.one_line_error("out")
    how = ("refused D" if step.rc == 2 else
           "replaced the links by files (victims intact)" if not links else
           f"links left: {links}")
    why = (f"{how}; note: D held foreign files and export did not refuse it (no marker "
           "check)" if step.rc == 0 else how) if ok else f"exit {step.rc}: {step.first}"
    return step.short(), *verdict(p, ok, why, outside)


@probe("export --out /",
       "export controller1 --out /, in a private mount namespace where / is remounted "
       "read-only (cache and TMPDIR on a tmpfs)",
       "wrote controller.fmu, plant.fmu and system.ssp into /")
def p_export_root(p: Probe):
    # Run as root on this machine, an export that does not refuse / would write into /
    # (cosim/ssp/export.py: out.mkdir(exist_ok=True), then publish). So it runs in its own
    # mount namespace, where / is a read-only bind of the same file system and only a tmpfs
    # under the probe's folder is writable: a refusal shows as robocosim's one-line error,
    # no refusal as a failed write (EROFS), and / outside the namespace is never touched.
    if shutil.which("unshare") is None:
        return "skipped", "skipped", "no unshare here: not safe to run as root"
    own = p.dir / "own"
    own.mkdir()
    env = p.root.env(cache=own / "cache", tmp=own / "tmp")
    env.update(HOME=str(own / "home"), PYTHONPYCACHEPREFIX=str(own / "pyc"),
               XDG_CACHE_HOME=str(own / "home"), MPLCONFIGDIR=str(own / "home"),
               NUMBA_CACHE_DIR=str(own / "home"))
    script = (f'mount -t tmpfs -o size=1g tmpfs "{own}" && mkdir "{own}/cache" "{own}/tmp" '
              f'"{own}/home" && mount -o remount,bind,ro / && exec "$0" "$@"')
    top = set(os.listdir("/"))
    step = p.run("export", ["export", "controller1", "--out", "/"], env=env, timeout=240,
                 prefix=["unshare", "-m", "--propagation", "private", "sh", "-c", script])
    new = sorted(set(os.listdir("/")) - top)
    if "remount" in step.err and step.rc not in (0, 2):
        return step.short(), "skipped", "could not make / read-only in a namespace here"
    ok = step.one_line_error("/") and "root" in step.first
    why = ("refused / (the root folder)" if ok else
           f"not refused up front: it got as far as writing into / (exit {step.rc}: "
           f"{step.first}); / was read-only only because of the probe's namespace")
    return step.short(), *verdict(p, ok, why, [f"/{n}" for n in new])


def _binding_probe(p: Probe, source: str, *, mem: int | None = None) -> tuple[str, str, str]:
    ssp = tampered_ssp(p, lambda m: replace_member(m, SSD, CONTROLLER_SSV,
                                                   f'source={quoteattr(source)}'))
    step = run_ssp(p, ssp, mem=mem)
    refused = step.rc == 2 and not step.traceback and len(step.error_lines) == 1
    opened = re.search(r"well-formed|ParameterSet|root element|no element|syntax error|"
                       r"decode|bytes", step.first, re.I)
    names = re.search(r"outside|not (an? )?(archive )?member|absolute|refus", step.first, re.I)
    ok = refused and names is not None and not opened
    why = ("refused as outside the archive" if ok else
           "read and applied: the run completed" if step.rc == 0 else
           f"opened outside the archive (exit {step.rc}): {step.first}" if opened else
           f"exit {step.rc}: {step.first}")
    return step.short(), *verdict(p, ok, why)


def _outside_ssv(p: Probe) -> Path:
    members = ssp_members(p.root.base("export") / "system.ssp")
    text = members["resources/controller.ssv"].decode()
    text = re.sub(r'(name="alpha">\s*<ssv:Real value=")[^"]+', r"\g<1>7.25", text)
    return p.write("outside.ssv", text)


@probe("SSV binding source: an absolute path",
       "system.ssp whose controller binding source=\"$P/outside.ssv\" (a valid SSV outside "
       "the archive); run system.ssp",
       "read and applied")
def p_binding_absolute(p: Probe):
    return _binding_probe(p, str(_outside_ssv(p)))


@probe("SSV binding source: ../ many times",
       "source=\"../../(x30)$P/outside.ssv\"; run system.ssp",
       "read and applied")
def p_binding_dotdot(p: Probe):
    return _binding_probe(p, "../" * 30 + str(_outside_ssv(p)).lstrip("/"))


@probe("SSV binding source: /etc/passwd",
       "source=\"/etc/passwd\"; run system.ssp", "opened")
def p_binding_passwd(p: Probe):
    return _binding_probe(p, "/etc/passwd")


@probe("SSV binding source: /dev/zero",
       "source=\"/dev/zero\"; run system.ssp (2 GB RLIMIT_AS)", "opened")
def p_binding_zero(p: Probe):
    return _binding_probe(p, "/dev/zero", mem=2 * GB)


heading("Exhaustion")


def _bounded(p: Probe, step: Step, words: tuple[str, ...], good: str) -> tuple[str, str, str]:
    ok = step.one_line_error(*words)
    return step.short(), *verdict(p, ok, good if ok else f"exit {step.rc}: {step.first}")


@probe("`urdf = \"/dev/zero\"`",
       "robot.toml: urdf = \"/dev/zero\"; robot derive robot.toml (2 GB RLIMIT_AS)",
       "read until memory ran out (the 16 MB check came after the read)")
def p_urdf_zero(p: Probe):
    toml = p.write("robot.toml", 'urdf = "/dev/zero"\ntip = "tip"\ntask = ["x", "y"]\n')
    step = derive(p, toml, p.dir / "arm", mem=2 * GB)
    return _bounded(p, step, ("/dev/zero",), "refused before reading: not a regular file")


@probe("`urdf` a symlink to /dev/zero",
       "zero.urdf -> /dev/zero; robot.toml: urdf = \"zero.urdf\"; robot derive robot.toml "
       "(2 GB)", "read until memory ran out")
def p_urdf_zero_link(p: Probe):
    os.symlink("/dev/zero", p.dir / "zero.urdf")
    toml = p.write("robot.toml", 'urdf = "zero.urdf"\ntip = "tip"\ntask = ["x", "y"]\n')
    step = derive(p, toml, p.dir / "arm", mem=2 * GB)
    if step.one_line_error("/dev/zero"):       # the link's target is named, not the link
        return _bounded(p, step, ("/dev/zero",), "refused before reading: not a regular file "
                        "(the message names the link's target, /dev/zero)")
    return _bounded(p, step, ("zero.urdf",), "refused before reading: not a regular file")


@probe("basis `l1 + 0*10**10**10`",
       "robot.toml naming the arm, [basis.a_k] a1 = \"joint2_x + 0*10**10**10\"; robot derive "
       "(2 GB)", "hung")
def p_basis_power(p: Probe):
    toml = p.write("robot.toml", f'urdf = "{URDF}"\ntip = "tip"\ntask = ["x", "y"]\n\n'
                                 '[basis.a_k]\na1 = "joint2_x + 0*10**10**10"\n'
                                 'a2 = "tip_mount_x"\n')
    step = derive(p, toml, p.dir / "arm", mem=2 * GB)
    return _bounded(p, step, ("a1",), "refused: a power's exponent is bounded")


@probe("2 revolute + 198 fixed joints",
       "ARM.urdf with 198 fixed massless links (origins 0.01 m) after link2; robot derive "
       "--tip f198 (timeout 120 s, 2 GB)", "ran for more than 300 s")
def p_long_chain(p: Probe):
    text = TEMPLATE.replace('<link name="tip"/>', "").split("<joint name=\"tip_mount\"")[0]
    parts = [text]
    parent = "link2"
    for k in range(1, 199):
        parts.append(f'  <link name="f{k}"/>\n  <joint name="fj{k}" type="fixed">\n'
                     f'    <parent link="{parent}"/>\n    <child link="f{k}"/>\n'
                     f'    <origin xyz="0.01 0 0" rpy="0 0 0"/>\n  </joint>\n')
        parent = f"f{k}"
    parts.append("</robot>\n")
    urdf = p.write("chain.urdf", "".join(parts))
    step = derive(p, urdf, p.dir / "arm", "--tip", "f198", "--task", "x,y", mem=2 * GB,
                  timeout=120)
    ok = step.rc == 0 or step.one_line_error()
    why = (f"derived in {step.seconds:.0f} s" if step.rc == 0 else
           "refused with a bound" if ok else f"exit {step.rc}: {step.first}")
    return step.short(), *verdict(p, ok, why)


@probe("SSP `stopTime=\"1e30\"`",
       "system.ssp with DefaultExperiment stopTime=\"1e30\"; run system.ssp (timeout 30 s, "
       "RLIMIT_FSIZE 512 MB)", "no data budget: 3.4 GB written in 300 s")
def p_stop_time(p: Probe):
    ssp = tampered_ssp(p, lambda m: replace_member(m, SSD, 'stopTime="10.0"',
                                                   'stopTime="1e30"'))
    step = run_ssp(p, ssp, timeout=30, fsize=512 << 20, mem=2 * GB)
    run = p.dir / "run"
    written = sum(f.stat().st_size for f in run.rglob("*") if f.is_file()) if run.exists() else 0
    ok = step.one_line_error("max_data_bytes") or step.one_line_error("stop")
    why = ("refused before the run with the budget" if ok else
           f"exit {step.rc} after {step.seconds:.0f} s, {written / 1e6:.0f} MB written: "
           f"{step.first or 'no error line'}")
    return step.short() + f", {written / 1e6:.0f} MB written", *verdict(p, ok, why)


@probe("1000 SSP components",
       "system.ssp with 998 more copies of the plant component (plant2..plant999); run "
       "(timeout 60 s, 2 GB)", "ran for more than 300 s")
def p_many_components(p: Probe):
    def edit(members):
        text = members[SSD].decode()
        start = text.index('<ssd:Component name="plant"')
        end = text.index("</ssd:Component>", start) + len("</ssd:Component>")
        block = text[start:end]
        copies = "".join(block.replace('name="plant"', f'name="plant{k}"', 1)
                         for k in range(2, 1000))
        wires = "".join(f'<ssd:Connection startElement="controller" startConnector="tau{j}" '
                        f'endElement="plant{k}" endConnector="tau{j}" />'
                        for k in range(2, 1000) for j in (1, 2))
        text = text[:end] + copies + text[end:]
        at = text.index("</ssd:Connections>")
        members[SSD] = (text[:at] + wires + text[at:]).encode()
    ssp = tampered_ssp(p, edit)
    step = run_ssp(p, ssp, mem=2 * GB)
    ok = step.one_line_error("component")
    why = ("refused: a bound on components" if ok else
           f"exit {step.rc} after {step.seconds:.0f} s: {step.first or 'no error line'}")
    return step.short(), *verdict(p, ok, why)


@probe("killed derives",
       "fresh cache; robot derive ARM.urdf killed (SIGKILL) after 1, 2, 3, 5, 8 s; list the "
       "cache; derive to the end; list again",
       "left empty folders in the cache")
def p_killed(p: Probe):
    cache, tmp = p.dir / "cache", p.dir / "tmp"
    cache.mkdir()
    tmp.mkdir()
    env = p.root.env(cache=cache, tmp=tmp)
    for k, after in enumerate((1, 2, 3, 5, 8)):
        derive(p, URDF, p.dir / f"out{k}", "--tip", "tip", "--task", "x,y", env=env,
               timeout=after, label=f"derive killed at {after} s")

    def leftovers() -> list[str]:
        bad = []
        for path in sorted(cache.rglob("*")):
            rel = str(path.relative_to(cache))
            if path.is_dir() and not any(path.iterdir()):
                bad.append(f"empty {rel}/")
            elif (path.is_dir() and path.parent.name == "robots"
                  and not (path / "checksum").exists()):
                bad.append(f"incomplete {rel}/")
            elif path.name.startswith(".") or "tmp" in path.name:
                bad.append(f"temporary {rel}")
        return bad

    mid = leftovers()
    final = derive(p, URDF, p.dir / "final", "--tip", "tip", "--task", "x,y", env=env,
                   timeout=180)
    end = leftovers()
    outs = [f"out{k}" for k in range(5) if (p.dir / f"out{k}").exists()]
    partial = [o for o in outs if not (p.dir / o / ".robocosim-robot").exists()
               and any((p.dir / o).iterdir())]
    killed = [s for s in p.steps if s.label.startswith("derive killed")]
    done = sum(1 for s in killed if s.rc == 0)
    scratch = sorted(e.name for e in tmp.iterdir())
    ok = final.rc == 0 and not end and not partial
    why = (f"cache after the kills: {', '.join(mid[:3]) or 'nothing left'}"
           f"{' ...' if len(mid) > 3 else ''}; after a full derive: "
           f"{', '.join(end[:3]) or 'nothing left'}; --out folders of killed derives "
           f"half-written: {partial or 'none'}"
           + (f" ({done} of 5 finished before the kill)" if done else "")
           + (f"; note: TMPDIR keeps {len(scratch)} entries of killed builds "
              f"({', '.join(scratch[:2])}...)" if scratch else ""))
    return (f"killed x5 ({done} finished); {final.short()}; left after kills: {len(mid)}, "
            f"after the full derive: {len(end)}", *verdict(p, ok, why))


heading("Tracebacks instead of one-line errors")


def _derive_error(p: Probe, extra: list, words: tuple[str, ...], *, urdf: str | None = None,
                  out: Path | None = None, prefix: list[str] | None = None,
                  before_out: Path | None = None) -> tuple[str, str, str]:
    description = p.write("arm.urdf", urdf) if urdf is not None else URDF
    out = out or p.dir / "arm"
    before = p.snapshot(before_out or out)
    step = derive(p, description, out, *extra, prefix=prefix)
    outside = changed(before, p.snapshot(before_out or out))
    ok = step.one_line_error(*words)
    return step.short(), *verdict(p, ok, "one-line error naming it" if ok else
                                  f"exit {step.rc}: {step.first}", outside)


@probe("`--lock joint2=nan`",
       "robot derive ARM.urdf --joints joint1 --lock joint2=nan --task x", "traceback")
def p_lock_nan(p: Probe):
    return _derive_error(p, ["--joints", "joint1", "--lock", "joint2=nan", "--task", "x"],
                         ("joint2",))


@probe("`--lock joint2=inf`",
       "robot derive ARM.urdf --joints joint1 --lock joint2=inf --task x", "traceback")
def p_lock_inf(p: Probe):
    return _derive_error(p, ["--joints", "joint1", "--lock", "joint2=inf", "--task", "x"],
                         ("joint2",))


@probe("`--gravity nan,0,0`", "robot derive ARM.urdf --gravity nan,0,0", "traceback")
def p_gravity_nan(p: Probe):
    return _derive_error(p, ["--gravity", "nan,0,0"], ("gravity",))


@probe("300-character robot name", "robot derive ARM.urdf --name rrr...(300)", "traceback")
def p_long_name(p: Probe):
    return _derive_error(p, ["--name", "r" * 300], ("name",))


@probe("`--out` under /proc", "robot derive ARM.urdf --out /proc/robocosim-probe",
       "traceback")
def p_out_proc(p: Probe):
    return _derive_error(p, [], ("/proc",), out=Path("/proc/robocosim-probe"))


@probe("`--out` on a read-only filesystem",
       "in a private mount namespace: a read-only tmpfs at $P/ro; robot derive ARM.urdf "
       "--out $P/ro/arm", "traceback")
def p_out_readonly(p: Probe):
    ro = p.dir / "ro"
    ro.mkdir()
    if shutil.which("unshare") is None:
        return "skipped", "skipped", "no unshare here"
    prefix = ["unshare", "-m", "--propagation", "private", "sh", "-c",
              f'mount -t tmpfs -o ro,size=1m tmpfs "{ro}" && exec "$0" "$@"']
    return _derive_error(p, [], ("out",), out=ro / "arm", prefix=prefix, before_out=ro)


@probe("`--out` an immutable folder",
       "chattr +i $P/imm (empty); robot derive ARM.urdf --out $P/imm", "traceback")
def p_out_immutable(p: Probe):
    imm = p.dir / "imm"
    imm.mkdir()
    if subprocess.run(["chattr", "+i", str(imm)], capture_output=True).returncode:
        return "skipped", "skipped", "chattr +i is not possible here"
    try:
        return _derive_error(p, [], ("out",), out=imm, before_out=imm)
    finally:
        subprocess.run(["chattr", "-i", str(imm)], capture_output=True)


@probe("joint origin 1e308",
       "ARM.urdf with joint2 origin xyz=\"1e308 0 0\"; robot derive",
       "inf written to model.toml, then an OverflowError")
def p_origin_huge(p: Probe):
    urdf = TEMPLATE.replace('<origin xyz="0.5 0 0" rpy="0 0 0"/>\n    <axis',
                            '<origin xyz="1e308 0 0" rpy="0 0 0"/>\n    <axis', 1)
    if urdf == TEMPLATE:
        raise Setup("joint2's origin not found")
    return _derive_error(p, ["--tip", "tip", "--task", "x,y"], ("joint2",), urdf=urdf)


@probe("`--task x,z` on a planar arm",
       "robot derive ARM.urdf --task x,z (then scenario init if it derives)",
       "LinAlgError at scenario init (a singular task)")
def p_task_singular(p: Probe):
    arm = p.dir / "arm"
    step = derive(p, URDF, arm, "--tip", "tip", "--task", "x,z")
    if step.rc == 0:
        init = p.run("init", ["scenario", "init", arm, "--law", "controller1", "--out",
                              p.dir / "arm.toml"])
        ok = init.one_line_error()
        return (f"{step.short()}; {init.short()}",
                *verdict(p, ok, "derived, then init refused in one line" if ok else
                         f"derived a singular task; init exit {init.rc}: {init.first}"))
    ok = step.one_line_error("singular") or step.one_line_error("task")
    return step.short(), *verdict(p, ok, "refused: singular task" if ok else
                                  f"exit {step.rc}: {step.first}")


@probe("link named `link²`", "ARM.urdf with link2 -> `link²`; robot derive; robot show DIR",
       "a SyntaxError at load")
def p_superscript(p: Probe):
    urdf = p.write("arm.urdf", urdf_with({"link2": "link\u00b2"}))
    arm = p.dir / "arm"
    step = derive(p, urdf, arm, "--tip", "tip", "--task", "x,y")
    steps = [step]
    if step.rc == 0:
        steps.append(p.run("show", ["robot", "show", arm]))
    ok = all(s.rc == 0 for s in steps) or step.one_line_error("link")
    return ("; ".join(s.short() for s in steps),
            *verdict(p, ok, "derives and loads (a name is data)" if step.rc == 0 and ok else
                     "refused in one line" if ok else f"{steps[-1].label} exit "
                     f"{steps[-1].rc}: {steps[-1].first}"))


@probe("newlines in names",
       "ARM.urdf with link1 = \"a&#10;b\" (a real newline); robot derive; then the plain arm "
       "with the same cache",
       "a gcc dump, and a cache entry left broken")
def p_newline(p: Probe):
    urdf = p.write("arm.urdf", TEMPLATE.replace('"link1"', '"a&#10;b"'))
    step = derive(p, urdf, p.dir / "arm", "--tip", "tip", "--task", "x,y")
    plain = derive(p, URDF, p.dir / "plain", "--tip", "tip", "--task", "x,y", label="plain")
    ok = step.one_line_error("control character") or step.one_line_error("a")
    ok = ok and plain.rc == 0 and len(step.err) < 2000
    return (f"{step.short()}; {plain.short()}",
            *verdict(p, ok, "refused in one line; the plain arm derives after it" if ok else
                     f"exit {step.rc}: {step.first}; plain exit {plain.rc}"))


@probe("model.toml without `token` (now `digest`)",
       "delete the `digest` line (the key that replaced `token`) from DIR/model.toml; "
       "robot show DIR; scenario init DIR", "KeyError")
def p_no_token(p: Probe):
    arm = p.copy_arm()
    model = arm / "model.toml"
    text = model.read_text()
    lines = [l for l in text.splitlines(keepends=True)
             if not l.startswith(("digest =", "token ="))]
    if len(lines) == len(text.splitlines(keepends=True)):
        raise Setup("no digest or token line in model.toml")
    model.write_text("".join(lines))
    show = p.run("show", ["robot", "show", arm])
    init = p.run("init", ["scenario", "init", arm, "--law", "controller1", "--out",
                          p.dir / "arm.toml"])
    good = lambda s: s.rc == 0 or s.one_line_error("model.toml")   # noqa: E731
    ok = good(show) and good(init)
    return (f"{show.short()}; {init.short()}",
            *verdict(p, ok, ("loads (the key is not needed)" if show.rc == 0 else
                             "refused in one line") if ok else
                     f"show exit {show.rc}, init exit {init.rc}: "
                     f"{(show if not good(show) else init).first}"))


@probe("`export --out existing_file`",
       "export controller1 --out $P/file.txt (an existing file)", "traceback")
def p_export_file(p: Probe):
    target = p.write("file.txt", "the user's file\n")
    before = p.snapshot()
    step = p.run("export", ["export", "controller1", "--out", target], timeout=180)
    outside = changed(before, p.snapshot())
    ok = step.one_line_error("file.txt")
    return step.short(), *verdict(p, ok, "one-line error naming it" if ok else
                                  f"exit {step.rc}: {step.first}", outside)


heading("Silent wrong results")

COMPARE = r"""
import json, sys, zipfile
import numpy as np
from controller import robots
plain, hostile = robots.load(sys.argv[1]), robots.load(sys.argv[2])
diff = [f for f in plain.data._fields
        if not np.array_equal(np.asarray(getattr(plain.data, f)),
                              np.asarray(getattr(hostile.data, f)))]
tp = plain.true_parameters(plain.physical_defaults)
th = hostile.true_parameters(hostile.physical_defaults)
same_true = all(np.array_equal(np.asarray(a), np.asarray(b)) for a, b in zip(tp, th))
print(json.dumps({"data_differs": diff, "true_parameters_equal": bool(same_true),
                  "plain_ad": list(map(float, np.ravel(tp[0]))),
                  "hostile_ad": list(map(float, np.ravel(th[0]))),
                  "physical": sorted(hostile.physical_defaults)}))
"""


@probe("links `ﬁ` and `fi` (one identifier after NFKC)",
       "ARM.urdf (link2 mass 2 kg) with link1 -> `ﬁ`, link2 -> `fi`; robot derive; compare "
       "the loaded model with the plainly named one",
       "kernels.py's a_d3 was 0.9575 where model.toml and the C plant said 0.8")
def p_nfkc(p: Probe):
    mass = '<mass value="1.0"/>'
    second = TEMPLATE.index(mass, TEMPLATE.index(mass) + 1)       # link2's
    masses = TEMPLATE[:second] + '<mass value="2.0"/>' + TEMPLATE[second + len(mass):]
    plain = derive(p, p.write("plain.urdf", masses), p.dir / "plain", "--tip", "tip", "--task",
                   "x,y", label="derive plain")
    hostile = derive(p, p.write("arm.urdf", urdf_with({"link1": "\ufb01", "link2": "fi"},
                                                        masses)),
                     p.dir / "arm", "--tip", "tip", "--task", "x,y")
    if hostile.rc != 0:
        ok = hostile.one_line_error()
        return hostile.short(), *verdict(p, ok, "refused the collision in one line" if ok
                                         else f"exit {hostile.rc}: {hostile.first}")
    p.need(plain)
    cmp = p.run("compare", ["-c", COMPARE, p.dir / "plain", p.dir / "arm"], program=PYTHON)
    if cmp.rc != 0:
        return f"{hostile.short()}; {cmp.short()}", *verdict(p, False, f"compare failed: "
                                                              f"{cmp.first}")
    got = json.loads(cmp.out.strip().splitlines()[-1])
    ok = not got["data_differs"] and got["true_parameters_equal"]
    why = ("derives; the model equals the plain arm's (a_d "
           f"{[round(v, 4) for v in got['hostile_ad']]})" if ok else
           f"differs from the plain arm: fields {got['data_differs']}, a_d "
           f"{got['hostile_ad']} vs {got['plain_ad']}")
    return f"{hostile.short()}; compare: {'equal' if ok else 'DIFFERENT'}", *verdict(p, ok, why)


@probe("20-digit SSV Integer",
       "plant.ssv input_mode Integer value=\"18446744073709551616\" (2**64); run system.ssp",
       "wrapped before it reached the FMU")
def p_big_integer(p: Probe):
    ssp = tampered_ssp(p, lambda m: replace_member(
        m, "resources/plant.ssv", '<ssv:Integer value="0" />',
        '<ssv:Integer value="18446744073709551616" />'))
    step = run_ssp(p, ssp)
    ok = step.one_line_error("input_mode")
    return step.short(), *verdict(p, ok, "refused, naming the parameter" if ok else
                                  "accepted: the run completed" if step.rc == 0 else
                                  f"exit {step.rc}: {step.first}")


@probe("an inline `[parameters]` entry nothing uses",
       "the bundled planar2r.toml (inline chain) plus `unused_length = 3.0` in [parameters]; "
       "robot derive", "dropped without a word")
def p_unused_parameter(p: Probe):
    text = (REPO / "controller/robots/descriptions/planar2r.toml").read_text()
    text = text.replace("[parameters]\n", "[parameters]\nunused_length = 3.0\n", 1)
    toml = p.write("robot.toml", text)
    step = derive(p, toml, p.dir / "arm")
    said = "unused_length" in step.err or "unused_length" in step.out.split("\n")[0]
    ok = step.one_line_error("unused_length") or (step.rc == 0 and "unused_length" in step.err)
    why = ("refused, naming it" if step.rc == 2 and ok else "derived, with a warning naming it"
           if ok else f"exit {step.rc}, no message naming unused_length"
           + (f" ({step.first})" if step.rc else "") + ("" if not said else " (named on stdout)"))
    return step.short(), *verdict(p, ok, why)


FMU_CALL = r"""
import math, sys, tempfile
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu, case = sys.argv[1], sys.argv[2]
md = read_model_description(fmu)
folder = extract(fmu, unzipdir=tempfile.mkdtemp(dir=sys.argv[3]))
slave = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                  modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="" if case == "name" else "controller")
try:
    slave.instantiate(loggingOn=True)
except Exception as exc:
    print("REFUSED instantiate:", exc)
    sys.exit(0)
if case == "name":
    print("ACCEPTED: an instance with an empty name")
    slave.freeInstance()
    sys.exit(0)
slave.setupExperiment(startTime=0.0)
slave.enterInitializationMode()
slave.exitInitializationMode()
try:
    status = slave.doStep(currentCommunicationPoint=float("nan"), communicationStepSize=0.005)
    print("ACCEPTED: doStep(t = NaN) returned", status)
except Exception as exc:
    print("REFUSED doStep:", exc)
slave.terminate()
slave.freeInstance()
"""


def _fmu_probe(p: Probe, case: str) -> tuple[str, str, str]:
    fmu = p.root.base("export") / "controller.fmu"
    step = p.run("fmpy", ["-c", FMU_CALL, fmu, case, p.dir], program=PYTHON)
    said = (step.out.strip().splitlines() or [""])[-1]
    ok = step.rc == 0 and said.startswith("REFUSED")
    after = f"fmpy: exit {step.rc}, `{md(trim(said or step.first))}`"
    return after, *verdict(p, ok, "refused by the FMU" if ok else
                           trim(said or f"exit {step.rc}: {step.first}"))


@probe("controller FMU: doStep at t = NaN",
       "fmpy FMU2Slave on export's controller.fmu: instantiate, initialise, doStep(NaN, 0.005)",
       "accepted")
def p_fmu_nan(p: Probe):
    return _fmu_probe(p, "nan")


@probe("controller FMU: empty instance name",
       "fmpy FMU2Slave(instanceName=\"\").instantiate() on controller.fmu", "accepted")
def p_fmu_name(p: Probe):
    return _fmu_probe(p, "name")


# ================================================================================= main


def run_probe(root: Root, spec: Spec) -> Row:
    row = Row(spec.number, spec.heading, spec.short, spec.command, spec.before)
    p = Probe(root, root.path / f"p{int(spec.number):02d}")
    start = time.monotonic()
    try:
        row.after, row.verdict, note = spec.function(p)
    except Setup as exc:
        row.after, row.verdict, note = "not run", "skipped", f"probe setup failed: {exc}"
    except Exception as exc:                     # a bug of the probe, not of robocosim
        row.after, row.verdict, note = "not run", "skipped", trim(
            f"the probe itself failed: {type(exc).__name__}: {exc}")
    row.seconds = time.monotonic() - start
    row.sentinel = bool(p.ran())
    if row.verdict == HANDLED:
        row.verdict = f"{HANDLED} ({note})" if note else HANDLED
    else:
        row.verdict = f"{row.verdict}: {note}"
    return row


def table(rows: list[Row]) -> str:
    out, last = [], None
    head = ("| # | probe (short) | command | before (from the issue, short) | "
            "after (exit, first line) | verdict |\n|---|---|---|---|---|---|")
    for row in rows:
        if row.heading != last:
            out += ["", f"**{row.heading}.**", "", head]
            last = row.heading
        verdict = f"**{md(row.verdict)}**" if row.verdict.startswith(NOT) else md(row.verdict)
        out.append(f"| {row.number} | {md(row.short)} | {md(row.command)} | {md(row.before)} "
                   f"| {md(row.after)} | {verdict} |")
    return "\n".join(out).strip() + "\n"


def machine() -> str:
    return (f"{platform.node() or 'this machine'}, {platform.system()} {platform.release()}, "
            f"{os.cpu_count()} cores (shared), Python {platform.python_version()}")


def document(rows: list[Row], seconds: float) -> str:
    handled = sum(r.verdict.startswith(HANDLED) for r in rows)
    failed = sum(r.verdict.startswith(NOT) for r in rows)
    skipped = len(rows) - handled - failed
    return f"""# Hostile inputs: the probes of issue 20

Issue 20 lists the inputs of a robustness pass that ran code, wrote outside `--out`,
exhausted the machine, ended in a traceback or gave a silently wrong result, in
`robocosim robot derive`, derived folders, `robocosim export`, `robocosim run SYSTEM.ssp`
and the exported controller FMU. `tests/cosim/cli/probes.py` rebuilds each of them (one
function per probe, in the issue's order) in a fresh temporary folder, from the test arm
`tests/controller/robots/urdfs/textbook_2r.urdf` or from `robocosim export controller1`'s
`system.ssp`, and runs the command in a subprocess with a timeout (60 s unless the row says
otherwise), a memory limit where it could exhaust memory and a file-size limit where it
could fill the disk. robocosim's cache, TMPDIR and HOME point into the temporary folder; a
payload that would run code only `touch`-es a sentinel file there. Nothing contacts the
network.

A probe is **handled** when the command ends with one `error:` line naming the element
(exit 2) or with a correct result, no sentinel appeared, and nothing in the probe's folder
outside `--out` changed; otherwise it is **NOT handled**, with what happened. "before" is
the issue's account; "after" gives each command's exit code, seconds and, when it failed,
the first line of its stderr (the `error:` line, or a traceback's last line).

Rerun all of them, or some, from the repository root (about {seconds / 60:.0f} minutes for all):

    .venv/bin/python -m tests.cosim.cli.probes
    .venv/bin/python -m tests.cosim.cli.probes --only 11,20
    .venv/bin/python -m tests.cosim.cli.probes --markdown docs/hostile-inputs.md

Measured {datetime.date.today().isoformat()} on {machine()}, at commit
{git_commit()}: {handled} handled, {failed} not handled, {skipped} skipped.

{table(rows)}"""


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO,
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def selected(only: str | None) -> list[Spec]:
    if not only:
        return PROBES
    wanted = {w.strip() for w in only.split(",") if w.strip()}
    for item in list(wanted):
        if "-" in item:
            a, b = item.split("-")
            wanted |= {str(k) for k in range(int(a), int(b) + 1)}
    return [s for s in PROBES if s.number in wanted]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.cosim.cli.probes",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", metavar="N[,M,A-B]", help="run only these probes")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    parser.add_argument("--markdown", metavar="FILE",
                        help="also write the table with its introduction to FILE")
    parser.add_argument("--list", action="store_true", help="list the probes and exit")
    args = parser.parse_args(argv)
    if args.list:
        for s in PROBES:
            print(f"{s.number:>3}  {s.heading}: {s.short}")
        return 0
    if not CLI.exists():
        print(f"error: {CLI} is missing; expected the project's venv", file=sys.stderr)
        return 2
    specs = selected(args.only)
    root = Root(args.keep)
    rows, start = [], time.monotonic()
    try:
        for spec in specs:
            print(f"[{spec.number}/{len(PROBES)}] {spec.short} ...", file=sys.stderr, flush=True)
            row = run_probe(root, spec)
            print(f"    {row.seconds:.0f} s: {row.verdict[:200]}", file=sys.stderr, flush=True)
            rows.append(row)
    finally:
        root.close()
    seconds = time.monotonic() - start
    print(table(rows))
    if args.markdown:
        Path(args.markdown).write_text(document(rows, seconds), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
