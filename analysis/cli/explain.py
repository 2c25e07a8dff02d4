"""``samplab explain``: a sampler's variance predicted from its spectrum, and measured."""

from __future__ import annotations

import analysis

from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, add_format, add_n, add_progress, add_samplers,
                       add_seed, add_trials, check_suffix, chosen_samplers,
                       print_report)


def add_commands(commands):
    explain = commands.add_parser(
        "explain", help="variance of each sampler's estimate predicted from its power "
        "spectrum, (1/n) sum P(k) |f^(k)|^2, against the measured one")
    explain.add_argument("--integrand", default="disk",
                         help="disk, triangle, step, gaussian or bilinear (default: disk)")
    add_samplers(explain)
    add_n(explain, "64")
    add_trials(explain, 256)
    explain.add_argument("--k-max", type=int, default=None,
                         help="frequencies summed, |k|_inf <= K (default: max(32, 8 sqrt(n)))")
    add_seed(explain)
    add_progress(explain)
    add_format(explain)
    explain.add_argument("-o", "--output", default=None,
                         help=FIGURE_HELP)
    explain.set_defaults(run=run_explain)


def run_explain(args):
    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    result = analysis.explain.explain(args.integrand, chosen_samplers(args), args.n,
                                      trials=args.trials, k_max=args.k_max, rng=args.seed,
                                      progress=args.progress)
    print_report(analysis.explain.explain_report(result), args.format)
    if args.output is not None:
        analysis.figures.plots.explain_figure(result, args.output, seed=args.seed)
    return 0
