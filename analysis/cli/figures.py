"""``samplab figures``: every lecture figure as PNG, SVG or PDF, with an index."""

from __future__ import annotations

import analysis

from ._options import FIGURE_SUFFIXES, add_n, add_progress, add_samplers, add_workers, names


def add_commands(commands):
    fig = commands.add_parser("figures", help="write every lecture figure (PNG, SVG or PDF), "
                              "with an index", description="--samplers and -n choose the "
                              "gallery's columns and point counts (default: every per-pixel "
                              "sampler, at 16 and 256 points).")
    fig.add_argument("-o", "--output", required=True, help="folder (created if missing)")
    fig.add_argument("--quick", action="store_true", help="small sizes: all figures in seconds")
    fig.add_argument("--only", default=None, help="comma-separated figure names")
    add_samplers(fig, None)
    add_n(fig, None, several=True)
    fig.add_argument("--format", choices=tuple(s[1:] for s in FIGURE_SUFFIXES), default="png",
                     help="figure format: png for screens, svg or pdf for slides and papers "
                     "(default: %(default)s)")
    add_workers(fig)
    add_progress(fig)
    fig.set_defaults(run=run_figures)


def run_figures(args):
    written = analysis.figures.make_figures(args.output, quick=args.quick,
                                            only=names(args.only, "--only"), progress=args.progress,
                                            format=args.format,
                                            samplers=names(args.samplers, "--samplers"),
                                            counts=args.n, workers=args.workers)
    count = len(written)
    print(f"wrote {count} figure{'s' if count != 1 else ''} and index.md to {args.output}")
    return 0
