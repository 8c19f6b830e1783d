"""python -m benchmarks.hostile: time and peak memory of refusing each hostile FMU of the
test corpus (tests/cosim/fmu/hostile.py), each in a fresh process, side by side with
reading the bundled FMU's description the same way. Nothing is asserted: the machine is
shared; compare each row with the baseline row measured in the same run.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

_CHILD = """
import json, sys, time
from cosim import fmu
from robocosim.errors import FmuOpenError
t0 = time.perf_counter()
try:
    fmu.read_info(sys.argv[1])
    outcome = "read"
except FmuOpenError as exc:
    outcome = str(exc)
wall = time.perf_counter() - t0
with open("/proc/self/status") as fh:   # this process's own high-water mark
    hwm = next(int(line.split()[1]) for line in fh if line.startswith("VmHWM:"))
print(json.dumps({"seconds": wall, "peak_rss_mb": hwm / 1024, "outcome": outcome}))
"""


def measure(path: Path) -> dict:
    """read_info(path) in a fresh process: its wall time (s, imports excluded), its peak
    resident memory (MB, imports included) and its outcome."""
    out = subprocess.run([sys.executable, "-c", _CHILD, str(path)], check=True,
                         capture_output=True, text=True, timeout=600)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    from fmus.bundled import ensure_bundled
    from tests.cosim.fmu import hostile

    good = ensure_bundled("2.0")
    with tempfile.TemporaryDirectory() as tmp:
        rows = {"baseline (bundled FMU, read)": measure(good)}
        rows.update({name: measure(path) for name, path in
                     hostile.corpus(good, Path(tmp)).items()})
        xml = hostile.many_variables(hostile.model_description(good), 99_000)
        largest = hostile.write_zip(Path(tmp) / "largest.fmu", hostile.members_of(
            good, {"modelDescription.xml": xml}))
        rows["99,000 variables (accepted)"] = measure(largest)
    base = rows["baseline (bundled FMU, read)"]
    print(f"{'input':<30} {'time [s]':>9} {'x base':>7} {'peak [MB]':>10} {'x base':>7}  outcome")
    for name, r in rows.items():
        print(f"{name:<30} {r['seconds']:9.3f} {r['seconds'] / base['seconds']:7.1f} "
              f"{r['peak_rss_mb']:10.1f} {r['peak_rss_mb'] / base['peak_rss_mb']:7.2f}  "
              f"{r['outcome'][:110]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
