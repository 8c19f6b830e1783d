"""``robocosim analyze SCENARIO|RUN_DIR``: the linear certainty-equivalence picture of a run."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "analyze", help="hold the linear certainty-equivalence model against a run",
        description="Predict poles (s and z), decay rate and error floor of the law's linear "
                    "model with exact parameters, sampled as the master runs it; run the "
                    "exact-parameter, adaptation-off companion into RUN/companion/; compare; "
                    "write RUN/analysis.json and rewrite RUN/report.html with it. A "
                    "scenario argument is run first.")
    p.add_argument("target", metavar="SCENARIO|RUN_DIR",
                   help="a run folder, or a bundled scenario name / .toml file to run first")
    p.add_argument("--out", metavar="DIR",
                   help="run folder for a scenario argument (default runs/NAME)")
    p.add_argument("--set", dest="sets", metavar="KEY=VALUE", action="append", default=[],
                   help="override a scenario key (scenario argument only; repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-report", action="store_true",
                   help="do not rewrite RUN/report.html with the analysis")
    p.set_defaults(func=run)
    return p


def _complex(re_im) -> str:
    re, im = re_im
    return f"{re:.6g}" + (f" {'+' if im >= 0 else '-'} {abs(im):.4g}j" if abs(im) > 1e-12 else "")


def _rate(value) -> str:
    return "-" if value is None else f"{value:.4g}"


def _mm(value) -> str:
    return "-" if value is None else f"{1e3 * value:.4g}"


def lines(a: dict, folder: Path) -> list[str]:
    """What ``robocosim analyze`` prints for the analysis ``a`` of ``folder``."""
    poles = a["poles"]
    out = [f"analysis of {a['scenario']} ({a['law']}), h = {a['step_s']:g} s; linear model "
           f"frozen at q0 = {[round(v, 4) for v in a['model_configuration_rad']]} rad",
           f"  {'s-plane [1/s]':<24}{'sampled loop z':<24}exp(s h)"]
    for s, z, e in zip(poles["continuous"], poles["discrete"], poles["discretised_continuous"]):
        out.append(f"  {_complex(s):<24}{_complex(z):<24}{_complex(e)}")
    window = a["rate_fit_window_s"]
    fit = f" (fit {window[0]:.3g}-{window[1]:.3g} s)" if window else ""
    out.append(f"decay rate of |dx| [1/s]: continuous model {_rate(a['predicted_rate_per_s'])}, "
               f"sampled model {_rate(a['sampled_rate_per_s'])}, companion "
               f"{_rate(a['measured_rate_per_s'])}{fit}")
    lo, hi = a["error_window_s"]
    out.append(f"error floor [mm] (RMS over {lo:g}-{hi:g} s): sampled model "
               f"{_mm(a['predicted_floor_m'])} (continuous {_mm(a['continuous_floor_m'])}), "
               f"companion {_mm(a['measured_floor_m'])}; peak {_mm(a['predicted_floor_max_m'])}"
               f" predicted, {_mm(a['measured_floor_max_m'])} measured")
    bound = a.get("rate_bound")
    if bound:
        out.append(f"V1 bound along the run [1/s]: s {_rate(bound['s_rate_per_s'])}, "
                   f"kinematic loop {_rate(bound['outer_rate_per_s'])}")
    out.append(f"the run: {a['run_metrics']['status']}, RMS error "
               f"{_mm(a['run_metrics'].get('rms_err_m'))} mm over the error window")
    if a["linear_picture_fails"]:
        out.append("where the linear picture fails:")
        out.extend(f"  - {s}" for s in a["linear_picture_fails"])
    out.append(f"companion run: {folder / a['companion']['folder']}")
    out.append(f"analysis: {folder / 'analysis.json'}")
    return out


def _is_run_folder(target: str) -> bool:
    from robocosim.runfolder import MARKER

    return (Path(target) / MARKER).is_file()


def run(args) -> int:
    from cosim import analysis, api
    from cosim.scenario import parse_assignments
    from robocosim.errors import ScenarioError

    if _is_run_folder(args.target):
        if args.sets or args.out:
            raise ScenarioError(f"{args.target} is a run folder: --set and --out apply to a "
                                f"scenario argument only")
        folder = Path(args.target)
    else:
        scenario = api.load_scenario(args.target, parse_assignments(args.sets))
        folder = api.run(scenario, args.out, progress=not args.quiet, report=False).folder
    result = analysis.analyze(folder, progress=not args.quiet)
    print("\n".join(lines(result, folder)))
    if not args.no_report:
        from reports import write_run_report

        print(f"report: {write_run_report(folder)}")
    return 0
