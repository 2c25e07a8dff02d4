"""``samplab stability``: every known failure mode, measured."""

from __future__ import annotations

import analysis

from ._options import add_format, add_progress, names, print_report


def add_commands(commands):
    stab = commands.add_parser("stability", help="every known failure mode, measured")
    add_format(stab)
    stab.add_argument("--quick", action="store_true", help="fewer trials")
    stab.add_argument("--only", default=None, help="comma-separated check names")
    add_progress(stab)
    stab.set_defaults(run=run_stability)


def run_stability(args):
    stability = analysis.studies.stability
    rows = stability.stability_report(quick=args.quick, only=names(args.only, "--only"),
                                      progress=args.progress)
    print_report(stability.stability_table(rows), args.format)
    return 0
