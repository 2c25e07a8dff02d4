"""``samplab audit``: a sampler's or a point set's report card against its claims."""

from __future__ import annotations

import os

import lazy_loader

import analysis

from ._options import (FIGURE_SUFFIXES, add_format, add_n, add_progress, add_seed, add_trials,
                       check_points_memory, check_suffix, deprecated, print_report)

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")

POINT_SUFFIXES = (".npy", ".csv", ".txt", ".pts", ".utk", ".psa", ".dat")


def add_commands(commands):
    audit = commands.add_parser(
        "audit", help="check a sampler (or point files) against what it claims: Latin, "
        "t-values, progressive nets, randomisation, independent replicates, projections")
    audit.add_argument("target", nargs="+", help="a registered name, module:function or "
                       "path/to/file.py:function; or point files (.npy (n, d) or (R, n, d), "
                       ".csv, UTK or PSA text), one replicate a file")
    add_n(audit, "64")
    audit.add_argument("--dim", type=int, default=None,
                       help="dimensions (default: the sampler's, 2 for most)")
    add_trials(audit, 32)
    deprecated(audit, "--replicates", "--trials", "trials", type=int)
    add_seed(audit)
    add_progress(audit)
    add_format(audit)
    audit.add_argument("--no-slopes", action="store_true",
                       help="skip the RMSE slopes (16 .. 1024 points, 128 estimates each)")
    audit.add_argument("--figure", default=None, help="also draw one replicate, the worst "
                       "projection and its mean periodogram (.png, .svg or .pdf)")
    audit.add_argument("-o", "--output", default=None, help="file (default: stdout)")
    audit.set_defaults(run=run_audit)


def _is_point_file(target):
    """A file that exists (and is no registered sampler's name), or a point-file suffix.

    ``file.py:function`` names a sampler; a file that exists is read as points whatever
    its suffix, so ``audit binary.bin`` says what is wrong with the file, not that no
    sampler has that name.
    """
    if target in samplers.names() or target.endswith(".py") or ".py:" in target:
        return False
    return os.path.exists(target) or (target.lower().endswith(POINT_SUFFIXES) and ":" not in target)


def read_replicates(paths):
    """Replicates (R, n, d) from point files (`analysis.formats.read_points`, the reader
    ``analyse`` uses): each file one replicate or a stack."""
    import numpy as np  # here, not above: `samplab --help` loads no numpy

    stacks = [analysis.formats.read_points(path) for path in paths]
    shapes = {s.shape[1:] for s in stacks}
    if len(shapes) != 1:
        raise ValueError(f"point files must all hold (n, d) patterns of one shape, got {sorted(shapes)}")
    return np.concatenate(stacks)


def _audit_targets(args):
    """The point files audited (empty for a sampler), every argument checked first."""
    files = [t for t in args.target if _is_point_file(t)]
    if files and len(files) != len(args.target):
        raise ValueError("give either one sampler or point files, not both")
    if not files and len(args.target) > 1:
        raise ValueError(f"give one sampler, got {len(args.target)}: {' '.join(args.target)}")
    if args.trials < 2:
        raise ValueError(f"--trials must be >= 2 (independence needs two replicates), got {args.trials}")
    check_suffix(args.figure, FIGURE_SUFFIXES, "--figure")
    unused = [o for o, d in (("-n", "n"), ("--dim", "dim"), ("--trials", "trials"),
                             ("--seed", "seed")) if d in args._given]
    if files and unused:
        # `audit FILE --n 16` audited the file's own points as if 16 had been used
        raise ValueError(f"{', '.join(unused)} {'does' if len(unused) == 1 else 'do'} not "
                         "apply to point files, audited as read (n, d and the replicates "
                         "are the files'); give them with a sampler")
    return files


def run_audit(args):
    files = _audit_targets(args)
    if files:
        replicates = read_replicates(files)
        report = analysis.audit.audit_points(replicates, name=", ".join(files))
    else:
        check_points_memory(args.n, args.dim or 2, args.trials)
        report, replicates = analysis.audit.audit_sampler(
            args.target[0], args.n, args.dim, replicates=args.trials, rng=args.seed,
            slopes=not args.no_slopes, return_points=True, progress=args.progress)
    if args.figure is not None:
        analysis.figures.plots.audit_figure(replicates, report, args.figure)
    print_report(analysis.audit.audit_report(report), args.format, args.output)
    return 0
