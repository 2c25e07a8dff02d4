"""``samplab explore``: the explorer page on a local port."""

from __future__ import annotations

import sys

import lazy_loader

import analysis

from ._options import (add_samplers, add_scene, add_seed, add_spp, add_strategy, add_trials,
                       chosen_samplers, chosen_scene, strategies)

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")


def add_commands(commands):
    explore = commands.add_parser("explore", help="two samplers side by side in the browser")
    add_scene(explore, resolution=False, workers=False)
    add_samplers(explore, "uniform,jittered")
    add_spp(explore)
    add_strategy(explore)
    add_seed(explore)
    add_trials(explore, 8)
    explore.add_argument("--width", type=int, default=64,
                         help="render width in pixels: 32, 64, 128 or 256, the aspect kept "
                         "(default: %(default)s)")
    explore.add_argument("--port", type=int, default=0, help="port (default: a free one)")
    explore.add_argument("--host", default="127.0.0.1",
                         help="address to listen on (default 127.0.0.1: this machine only)")
    explore.add_argument("--no-browser", action="store_true", help="do not open a browser")
    explore.set_defaults(run=run_explore)


def run_explore(args):
    try:
        import panel  # noqa: F401
    except ImportError:
        raise ValueError("samplab explore needs Panel: pip install 'samplab[explore]' "
                         "(or make explore)") from None
    if not 0 <= args.port <= 65535:
        raise ValueError(f"--port {args.port}: a port is 0 (a free one) .. 65535")
    names = chosen_samplers(args)
    if len(names) != 2:
        raise ValueError(f"--samplers {args.samplers}: the explorer shows two samplers, "
                         f"got {len(names)}")
    strategy = strategies(args, one=True)
    for name in names:
        samplers.resolve(name).check_spp(args.spp)       # unknown names, spp it cannot take
    explore = analysis.explore
    if args.width not in explore.RESOLUTIONS:
        raise ValueError(f"--width {args.width}: one of {', '.join(map(str, explore.RESOLUTIONS))}")
    chosen_scene(args)
    explore.scene_at(args.scene, args.width)          # a bad scene file fails here, before serving

    def ready(url):
        print(f"samplab explore: serving {url} (Ctrl-C stops)", file=sys.stderr, flush=True)
        print(url, flush=True)

    explore.serve(port=args.port, host=args.host, show=not args.no_browser, ready=ready,
                  scene=args.scene, samplers=tuple(names), spp=args.spp, strategy=strategy,
                  seed=args.seed, resolution=args.width, trials=args.trials)
    return 0
