"""``samplab coverage``: how often 95 % error bars from R replicates hold the truth."""

from __future__ import annotations

import argparse

from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, add_format, add_n, add_progress, add_samplers,
                       add_scene, add_seed, add_spp, add_trials, check_suffix, chosen_scene,
                       ints, names)
from .._io import dumps

# the study's defaults, spelled here so that --help imports no numpy (tested equal)
PER_INTERVAL = "2,3,4,6,8,12,16,24,32,48,64"     # analysis.studies.coverage.DEFAULT_PER_INTERVAL
SAMPLERS = "uniform,jittered,sobol,sobol-owen,lattice"   # ... DEFAULT_SAMPLERS
INTERVALS = 400                                          # ... DEFAULT_INTERVALS


def add_commands(commands):
    cov = commands.add_parser(
        "coverage", help="coverage of Student-t and bootstrap-t error bars against R",
        description="For each sampler, independent replicates of an integral (--integrand, "
        "-n points) and of every pixel of a scene (--scene, --spp): disjoint groups of R "
        "replicates give 95 % intervals, and the fraction holding the exact value is "
        "charted against R. Dashed: an unscrambled Sobol set and Owen-scrambled Sobol "
        "replicates sharing one dimension's scramble (both should fail).")
    cov.add_argument("--integrand", default="sum-ueu",
                     help="an integrand with an exact integral (`samplab integrands`) "
                     "(default: %(default)s)")
    add_scene(cov)
    cov.add_argument("--only", choices=("integrand", "scene"), default=None,
                     help="one of the two studies (default: both)")
    add_samplers(cov, SAMPLERS)
    add_n(cov, "256")
    add_spp(cov, "16")
    cov.add_argument("--per-interval", default=PER_INTERVAL, metavar="R,R,...",
                     help="replicates per interval, the x axis (default: %(default)s)")
    cov.add_argument("--intervals", type=int, default=INTERVALS,
                     help="intervals per R on the integrand (default: %(default)s)")
    add_trials(cov, None)
    cov.add_argument("--controls", action=argparse.BooleanOptionalAction, default=True,
                     help="the two failing controls on the integrand (default: on)")
    add_seed(cov)
    add_progress(cov)
    cov.add_argument("-o", "--output", required=True, help=FIGURE_HELP)
    cov.add_argument("--data", default=None, help="also write the curves (.json)")
    add_format(cov, ("markdown", "json"))
    cov.set_defaults(run=run_coverage)


def run_coverage(args):
    from .._io import atomic_open
    from ..figures.plots import coverage_figure
    from ..studies.coverage import CONTROLS, coverage_study

    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".json",), "--data")
    per_interval = ints(args.per_interval, "--per-interval")
    integrand = None if args.only == "scene" else args.integrand
    if args.only == "integrand" and args.resolution is not None:
        raise ValueError("--resolution is for the scene; --only integrand renders nothing")
    scene = None if args.only == "integrand" else chosen_scene(args)
    result = coverage_study(integrand, scene, names(args.samplers, "--samplers") or [],
                            n=args.n, spp=args.spp, per_interval=per_interval,
                            intervals=args.intervals, trials=args.trials,
                            controls=CONTROLS if args.controls else (), rng=args.seed,
                            workers=args.workers, progress=args.progress)
    coverage_figure(result, args.output)
    if args.data:
        with atomic_open(args.data, option="--data") as handle:
            handle.write(dumps(result, indent=1))
    print(dumps(result) if args.format == "json" else to_markdown(result))
    return 0


def to_markdown(result):
    """The curves as tables: a row per sampler, a column per R, 't / bootstrap-t'."""
    lines = []
    per = result["per_interval"]
    for key in ("integrand", "scene"):
        part = result[key]
        if part is None:
            continue
        what = (f"integrand {part['name']}, n = {part['n']}, {part['intervals']} intervals "
                "per R" if key == "integrand" else
                f"scene {part['name']}, {part['spp']} spp, {part['pixels']} pixels x "
                f"{part['trials']} renders")
        if key == "scene" and not part["reference_exact"]:
            what += " (the reference is bounded, not exact: coverage is against it)"
        lines += [f"Coverage of 95 % intervals (Student-t / bootstrap-t), {what}:", "",
                  "| sampler | " + " | ".join(f"R={r}" for r in per) + " |",
                  "|---|" + "---|" * len(per)]
        for spec, curve in part["curves"].items():
            cells = [f"{t:.3f} / {b:.3f}" for t, b in zip(curve["t"], curve["bootstrap_t"])]
            lines.append(f"| {spec} | " + " | ".join(cells) + " |")
        lines.append("")
    lines.append("Binomial SE of a coverage near 0.95 over m intervals: sqrt(0.95 x 0.05 / m) "
                 "(0.011 at m = 400); the --data json has every SE and the zero-width misses.")
    return "\n".join(lines)
