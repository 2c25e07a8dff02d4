"""``samplab sweep``: a study described in a sweep file, locally or on Dask."""

from __future__ import annotations

import sys

from ._options import add_progress


def add_commands(commands):
    sw = commands.add_parser("sweep", help="run a sweep file (docs/sweeps.md) locally or on Dask")
    sw.add_argument("file", help="the sweep description (TOML)")
    sw.add_argument("--executor", choices=("local", "dask"), default="local")
    sw.add_argument("--scheduler", default=None, help="address of a dask.distributed scheduler")
    sw.add_argument("--workers", type=int, default=None)
    sw.add_argument("--resume", action="store_true", help="skip the cases already written")
    add_progress(sw)
    sw.set_defaults(run=run_sweep_command)


def run_sweep_command(args):
    from ..studies.sweep import load_sweep, run_sweep, summary

    if args.scheduler and args.executor != "dask":
        raise ValueError("--scheduler needs --executor dask")
    sweep = load_sweep(args.file)
    path = run_sweep(sweep, executor=args.executor, scheduler=args.scheduler, workers=args.workers,
                     resume=args.resume, progress=args.progress,
                     log=lambda line: print(line, file=sys.stderr))
    print(summary(path), end="")
    print(f"{len(sweep.cases)} cases x {sweep.trials} trials -> {path}")
    return 0
