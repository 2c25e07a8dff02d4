"""``samplab samplers`` and ``samplab samples``."""

from __future__ import annotations

import os

import lazy_loader

import analysis

from .._io import atomic_open, dumps, write_text
from ._options import HELP, add_format, add_n, add_seed, check_points_memory, print_report

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")

FORMATS = ("csv", "json", "npy", "utk", "psa")
# the format an -o suffix names when --format is not given (any other suffix: csv)
SUFFIX_FORMATS = {".csv": "csv", ".json": "json", ".npy": "npy", ".utk": "utk", ".psa": "psa"}


def add_commands(commands):
    listing = commands.add_parser("samplers", help="list the samplers, one line each")
    add_format(listing, "text")
    listing.set_defaults(run=run_samplers)

    samples = commands.add_parser("samples", help="write the points of one pattern")
    samples.add_argument("sampler", help=HELP["sampler"])
    add_n(samples, required=True)
    samples.add_argument("--dim", type=int, default=None,
                         help="dimensions (default: the sampler's, 2 for most, 4 for grid4d)")
    add_seed(samples)
    samples.add_argument("--format", choices=FORMATS, default=None,
                         help="csv (exact doubles), json, npy (needs -o), utk or psa "
                         "(default: by the suffix of -o, .csv .json .npy .utk .psa, else csv)")
    samples.add_argument("-o", "--output", default=None, help="file (default: stdout; npy needs -o)")
    samples.set_defaults(run=run_samples)


def run_samplers(args):
    print_report(analysis.listings.sampler_listing(), args.format)
    return 0


def _csv_text(points) -> str:
    # repr gives the shortest string that reads back to the same double.
    return "".join(",".join(map(repr, row)) + "\n" for row in points.tolist())


def run_samples(args):
    import numpy as np  # here, not above: `samplab --help` loads no numpy

    info = samplers.info(args.sampler)
    suffix = os.path.splitext(args.output or "")[1].lower()
    if suffix in (".png", ".svg", ".pdf", ".jpg", ".jpeg"):
        # `-o pts.png` wrote csv text into a file every viewer refuses
        raise ValueError(f"-o {args.output}: samples writes points ({', '.join(FORMATS)}), not "
                         "a picture; `samplab periodogram SAMPLER -n N -o FIGURE` draws one")
    if args.format is None:
        args.format = SUFFIX_FORMATS.get(suffix, "csv")
    elif SUFFIX_FORMATS.get(suffix, args.format) != args.format:
        raise ValueError(f"-o {args.output} names {SUFFIX_FORMATS[suffix]}, --format says "
                         f"{args.format}: give one")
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
    writers = {"csv": _csv_text, "json": lambda p: dumps(p.tolist()) + "\n",
               "utk": analysis.formats.to_utk, "psa": analysis.formats.to_psa}
    write_text(args.output, writers[args.format](points))
    return 0
