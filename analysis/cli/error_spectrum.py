"""``samplab error-spectrum``: the screen-space spectrum of each sampler's rendering error."""

from __future__ import annotations

from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, add_format, add_progress, add_samplers,
                       add_scene, add_seed, add_spp, add_strategy, add_trials, check_suffix,
                       chosen_samplers, chosen_scene, strategies, tell_written)
from .._io import dumps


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
    add_format(spec, ("markdown", "json"))
    spec.add_argument("-o", "--output", default=None, help=FIGURE_HELP)
    spec.set_defaults(run=run_error_spectrum)


def markdown(result):
    lines = [f"# Error across the screen: {result['scene']}, {result['spp']} spp, "
             f"{result['trials']} renders", "",
             f"Reference: {result['reference']} (exact: {result['reference_exact']}). "
             "Low-frequency power: the mean of the normalised error spectrum below a quarter "
             "of the pixel Nyquist frequency (independent pixels: 1), with its standard "
             "error over the renders.", "",
             "| sampler | strategy | RMSE | RMSE after blur 1 px | after blur 2 px | low-frequency power |",
             "|---|---|---|---|---|---|"]
    for name, v in result["samplers"].items():
        lines.append(f"| {name} | {v['strategy']} | {v['rmse']:.5f} | {v['rmse_blur']['1']:.5f} | "
                     f"{v['rmse_blur']['2']:.5f} | {v['low_frequency_power']:.3f} "
                     f"+- {v['low_frequency_power_se']:.3f} |")
    return "\n".join(lines) + "\n"


def run_error_spectrum(args):
    import sys

    from ..error_spectrum import error_spectrum

    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    result = error_spectrum(chosen_scene(args), chosen_samplers(args), args.spp, args.trials,
                            rng=args.seed, strategy=strategies(args, one=True),
                            workers=args.workers, progress=args.progress)
    sys.stdout.write(dumps(result, indent=1) + "\n" if args.format == "json" else markdown(result))
    if args.output is not None:
        from ..figures.plots import error_spectrum_figure

        error_spectrum_figure(result, args.output)
        tell_written()
    return 0
