"""python -m benchmarks [--quick]: print every per-step and process figure in one run.

Targets (issue 9): the full closed-loop Controller I step at most 3x raw fmpy stepping;
Controller I's law step at most 5 us; a 1-hour simulated run (720,000 steps) under 150 MB
peak RSS; `robocosim run controller1` under 3 s wall. Nothing here asserts: the machine is
shared; read the ratios, measured side by side.
"""

from __future__ import annotations

import argparse
import json

from benchmarks import per_step, process


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions, shorter runs")
    parser.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = parser.parse_args(argv)
    number, repeat = (2000, 5) if args.quick else (20000, 15)
    hour = 600.0 if args.quick else 3600.0

    from fmus.bundled import ensure_bundled

    fmu = ensure_bundled("2.0")
    fig: dict = {}
    fig["raw_fmpy_us"] = per_step.raw_fmpy(fmu, number, repeat)
    fig["plant_wrapper_us"] = per_step.plant_wrapper(fmu, number, repeat)
    fig["laws"] = per_step.law_steps(number, repeat)
    fig["closed_loop_us"] = per_step.closed_loop(2000 if args.quick else 20000, 3)
    fig["raw_fmpy_us_after"] = per_step.raw_fmpy(fmu, number, repeat)
    raw = 0.5 * (fig["raw_fmpy_us"] + fig["raw_fmpy_us_after"])
    fig["ratio_closed_loop_to_raw"] = fig["closed_loop_us"] / raw
    fig["realtime_factor"] = per_step.realtime_factor(fig["closed_loop_us"])
    fig["short_run"] = process.long_run(60.0)
    fig["hour_run"] = process.long_run(hour)
    fig["short_run_no_report"] = process.long_run(60.0, report=False)
    fig["hour_run_no_report"] = process.long_run(hour, report=False)
    fig["cli_run_controller1"] = process.cli_wall(3 if args.quick else 5)
    report(fig, hour)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(fig, fh, indent=2)
    return 0


def report(fig: dict, hour: float) -> None:
    raw = 0.5 * (fig["raw_fmpy_us"] + fig["raw_fmpy_us_after"])
    print("per 5 ms step (median, microseconds)")
    print(f"  raw fmpy stepping (set 2, doStep, get 8)   {fig['raw_fmpy_us']:8.2f}"
          f"   (again at the end: {fig['raw_fmpy_us_after']:.2f})")
    print(f"  cosim plant wrapper (write, step, read)     {fig['plant_wrapper_us']:8.2f}"
          f"   {fig['plant_wrapper_us'] / raw:5.2f}x raw")
    for name, t in fig["laws"].items():
        print(f"  law step {name:24s}          {t['c_binding_us']:8.2f}   "
              f"(C through its Python binding; the numba reference: {t['numba_us']:.2f})")
    print(f"  closed loop, Controller I, recorded         {fig['closed_loop_us']:8.2f}"
          f"   {fig['ratio_closed_loop_to_raw']:5.2f}x raw (target <= 3x)")
    print(f"  real-time factor                            {fig['realtime_factor']:8.0f}x")
    print("whole runs of Controller I (fresh process each; peak RSS = VmHWM)")
    for suffix, what in (("", "with its HTML report"), ("_no_report", "master only")):
        s, h = fig[f"short_run{suffix}"], fig[f"hour_run{suffix}"]
        print(f"  {what}:")
        print(f"    {s['steps']:7d} steps: peak RSS {s['peak_rss_mb']:6.1f} MB, "
              f"wall {s['wall_s']:.2f} s")
        print(f"    {h['steps']:7d} steps ({hour / 3600:.2g} h simulated): peak RSS "
              f"{h['peak_rss_mb']:6.1f} MB (target < 150 MB), wall {h['wall_s']:.2f} s")
    c = fig["cli_run_controller1"]
    print(f"  robocosim run controller1, process start to exit: median {c['median_s']:.2f} s, "
          f"max {c['max_s']:.2f} s, first {c['first_s']:.2f} s (target < 3 s)")


if __name__ == "__main__":
    raise SystemExit(main())
