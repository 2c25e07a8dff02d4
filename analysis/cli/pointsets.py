"""``samplab periodogram``, ``samplab discrepancy`` and ``samplab analyse``: point sets."""

from __future__ import annotations

from .._io import dumps
from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, HELP, add_format, add_n, add_progress,
                       add_samplers, add_seed, add_trials, check_points_memory, check_suffix,
                       chosen_samplers, ints, tell_duration, tell_written)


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
    add_format(analyse, ("markdown", "json"))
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
    add_format(dis, ("markdown", "json"))
    dis.set_defaults(run=run_discrepancy)


def run_periodogram(args):
    import numpy as np

    import samplers
    from samplers import check_int

    from .._io import atomic_open
    from ..figures.plots import periodogram_figure
    from ..figures.strata import guaranteed_strata
    from ..spectrum import anisotropy, mean_periodogram, radial_average

    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".npz",), "--data")
    info = samplers.info(args.sampler)
    n = check_int(args.n, "-n")
    check_int(args.trials, "--trials")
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
    mean_p = mean_periodogram(args.sampler, n, args.trials, k_max, rng=mean_seed, dims=dims, dim=dim)
    pattern = info(n, dim, rng=pattern_seed)[:, list(dims)]
    strata = guaranteed_strata(args.sampler, n, dims, dim)
    periodogram_figure(pattern, mean_p, f"{args.sampler}, n = {n}, {args.trials} trials, dims "
                       f"{dims[0]},{dims[1]}: {strata.claim or 'no strata'} claimed",
                       args.output, dims=dims, strata=strata)
    if args.data:
        r, radial = radial_average(mean_p)
        _, decibels = anisotropy(mean_p)
        with atomic_open(args.data, "wb", option="--data") as handle:
            np.savez(handle, periodogram=mean_p, r=r, radial=radial, anisotropy_db=decibels,
                     k_max=k_max, n=n, trials=args.trials)
    tell_written()
    return 0


def run_discrepancy(args):
    import sys

    import numpy as np

    import samplers
    from samplers import check_int

    from ..discrepancy import discrepancy_summary, left_out_note

    chosen = chosen_samplers(args)
    infos = [samplers.info(name) for name in chosen]
    trials = check_int(args.trials, "--trials", minimum=2)
    dims = [info.default_dim if args.dim is None else args.dim for info in infos]
    for dim in sorted(set(dims)):
        check_points_memory(args.n, dim, trials)
        note = left_out_note(args.n, dim)
        if note:
            print(f"samplab: {note}", file=sys.stderr)
    for info in infos:
        info.check_spp(args.n, "-n")
    flat = sum(dim <= 2 for dim in dims)       # beyond 2D the quadratic sums are capped
    tell_duration(DISCREPANCY_S * flat * trials * args.n * np.log2(max(args.n, 2)) ** 2,
                  f"{flat * trials} patterns of {args.n} points")
    results = []
    for name, info, dim, seed in zip(chosen, infos, dims, np.random.SeedSequence(args.seed).spawn(len(chosen))):
        # one sampler alone keeps the seed it always had, so its numbers do not move
        patterns = info(args.n, dim, rng=args.seed if len(chosen) == 1 else seed, batch=trials)
        results.append({"sampler": name, "n": args.n, "dim": dim, "trials": trials,
                        "seed": args.seed, "discrepancy": discrepancy_summary(patterns)})
    if args.format == "json":
        print(dumps(results[0] if len(results) == 1 else results))
        return 0
    for result in results:
        print(f"{result['sampler']}, n = {args.n}, dim = {result['dim']}, {trials} patterns, "
              f"seed {args.seed}")
        print("| discrepancy | mean | std |\n|---|---|---|")
        for key, s in result["discrepancy"].items():
            print(f"| {key} | {s['mean']:.6g} | {s['std']:.3g} |")
    return 0


def run_analyse(args):
    from ..formats import read_points
    from ..pointset import point_metrics

    metrics = point_metrics(read_points(args.file), args.k_max, progress=args.progress)
    if args.format == "json":
        # NaN (a metric the frequency window could not reach) is not JSON: null
        print(dumps(metrics))
    else:
        count = metrics["realisations"]
        print(f"{args.file}: {count} realisation{'s' if count != 1 else ''} of {metrics['n']} points "
              f"(periodogram to k_max = {metrics['k_max']})")
        print("| metric | value |\n|---|---|")
        for key, value in metrics.items():
            if key not in ("realisations", "n", "k_max") and value is not None:
                print(f"| {key} | {value:.6g} |")
        from ..best_known import TABULATED, best_known_star

        best = best_known_star(metrics["n"])
        if best is None:
            print(f"(no best-known star discrepancy is tabulated for n = {metrics['n']}; "
                  f"the table holds {TABULATED})")
        else:
            what = "optimal" if best["optimal"] else "lowest published"
            print(f"star_best_known: the {what} star discrepancy of {metrics['n']} points in "
                  f"2D, {best['source']}; star_ratio = star / star_best_known")
    return 0
