"""``samplab convergence`` (RMSE against n, fitted slopes) and ``samplab demo``.

``demo`` is what ``make demo`` prints (`analysis.demo`): by default the error tables of the
two fronto-parallel checkerboards (edges along the image axes, then turned 45 degrees),
16 spp, 16 trials, with the exact references: jittered beats uniform on both, N-rooks
only on the first. ``--integrand NAME`` prints instead the integration error of every
sampler on one of `analysis.INTEGRANDS`.
"""

from __future__ import annotations

import sys

import lazy_loader

import analysis
import raytrace

from .._io import atomic_open, dumps
from ._options import (DEFAULT_SCENE, FIGURE_HELP, FIGURE_SUFFIXES, HELP, IMAGE_BYTES, add_format,
                       add_n, add_progress, add_resolution, add_samplers, add_seed, add_spp,
                       add_strategy, add_trials, add_workers, check_memory, check_suffix,
                       chosen_scene, names, print_report, strategies, with_resolution)

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")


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
    add_resolution(con)
    add_workers(con)
    add_progress(con)
    con.add_argument("-o", "--output", required=True, help=FIGURE_HELP)
    con.add_argument("--data", default=None, help="also write the curves and slopes (.json)")
    con.set_defaults(run=run_convergence)

    listing = commands.add_parser("integrands", help="list the integrands with exact integrals")
    add_format(listing, "text")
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
    add_resolution(demo)
    add_workers(demo)
    add_progress(demo)
    add_format(demo)
    demo.set_defaults(run=run_demo)


def run_integrands(args):
    print_report(analysis.listings.integrand_listing(), args.format)
    return 0


def run_demo(args):
    demo = analysis.demo
    if args.integrand is None:
        scenes = []
        for name in demo.DEMO_SCENES:
            scene = raytrace.load_scene(name)
            if args.resolution is not None:
                scene = with_resolution(scene, args.resolution)
            check_memory(scene, IMAGE_BYTES)
            scenes.append(scene)
        result = demo.scene_demo(scenes, args.spp, 16 if args.trials is None else args.trials,
                                 seed=args.seed, workers=args.workers, progress=args.progress)
        print_report(demo.scene_demo_report(result), args.format)
    else:
        result = demo.integrand_demo(args.integrand, args.n,
                                     2000 if args.trials is None else args.trials,
                                     seed=args.seed, progress=args.progress)
        print_report(demo.integrand_demo_report(result), args.format)
    return 0


def run_convergence(args):
    check_suffix(args.output, FIGURE_SUFFIXES, "-o")
    check_suffix(args.data, (".json",), "--data")
    specs = names(args.samplers, "--samplers") or []
    if args.integrand is None:
        if args.n is not None:
            if args.spp is not None:
                raise ValueError("with --scene, -n is the old spelling of --spp: give one")
            print("samplab: -n/--n with --scene is deprecated; use --spp", file=sys.stderr)
            args.spp = args.n
        counts = analysis.convergence.DEFAULT_SCENE_COUNTS if args.spp is None else args.spp
        trials = 8 if args.trials is None else args.trials
        scene = chosen_scene(args)
        if args.per_interval is not None:
            raise ValueError("--per-interval is for --integrand; on a scene each pixel's "
                             "--trials renders make its interval")
        result = analysis.convergence.scene_convergence(
            scene, specs, counts, trials, rng=args.seed, strategy=strategies(args, one=True),
            workers=args.workers, progress=args.progress)
    else:
        for option in ("spp", "resolution", "workers"):
            if getattr(args, option) is not None:
                raise ValueError(f"--{option} is for --scene; an integrand takes -n")
        counts = analysis.convergence.DEFAULT_COUNTS if args.n is None else args.n
        trials = 64 if args.trials is None else args.trials
        result = analysis.convergence.convergence(args.integrand, specs, counts, trials,
                                                  rng=args.seed, progress=args.progress,
                                                  replicates=args.per_interval)
    analysis.figures.plots.convergence_figure(result, args.output)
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
