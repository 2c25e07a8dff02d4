"""``samplab table``, ``samplab variance`` and ``samplab pareto``."""

from __future__ import annotations

import analysis

from .._io import atomic_open
from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, add_engine, add_format, add_progress,
                       add_samplers, add_scene, add_seed, add_spp, add_strategy, add_trials,
                       check_suffix, chosen_samplers, chosen_scene, deprecated, names,
                       print_report, strategies, tell_duration, tell_written)


def add_case_options(parser):
    """The options of the commands built on the error table (table, pareto)."""
    add_scene(parser)
    add_samplers(parser, "all")
    add_trials(parser, 16)
    add_seed(parser)
    add_strategy(parser)
    add_progress(parser)
    add_engine(parser)


def add_commands(commands):
    table = commands.add_parser("table", help="the error table of a scene")
    add_case_options(table)
    add_spp(table, None, several=True)          # auto: 16, or the --budget of adaptive rows
    add_format(table)
    table.add_argument("--adaptive-blur", action="store_true",
                       help="add a SAMPLER+blur row per case (blur where the variance is high)")
    table.add_argument("--adaptive", default=None,
                       help="four-corners and/or variance (comma-separated): adaptive rows")
    table.add_argument("--budget", type=int, default=None,
                       help="average rays per pixel of the adaptive rows (default: first --spp)")
    table.add_argument("-o", "--output", default=None, help="file (default: stdout)")
    table.set_defaults(run=run_table)

    pareto = commands.add_parser("pareto", help="RMSE against seconds per render, per sampler")
    add_case_options(pareto)
    add_spp(pareto, "1,4,16,64,256", several=True)
    pareto.add_argument("-o", "--output", required=True, help=FIGURE_HELP)
    pareto.add_argument("--data", default=None, help="the same data as csv")
    pareto.set_defaults(run=run_pareto)

    var = commands.add_parser("variance", help="mean render, variance map and adaptive blur")
    add_scene(var)
    add_samplers(var, "jittered")
    deprecated(var, "--sampler", "--samplers", "samplers")
    add_spp(var)
    add_strategy(var)
    add_trials(var, 16)
    add_seed(var)
    add_progress(var)
    var.add_argument("-o", "--output", required=True, help=FIGURE_HELP)
    var.set_defaults(run=run_variance)


# a trial's cost, measured (checker-tilted, numba, 2 workers on 2 busy cores): about
# 10 ms of CPU whatever its size (a short render is timed again until 10 ms are timed)
# and 20 ns a ray; for the one stderr line of a table of minutes
TRIAL_S, RAY_S = 0.01, 2e-8


def _table(args, spps, adaptive_blur=False):
    adaptive = names(getattr(args, "adaptive", None), "--adaptive") or ()
    chosen = None if args.samplers == "all" else names(args.samplers, "--samplers")

    def tell(plan):                           # every input checked, no render yet
        pixels = plan.scene.camera.resolution[0] * plan.scene.camera.resolution[1]
        seconds = sum(plan.trials * (TRIAL_S + RAY_S * pixels * spp) for _, spp, _ in plan.cases)
        tell_duration(seconds / plan.workers, f"{len(plan.jobs)} renders")

    return analysis.table.error_table(chosen_scene(args), chosen, spps, args.trials, seed=args.seed,
                                      strategies=strategies(args), workers=args.workers,
                                      adaptive_blur=adaptive_blur, adaptive=adaptive,
                                      budget=getattr(args, "budget", None), progress=args.progress,
                                      engine=args.engine, on_plan=tell)


def run_table(args):
    spps = args.spp or [args.budget or 16]
    result = _table(args, spps, args.adaptive_blur)
    print_report(analysis.report.table_report(result), args.format, args.output)
    return 0


def run_pareto(args):
    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".csv",), "--data")
    result = _table(args, args.spp)
    analysis.figures.plots.pareto_figure(result, args.output)
    if args.data:
        with atomic_open(args.data, option="--data") as handle:
            handle.write(analysis.report.to_csv(result))
    tell_written()
    return 0


def run_variance(args):
    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    (sampler,) = chosen_samplers(args, one=True)
    scene = chosen_scene(args)
    variance = analysis.variance
    mean, var = variance.variance_map(scene, sampler, args.spp, args.trials,
                                      strategy=strategies(args, one=True), rng=args.seed,
                                      workers=args.workers, progress=args.progress)
    analysis.figures.plots.variance_figure(
        mean, var, variance.adaptive_blur(mean, var),
        f"{args.scene}: {sampler}, {args.spp} spp, {args.trials} trials", args.output)
    tell_written()
    return 0
