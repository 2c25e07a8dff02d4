"""``samplab coverage``: how often 95 % error bars from R replicates hold the truth."""

from __future__ import annotations

import argparse

import analysis

from .._io import atomic_open, dumps
from ..defaults import COVERAGE_INTERVALS, COVERAGE_PER_INTERVAL, COVERAGE_SAMPLERS
from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, add_format, add_n, add_progress, add_samplers,
                       add_scene, add_seed, add_spp, add_trials, check_suffix, chosen_scene, ints,
                       names, print_report)

# the study's defaults, as the options spell them
PER_INTERVAL = ",".join(map(str, COVERAGE_PER_INTERVAL))
SAMPLERS = ",".join(COVERAGE_SAMPLERS)
INTERVALS = COVERAGE_INTERVALS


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
    add_format(cov)
    cov.set_defaults(run=run_coverage)


def run_coverage(args):
    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".json",), "--data")
    per_interval = ints(args.per_interval, "--per-interval")
    integrand = None if args.only == "scene" else args.integrand
    if args.only == "integrand" and args.resolution is not None:
        raise ValueError("--resolution is for the scene; --only integrand renders nothing")
    scene = None if args.only == "integrand" else chosen_scene(args)
    study = analysis.studies.coverage
    result = study.coverage_study(integrand, scene, names(args.samplers, "--samplers") or [],
                                  n=args.n, spp=args.spp, per_interval=per_interval,
                                  intervals=args.intervals, trials=args.trials,
                                  controls=study.CONTROLS if args.controls else (), rng=args.seed,
                                  workers=args.workers, progress=args.progress)
    analysis.figures.plots.coverage_figure(result, args.output)
    if args.data:
        with atomic_open(args.data, option="--data") as handle:
            handle.write(dumps(result, indent=1))
    print_report(study.coverage_report(result), args.format)
    return 0
