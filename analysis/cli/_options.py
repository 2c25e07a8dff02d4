"""Option parsers and checks shared by several commands."""

from __future__ import annotations

import argparse
import os
import sys

import lazy_loader

import analysis
import raytrace

from .._io import check_output, write_text, written
from ..defaults import DEFAULT_SCENE, FIGURE_FORMATS, FORMATS, POINT_BYTES

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")


def names(text, option=None):
    """Comma-separated names, or None for an empty or absent option; with ``option``, a
    name given twice is refused (it would make duplicate rows)."""
    values = [n.strip() for n in text.split(",") if n.strip()] if text else None
    if option is not None and text is not None and not values:
        # `--samplers ''` read as absent ran every sampler, the opposite of what it says
        raise ValueError(f"{option} {text!r} names nothing; give at least one name")
    if option is not None and values and len(values) != len(text.split(",")):
        # 'uniform,' or 'a,,b': a name left out by a slip, not a list of fewer names
        raise ValueError(f"{option} {text!r} has an empty name between its commas; give "
                         f"the names as NAME,NAME,... ({','.join(values)}?)")
    if option is not None and values:
        once(values, option, text)
    return values


def ints(text, option=None):
    """Comma-separated integers (at least one); with ``option``, each at most once."""
    where = f"{option} " if option else ""
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"{where}expected comma-separated integers, got {text!r}") from None
    if not values:
        raise ValueError(f"{where}expected at least one integer, got {text!r}")
    if option is not None:
        once(values, option, text)
    return values


def once(values, option, text):
    """ValueError naming the first value that ``values`` holds twice."""
    seen = set()
    for value in values:
        if value in seen:
            raise ValueError(f"{option} {text} names {value} twice; give each once")
        seen.add(value)


def check_suffix(path, allowed, option):
    """ValueError unless ``path`` (None: not given, fine) ends in one of ``allowed``."""
    if path == "-":
        raise ValueError(f"{option} - (stdout) takes text and JSON; this {option} writes "
                         f"{' or '.join(allowed)}: give a file name")
    if path is not None and not any(path.lower().endswith(s) for s in allowed):
        raise ValueError(f"{option} must end in {' or '.join(allowed)}, got {path!r}")


# The vocabulary: one spelling, type and help text per idea, for every command (a test
# walks every parser against it). The parser must not import numpy (``--help`` and
# ``--version`` stay fast): the names and defaults it shares with the library come from
# the numpy-free `analysis.defaults` and `raytrace.vocabulary`.
FIGURE_SUFFIXES = tuple(f".{name}" for name in FIGURE_FORMATS)
FIGURE_HELP = "figure: .png, .svg or .pdf, by the suffix"
STRATEGY_HELP = ("shuffled: pixel, lens and time stratified alone and paired at random "
                 "(padding); joint: one sampler over all dimensions; identity: paired in "
                 "index order, the correlation artefact; comma-separated where a command "
                 "takes several (default: %(default)s)")
HELP = {
    "samplers": "one name or comma-separated names from `samplab samplers` (default: %(default)s)",
    "sampler": "a name from `samplab samplers`",
    "spp": "samples per pixel, comma-separated where a command takes several "
           "(default: %(default)s)",
    "n": "points per pattern, comma-separated where a command takes several "
         "(default: %(default)s)",
    "trials": "independent repetitions, each from its own seed spawned from --seed "
              "(default: %(default)s)",
    "seed": "seed of the SeedSequence every repetition is spawned from (default: %(default)s)",
    "scene": "a built-in scene (`samplab scenes`) or a scene file (default: %(default)s)",
    "resolution": "replace the scene's resolution, COLSxROWS (the film window stays)",
    "workers": "processes or threads working at once, never more than the tasks or the "
               "cores (default: all cores)",
    "progress": "progress bar on stderr (default: only on a terminal)",
    "strategy": STRATEGY_HELP,
    "format": "output format (default: %(default)s)",
    "engine": "numba: the compiled kernels, numpy: numpy arrays; auto: numba for an "
              "analytic scene where numba imports: in a table always (one engine for every "
              "row; numpy with adaptive rows), for a render once the process's rays reach "
              "2**21, where loading the kernels pays (default: %(default)s)",
}


class Deprecated(argparse.Action):
    """An old spelling: stores into the new option's place, with one line on stderr."""

    def __init__(self, option_strings, dest, new, **kwargs):
        self.new = new
        super().__init__(option_strings, dest, help=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"samplab: {option_string} is deprecated; use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, values)


def deprecated(parser, old, new, dest, **kwargs):
    parser.add_argument(old, dest=dest, action=Deprecated, new=new, default=argparse.SUPPRESS,
                        **kwargs)


def add_progress(parser):
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help=HELP["progress"])


def seed(text):
    """A non-negative integer: the type of ``--seed``, so every command names the option
    (numpy's SeedSequence refused -1 deep in the work, in its own words)."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return value


def add_engine(parser):
    """``--engine``: one of `raytrace.ENGINES`."""
    parser.add_argument("--engine", choices=raytrace.ENGINES, default="auto", help=HELP["engine"])


def add_seed(parser):
    parser.add_argument("--seed", type=seed, default=0, help=HELP["seed"])


def add_samplers(parser, default="uniform,jittered,sobol-owen", *, positional=False):
    """``--samplers`` (one name or a comma list); ``positional`` keeps an optional SAMPLER
    before it, for the commands that show one pattern."""
    if positional:
        parser.add_argument("sampler", nargs="?", default=None, help=HELP["sampler"])
    parser.add_argument("--samplers", default=default, help=HELP["samplers"])


def chosen_samplers(args, *, one=False):
    """The names of ``SAMPLER`` and/or ``--samplers`` (each once); ``one``: exactly one."""
    given = names(args.samplers, "--samplers") or []
    if getattr(args, "sampler", None) is not None:
        given = [args.sampler] + [n for n in given if n != args.sampler] if given else [args.sampler]
    if not given:
        raise ValueError("name a sampler: SAMPLER or --samplers NAME")
    if one and len(given) > 1:
        raise ValueError(f"{args.command} draws one sampler, got {', '.join(given)}")
    return given


def add_trials(parser, default):
    parser.add_argument("--trials", type=int, default=default, help=HELP["trials"])


def counts(text):
    """``'16,64'`` -> [16, 64], each once: `ints` as the type of -n and --spp."""
    try:
        return ints(text, option="")
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).strip()) from None


def add_n(parser, default=None, *, required=False, several=False):
    """``-n``/``--n``, points per pattern; one value unless ``several`` (`single_counts`)."""
    parser.add_argument("-n", "--n", dest="n", default=default, required=required, type=counts,
                        help=HELP["n"])
    if not several:
        parser.set_defaults(_one_n="-n")


def add_spp(parser, default="16", *, several=False):
    parser.add_argument("--spp", default=default, type=counts, help=HELP["spp"])
    if not several:
        parser.set_defaults(_one_spp="--spp")


def single_counts(args):
    """-n and --spp of the commands that take one value: the list becomes that value."""
    for name, option in [(k[len("_one_"):], v) for k, v in vars(args).items() if k.startswith("_one_")]:
        value = getattr(args, name)
        if isinstance(value, list):
            if len(value) != 1:
                raise ValueError(f"{args.command} takes one {option}, got {','.join(map(str, value))}")
            setattr(args, name, value[0])


def add_strategy(parser, default=raytrace.DEFAULT_STRATEGY):
    parser.add_argument("--strategy", default=default, help=HELP["strategy"])


def strategies(args, *, one=False):
    """The strategies of ``--strategy``, each checked (`raytrace.check_strategy`)."""
    given = names(args.strategy, "--strategy") or [raytrace.DEFAULT_STRATEGY]
    hint = "; adaptive rows come from --adaptive" if args.command == "table" else ""
    for name in given:
        raytrace.check_strategy(name, "--strategy", hint=hint)
    if one and len(given) > 1:
        raise ValueError(f"{args.command} takes one --strategy, got {args.strategy}")
    return given[0] if one else given


def add_scene(parser, default=DEFAULT_SCENE, *, resolution=True, workers=True):
    """``--scene`` and, for the commands that render it, ``--resolution`` and ``--workers``."""
    parser.add_argument("--scene", default=default, help=HELP["scene"])
    if resolution:
        add_resolution(parser)
    if workers:
        add_workers(parser)


def add_resolution(parser):
    """``--resolution COLSxROWS`` of a command that renders a scene (`with_resolution`)."""
    parser.add_argument("--resolution", default=None, metavar="COLSxROWS", help=HELP["resolution"])


def add_workers(parser):
    parser.add_argument("--workers", type=int, default=None, help=HELP["workers"])


# bytes a pixel costs at the least wherever a scene is rendered: one image being made and
# one kept (float64), as `scenes.RENDER_BYTES` measured
IMAGE_BYTES = 32


def chosen_scene(args, bytes_per_pixel=IMAGE_BYTES):
    """The scene of ``--scene`` with ``--resolution`` applied, its memory checked."""
    scene = raytrace.load_scene(args.scene)
    option = f"the resolution of {args.scene}"
    if getattr(args, "resolution", None) is not None:
        scene = with_resolution(scene, args.resolution)
        option = "--resolution"
    # a resolution too big for one image was a numpy MemoryError traceback
    # (error-spectrum, coverage, convergence), or a message naming only --spp
    check_memory(scene, bytes_per_pixel, option)
    return scene


def with_resolution(scene, text):
    """``scene`` with its camera resolution replaced by ``'COLSxROWS'``."""
    try:
        cols, rows = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--resolution must be COLSxROWS such as 64x64, got {text!r}") from None
    if cols < 1 or rows < 1:
        raise ValueError(f"--resolution must be positive, got {text!r}")
    import dataclasses  # here, not above: it costs `samplab --help` 5 ms (inspect)

    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(cols, rows)))


def print_report(report, format, path=None):
    """A command's `analysis.results.Report` in ``format``, on stdout (or to ``path``):
    the one way every command prints a table."""
    write_text(path, analysis.results.render(report, format))


def add_format(parser, default="markdown"):
    """``--format`` of a command that prints a table: every format of `analysis.results`."""
    parser.add_argument("--format", choices=FORMATS, default=default, help=HELP["format"])


OUTPUT_OPTIONS = (("-o", "output"), ("--data", "data"), ("--bound", "bound"), ("--figure", "figure"))


def check_outputs(args):
    """Every output an argument names (``-o``, ``--data``, ``--bound``, ``--figure``) can be
    written: checked before any work (`analysis._io.check_output`). ``figures -o`` is a
    folder, made if missing. Two outputs naming one file are refused: the second would
    replace the first (``reference -o r.npy --bound r.npy`` kept only the bound)."""
    named = {}
    for option, name in OUTPUT_OPTIONS:
        path = getattr(args, name, None)
        if path is None:
            continue
        if args.command == "figures" and name == "output":
            check_folder(path, option)
        else:
            check_output(path, option)
        if path != "-":
            same = named.setdefault(os.path.realpath(path), (option, path))
            if same[0] != option:
                raise ValueError(f"{same[0]} {same[1]!r} and {option} {path!r} name the same "
                                 "file; the second would replace the first: give two files")


# a run estimated longer than this says so on stderr before it starts (Ctrl-C stops it)
LONG_RUN_S = 60


def tell_duration(seconds, what):
    """``samplab: WHAT: about 23 min here; Ctrl-C stops it`` on stderr when ``seconds`` is
    above `LONG_RUN_S`: a run of minutes or hours started silently (or with a bar only
    on a terminal)."""
    if seconds > LONG_RUN_S:
        value, unit = min(((seconds / s, u) for s, u in ((1, "s"), (60, "min"), (3600, "h"),
                                                        (86400, "days")) if seconds >= 2 * s),
                          key=lambda pair: pair[0])
        print(f"samplab: {what}: about {value:.0f} {unit} here; Ctrl-C stops it",
              file=sys.stderr, flush=True)


def tell_written():
    """``samplab: wrote PATH[, PATH]`` on stderr, as `figures` says where its files went: a
    command whose only output is a file printed nothing at all."""
    if written:
        print(f"samplab: wrote {', '.join(written)}", file=sys.stderr)


def check_folder(path, option):
    """ValueError unless ``path`` is a writable folder or one that can be made."""
    if path == "-":
        raise ValueError(f"{option} - (stdout) cannot take a folder of figures; give a folder")
    if os.path.isdir(path):
        check_output(os.path.join(path, "index.md"), option)     # writable, tried
    elif os.path.exists(path):
        raise ValueError(f"{option} {path!r} is a file; give a folder (made if missing)")


def check_memory(scene, bytes_per_pixel, option="--resolution"):
    """ValueError, before any work, when ``scene``'s image would not fit in memory."""
    columns, rows = scene.camera.resolution
    side = int((samplers.available_memory() / bytes_per_pixel) ** 0.5)
    samplers.check_memory(columns * rows * bytes_per_pixel, f"{option} {columns}x{rows}",
                          f", enough for about {side}x{side}")




def check_points_memory(n, dim, batch=1, kind="binary", option="--n"):
    """ValueError, before any work, when ``batch`` patterns of ``n`` points will not fit."""
    count = f"{option} {n}" + (f" x {batch} patterns" if batch > 1 else "")
    samplers.check_memory(float(n) * dim * batch * POINT_BYTES[kind],
                          f"{count} in {dim} dimensions")
