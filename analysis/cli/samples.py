"""``samplab samplers`` and ``samplab samples``."""

from __future__ import annotations

from .._io import dumps
from ._options import HELP, add_n, add_seed, check_points_memory

FORMATS = ("csv", "json", "npy", "utk", "psa")


def add_commands(commands):
    listing = commands.add_parser("samplers", help="list the samplers, one line each")
    listing.set_defaults(run=run_samplers)

    samples = commands.add_parser("samples", help="write the points of one pattern")
    samples.add_argument("sampler", help=HELP["sampler"])
    add_n(samples, required=True)
    samples.add_argument("--dim", type=int, default=None,
                         help="dimensions (default: the sampler's, 2 for most, 4 for grid4d)")
    add_seed(samples)
    samples.add_argument("--format", choices=FORMATS, default="csv",
                         help="csv (exact doubles), json, npy (needs -o), utk or psa "
                         "(default: %(default)s)")
    samples.add_argument("-o", "--output", default=None, help="file (default: stdout; npy needs -o)")
    samples.set_defaults(run=run_samples)


def run_samplers(args):
    import samplers

    width = max(map(len, samplers.names()))
    for name in samplers.names():
        info = samplers.info(name)
        print(f"{name:<{width}}  {info.summary} [{info.reference}]")
    return 0


def _csv_text(points) -> str:
    # repr gives the shortest string that reads back to the same double.
    return "".join(",".join(map(repr, row)) + "\n" for row in points.tolist())


def run_samples(args):
    import numpy as np

    import samplers
    from .._io import atomic_open, write_text

    info = samplers.info(args.sampler)
    if args.format == "npy" and args.output in (None, "-"):
        raise ValueError("--format npy writes binary data and needs -o FILE")
    if args.seed < 0:
        raise ValueError(f"--seed must be a non-negative integer, got {args.seed}")
    dim = info.default_dim if args.dim is None else args.dim
    check_points_memory(args.n, dim, kind="binary" if args.format == "npy" else "text")
    points = info(args.n, dim, rng=args.seed)
    if args.format == "npy":
        with atomic_open(args.output, "wb") as handle:
            np.save(handle, points)
        return 0
    from ..formats import to_psa, to_utk

    writers = {"csv": _csv_text, "json": lambda p: dumps(p.tolist()) + "\n",
               "utk": to_utk, "psa": to_psa}
    write_text(args.output, writers[args.format](points))
    return 0
