"""``samplab error-spectrum``: the screen-space spectrum of each sampler's rendering error."""

from __future__ import annotations

import analysis

from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, add_format, add_progress, add_samplers,
                       add_scene, add_seed, add_spp, add_strategy, add_trials, check_suffix,
                       chosen_samplers, chosen_scene, print_report, strategies, tell_written)


def add_commands(commands):
    spec = commands.add_parser(
        "error-spectrum", help="radial power spectrum of the per-pixel error (render minus "
        "the exact reference), flat at 1 for independent pixels; RMSE before and after a blur",
        description="A screen sampler such as zsobol always draws jointly; --strategy is how "
        "the per-pixel samplers pair pixel and lens.")
    add_scene(spec)
    add_samplers(spec)
    add_spp(spec, "4")
    add_strategy(spec)
    add_trials(spec, 8)
    add_seed(spec)
    add_progress(spec)
    add_format(spec)
    spec.add_argument("-o", "--output", default=None, help=FIGURE_HELP)
    spec.set_defaults(run=run_error_spectrum)


def run_error_spectrum(args):
    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    result = analysis.error_spectrum.error_spectrum(
        chosen_scene(args), chosen_samplers(args), args.spp, args.trials, rng=args.seed,
        strategy=strategies(args, one=True), workers=args.workers, progress=args.progress)
    print_report(analysis.error_spectrum.error_spectrum_report(result), args.format)
    if args.output is not None:
        analysis.figures.plots.error_spectrum_figure(result, args.output)
        tell_written()
    return 0
