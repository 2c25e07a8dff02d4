"""``samplab periodogram``, ``samplab discrepancy`` and ``samplab analyse``: point sets."""

from __future__ import annotations

import math
import sys

import lazy_loader

import analysis

from .._io import atomic_open
from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, HELP, add_format, add_n, add_progress,
                       add_samplers, add_seed, add_trials, check_points_memory, check_suffix,
                       chosen_samplers, ints, print_report, tell_duration, tell_written)

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")


# seconds of the work, measured on 2 busy cores, for the stderr line before a run of
# minutes: a 2D pattern's discrepancies about 2.3e-8 n log2(n)^2 (9 s at 10**6 points, the
# exact star discrepancy's O(n log^2 n)); a periodogram 8e-11 per point and frequency,
# n (2 k_max + 1)^2 a pattern (5.3 s at 65536 points, k_max 512)
DISCREPANCY_S, PERIODOGRAM_S = 2.3e-8, 8e-11


def add_commands(commands):
    per = commands.add_parser("periodogram", help="pattern, mean periodogram, radial "
                              "average and anisotropy of a sampler")
    per.add_argument("sampler", help=HELP["sampler"])
    add_n(per, required=True)
    add_trials(per, 64)
    per.add_argument("--k-max", type=int, default=None, help="default: 2 sqrt(n), at least 16")
    per.add_argument("--dims", default="0,1", help="two dimensions to project on, e.g. 0,2")
    add_seed(per)
    per.add_argument("-o", "--output", required=True, help=FIGURE_HELP)
    per.add_argument("--data", default=None, help="also write P, radial average, anisotropy (.npz)")
    per.set_defaults(run=run_periodogram)

    analyse = commands.add_parser("analyse", help="every point-set metric of a point file "
                                  "(.npy, csv, UTK or PSA)")
    analyse.add_argument("file", help="points: .npy (n, d) or (R, n, d), csv, UTK or PSA text")
    add_format(analyse)
    analyse.add_argument("--k-max", type=int, default=None,
                         help="periodogram frequencies (default: 6 sqrt(n), 16 .. 512)")
    add_progress(analyse)
    analyse.set_defaults(run=run_analyse)

    dis = commands.add_parser("discrepancy", help="discrepancies of samplers, mean and spread")
    add_samplers(dis, None, positional=True)
    add_n(dis, required=True)
    add_trials(dis, 32)
    dis.add_argument("--dim", type=int, default=None,
                     help="dimensions (default: the sampler's, 2 for most, 4 for grid4d)")
    add_seed(dis)
    add_format(dis)
    dis.set_defaults(run=run_discrepancy)


def run_periodogram(args):
    import numpy as np  # here, not above: `samplab --help` loads no numpy

    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".npz",), "--data")
    info = samplers.info(args.sampler)
    n = samplers.check_int(args.n, "-n")
    samplers.check_int(args.trials, "--trials")
    dims = tuple(ints(args.dims))
    if len(dims) != 2 or dims[0] == dims[1] or min(dims) < 0:
        raise ValueError(f"--dims {args.dims}: a projection takes two different dimensions "
                         "(0-based), such as 0,1 or 0,2")
    k_max = args.k_max if args.k_max is not None else max(16, int(2 * np.sqrt(n)))
    dim = max(info.default_dim, max(dims) + 1)
    check_points_memory(n, dim, args.trials)
    info.check_spp(n, "-n")
    tell_duration(PERIODOGRAM_S * args.trials * n * (2 * k_max + 1) ** 2,
                  f"{args.trials} periodograms of {n} points to k_max = {k_max}")
    root = np.random.SeedSequence(args.seed)
    pattern_seed, mean_seed = root.spawn(2)
    spectrum = analysis.spectrum
    mean_p = spectrum.mean_periodogram(args.sampler, n, args.trials, k_max, rng=mean_seed,
                                       dims=dims, dim=dim)
    pattern = info(n, dim, rng=pattern_seed)[:, list(dims)]
    strata = analysis.figures.strata.guaranteed_strata(args.sampler, n, dims, dim)
    analysis.figures.plots.periodogram_figure(
        pattern, mean_p, f"{args.sampler}, n = {n}, {args.trials} trials, dims "
        f"{dims[0]},{dims[1]}: {strata.claim or 'no strata'} claimed",
        args.output, dims=dims, strata=strata)
    if args.data:
        r, radial = spectrum.radial_average(mean_p)
        _, decibels = spectrum.anisotropy(mean_p)
        with atomic_open(args.data, "wb", option="--data") as handle:
            np.savez(handle, periodogram=mean_p, r=r, radial=radial, anisotropy_db=decibels,
                     k_max=k_max, n=n, trials=args.trials)
    tell_written()
    return 0


def run_discrepancy(args):
    def tell(notes, patterns):                 # every input checked, no pattern drawn yet
        for note in notes:
            print(f"samplab: {note}", file=sys.stderr)
        tell_duration(DISCREPANCY_S * patterns * args.n * math.log2(max(args.n, 2)) ** 2,
                      f"{patterns} patterns of {args.n} points")

    pointset = analysis.pointset
    results = pointset.sampler_discrepancies(chosen_samplers(args), args.n, args.dim, args.trials,
                                             seed=args.seed, on_plan=tell)
    print_report(pointset.discrepancy_report(results), args.format)
    return 0


def run_analyse(args):
    pointset = analysis.pointset
    metrics = pointset.point_metrics(analysis.formats.read_points(args.file), args.k_max,
                                     progress=args.progress)
    print_report(pointset.point_metrics_report(metrics, args.file), args.format)
    return 0
