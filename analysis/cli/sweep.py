"""``samplab sweep``: a study described in a sweep file, locally or on Dask."""

from __future__ import annotations

import sys
from pathlib import Path

import analysis

from .._io import check_output
from ._options import add_format, add_progress, add_workers, print_report

# what `samplab sweep --example` prints: docs/sweeps.md shows it (a test keeps the two the
# same), every target built in, so it runs from an empty folder
EXAMPLE = """\
name = "boards"                  # optional; default: the file stem
seed = 0                         # root seed (default 0)
trials = 8                       # per case, >= 2 (default 8)
output = "boards"                # relative to this file; .parquet or .csv, or no suffix:
                                 # parquet when pyarrow is installed, else csv
scenes = ["checker-front", "checker-tilted"]   # built-in names or scene files (relative
                                 # to this file: "my-scene.toml"); and/or
integrands = ["disk", "edge"]
samplers = ["uniform", "jittered", "nrooks"]
strategies = ["shuffled", "identity"]   # scenes only; default ["shuffled"]
spp = [4, 16, 64]                # samples per pixel (scenes) or per estimate (integrands)
"""


def add_commands(commands):
    sw = commands.add_parser("sweep", help="run a sweep file (docs/sweeps.md) locally or on Dask")
    sw.add_argument("file", nargs="?", default=None, help="the sweep description (TOML)")
    sw.add_argument("--example", action="store_true",
                    help="print an example sweep file to start from "
                    "(samplab sweep --example > my-sweep.toml)")
    sw.add_argument("--executor", choices=("local", "dask"), default="local",
                    help="local: a process pool; dask: a dask.distributed cluster "
                    "(default: %(default)s)")
    sw.add_argument("--scheduler", default=None, help="address of a dask.distributed scheduler")
    add_workers(sw)
    sw.add_argument("--resume", action="store_true", help="skip the cases already written")
    add_progress(sw)
    add_format(sw)
    sw.set_defaults(run=run_sweep_command)


def run_sweep_command(args):
    if args.example:
        if args.file is not None:
            raise ValueError(f"--example prints an example sweep file; it takes no FILE "
                             f"(got {args.file!r})")
        print(EXAMPLE, end="")
        return 0
    if args.file is None:
        raise ValueError("name a sweep FILE (samplab sweep --example prints one to start from)")
    if args.scheduler and args.executor != "dask":
        raise ValueError("--scheduler needs --executor dask")
    sweep = analysis.studies.sweep.load_sweep(args.file)
    check_output(str(sweep.output), f"{args.file}: output")   # before any case runs
    try:
        path = analysis.studies.sweep.run_sweep(
            sweep, executor=args.executor, scheduler=args.scheduler, workers=args.workers,
            resume=args.resume, progress=args.progress, log=lambda line: print(line, file=sys.stderr))
    except KeyboardInterrupt:
        parts = Path(str(sweep.output) + ".parts")
        kept = len(list(parts.glob("case-*.csv"))) if parts.is_dir() else 0
        print(f"samplab sweep: interrupted; {kept} of {len(sweep.cases)} cases are kept in "
              f"{parts}; run the same command with --resume to finish the rest",
              file=sys.stderr)
        return 130
    print_report(analysis.studies.sweep.summary_report(path), args.format)
    print(f"samplab: {len(sweep.cases)} cases x {sweep.trials} trials -> {path}", file=sys.stderr)
    return 0
