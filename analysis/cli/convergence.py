"""``samplab convergence`` (RMSE against n, fitted slopes) and ``samplab demo``.

``demo`` is what ``make demo`` prints: by default the error tables of the two fronto-parallel checkerboards (edges along the
image axes, then turned 45 degrees), 16 spp, 16 trials, with the exact references:
jittered beats uniform on both, N-rooks only on the first. ``--integrand NAME`` prints
instead the integration error of every sampler on one of `analysis.INTEGRANDS`.
"""

from __future__ import annotations

import sys
import time

from ._options import (FIGURE_HELP, FIGURE_SUFFIXES, DEFAULT_SCENE, HELP, add_n, add_progress,
                       add_samplers, add_seed, add_spp, add_strategy, add_trials, add_workers,
                       check_memory, check_suffix, chosen_scene, IMAGE_BYTES, names,
                       strategies, with_resolution)
from .._io import dumps


def add_commands(commands):
    con = commands.add_parser(
        "convergence", help="RMSE against n with fitted slopes",
        description="On an integrand: RMSE against the points per pattern (-n, default 16 .. "
        "4096 in powers of two, 64 trials). On a scene: pixel RMSE against samples per pixel "
        "(--spp, default 4,16,64,256, 8 trials); a NAME+joint or NAME+identity suffix still "
        "reads as --strategy for that sampler.")
    source = con.add_mutually_exclusive_group()
    source.add_argument("--integrand", help="an integrand with an exact integral "
                        "(`samplab integrands` lists them); without it, the scene")
    source.add_argument("--scene", default=DEFAULT_SCENE, help=HELP["scene"])
    add_samplers(con, "uniform,jittered,nrooks,multijitter,cmj,sobol")
    add_n(con, None, several=True)
    add_spp(con, None, several=True)
    add_strategy(con)
    add_trials(con, None)
    con.add_argument("--per-interval", type=int, default=None, metavar="R",
                     help="on an integrand, replicates per 95 %% interval of the coverage "
                     "columns: the trials in groups of R (default: 8, or every trial when "
                     "fewer); on a scene every pixel's trials make one interval")
    add_seed(con)
    con.add_argument("--resolution", default=None, metavar="COLSxROWS", help=HELP["resolution"])
    add_workers(con)
    add_progress(con)
    con.add_argument("-o", "--output", required=True, help=FIGURE_HELP)
    con.add_argument("--data", default=None, help="also write the curves and slopes (.json)")
    con.set_defaults(run=run_convergence)

    listing = commands.add_parser("integrands", help="list the integrands with exact integrals")
    listing.set_defaults(run=run_integrands)

    demo = commands.add_parser(
        "demo", help="the quick tour printed by `make demo`",
        description="The error tables of the two fronto-parallel checkerboards (--spp, "
        "default 16; 16 trials), or with --integrand the integration error of every sampler "
        "at each -n (2000 trials).")
    demo.add_argument("--integrand", default=None,
                      help="instead of the scenes: an integrand (`samplab integrands` lists them)")
    add_n(demo, "16,64", several=True)
    add_spp(demo, "16")
    add_trials(demo, None)
    add_seed(demo)
    demo.add_argument("--resolution", default=None, metavar="COLSxROWS", help=HELP["resolution"])
    add_workers(demo)
    add_progress(demo)
    demo.set_defaults(run=run_demo)


def run_integrands(args):
    from ..integrands import INTEGRANDS

    width = max(map(len, INTEGRANDS))
    for name, integrand in INTEGRANDS.items():
        exact = "exact per trial" if integrand.exact is None else f"exact {integrand.exact:.6f}"
        print(f"{name:<{width}}  {integrand.dim}D  {integrand.description} ({exact})")
    return 0


def timed_errors(sampler, n, integrand, trials, seed):
    """Errors of ``trials`` independent estimates, and the seconds drawing them took."""
    import numpy as np

    from ..convergence import integration_errors, sampler_for

    draw = sampler_for(sampler, integrand.dim)
    # Warm-up outside the clock: one-time, per-process caches (the N-queens base
    # search, Sobol direction numbers) are not a per-pattern cost.
    draw(n, 0, 1)
    gen = np.random.default_rng(seed)
    start = time.perf_counter()
    errors = integration_errors(draw, n, integrand, trials, gen)
    return errors, time.perf_counter() - start


def run_demo(args):
    if args.integrand is None:
        return run_scene_demo(args)
    return run_integrand_demo(args)


def run_scene_demo(args):
    from ..report import to_markdown
    from ..table import error_table

    trials = 16 if args.trials is None else args.trials
    ratios = {}
    from raytrace import load_scene

    for name in ("checker-front", "checker-tilted"):
        scene = load_scene(name)
        if args.resolution is not None:
            scene = with_resolution(scene, args.resolution)
        check_memory(scene, IMAGE_BYTES)
        result = error_table(scene, None, [args.spp], trials, seed=args.seed,
                             workers=args.workers, progress=args.progress)
        print(to_markdown(result))
        rmse = {r["sampler"]: r["rmse"] for r in result["rows"]}
        ratios[name] = {s: rmse[s] / rmse["uniform"] for s in ("jittered", "nrooks")}
    front, tilted = ratios["checker-front"], ratios["checker-tilted"]
    print(f"RMSE relative to uniform at {args.spp} spp: jittered {front['jittered']:.2f} on the "
          f"axis-aligned board and {tilted['jittered']:.2f} at 45 degrees; N-rooks "
          f"{front['nrooks']:.2f} and {tilted['nrooks']:.2f}: N-rooks stratifies x and y "
          "alone, which helps edges along the axes and much less the diagonal ones.")
    return 0


def run_integrand_demo(args):
    import numpy as np

    import samplers

    from ..integrands import get_integrand

    integrand = get_integrand(args.integrand)
    args.trials = 2000 if args.trials is None else args.trials
    if integrand.dim != 2:
        raise ValueError(f"--integrand must be two-dimensional for the demo, got {args.integrand!r}")
    counts = args.n
    if args.trials < 2:
        raise ValueError(f"--trials must be >= 2 (an RMSE needs spread), got {args.trials}")
    names = [n for n in samplers.names() if samplers.info(n).default_dim == 2]
    root = np.random.SeedSequence(args.seed)
    streams = iter(root.spawn(len(names) * len(counts)))
    header = ["sampler", "trials"]
    for n in counts:
        header += [f"RMSE n={n}", "x uniform", "us/pattern"]
    from .._progress import progress_bar

    rows, baseline = [], {}
    bar = progress_bar(len(names) * len(counts), args.progress, label="samplab demo")
    for name in names:
        trials = args.trials
        row = [name, str(trials)]
        for n in counts:
            errors, seconds = timed_errors(name, n, integrand, trials, next(streams))
            rmse = float(np.sqrt(np.mean(errors**2)))
            baseline.setdefault(n, rmse)
            row += [f"{rmse:.5f}", f"{rmse / baseline[n]:.2f}", f"{seconds / trials * 1e6:.1f}"]
            bar.update()
        rows.append(row)
    bar.close()
    exact = "exact, drawn per trial" if integrand.exact is None else f"exact {integrand.exact:.6f}"
    print(f"Integrand {integrand.name}: {integrand.description}, {exact}; seed {args.seed}")
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---" for _ in header) + "|")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print("RMSE over independent trials (spawned from one SeedSequence); 'x uniform' is the "
          "ratio to the first row; us/pattern is the time to draw and evaluate one pattern, "
          "after a warm-up call.")
    return 0


def run_convergence(args):
    from .._io import atomic_open
    from ..convergence import DEFAULT_COUNTS, convergence
    from ..figures.plots import convergence_figure

    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".json",), "--data")
    specs = names(args.samplers, "--samplers") or []
    if args.integrand is None:
        from ..convergence import DEFAULT_SCENE_COUNTS, scene_convergence
        if args.n is not None:
            if args.spp is not None:
                raise ValueError("with --scene, -n is the old spelling of --spp: give one")
            print("samplab: -n/--n with --scene is deprecated; use --spp", file=sys.stderr)
            args.spp = args.n
        counts = DEFAULT_SCENE_COUNTS if args.spp is None else args.spp
        trials = 8 if args.trials is None else args.trials
        scene = chosen_scene(args)
        if args.per_interval is not None:
            raise ValueError("--per-interval is for --integrand; on a scene each pixel's "
                             "--trials renders make its interval")
        result = scene_convergence(scene, specs, counts, trials, rng=args.seed,
                                   strategy=strategies(args, one=True), workers=args.workers,
                                   progress=args.progress)
    else:
        for option in ("spp", "resolution", "workers"):
            if getattr(args, option) is not None:
                raise ValueError(f"--{option} is for --scene; an integrand takes -n")
        counts = DEFAULT_COUNTS if args.n is None else args.n
        trials = 64 if args.trials is None else args.trials
        result = convergence(args.integrand, specs, counts, trials, rng=args.seed,
                             progress=args.progress,
                             replicates=args.per_interval)
    convergence_figure(result, args.output)
    if args.data:
        with atomic_open(args.data, option="--data") as handle:
            handle.write(dumps(result, indent=1))
    for spec, curve in result["samplers"].items():
        lo, hi = curve["slope_ci"]
        cover = " ".join(f"{c:.2f}" for c in curve["t_coverage"])
        print(f"{spec:<16} slope {curve['slope']:+.3f}  95% CI [{lo:+.3f}, {hi:+.3f}]  "
              f"t-interval coverage by count: {cover} ({curve['intervals'][0]} intervals each)",
              file=sys.stdout)
    return 0
