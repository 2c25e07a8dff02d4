"""The ``samplab`` command line: a thin root that dispatches to one module per command.

Each module registers its own commands (``add_commands``) and only parses arguments
and prints; the work is done by the library (`analysis`, `raytrace`, `samplers`),
which never imports this package. Shared option parsers live in `_options`.
"""

from __future__ import annotations

import argparse
import copy
import os
import sys

from .. import __version__
from .._io import written
from . import (audit, convergence, coverage, error_spectrum, explain, explore, figures, pointsets,
               samples, scenes, stability, sweep, table)
from ._options import check_outputs, single_counts


class _Formatter(argparse.HelpFormatter):
    """A default of None (the command chooses, as its description says) shows as auto; a
    required option shows none (``samples -n`` said "default: auto")."""

    def _expand_help(self, action):
        if action.required and action.help and " (default: %(default)s)" in action.help:
            action = copy.copy(action)
            action.help = action.help.replace(" (default: %(default)s)", "")
        elif action.default is None:
            action = copy.copy(action)
            action.default = "auto"
        return super()._expand_help(action)


class _Parser(argparse.ArgumentParser):
    """Usage errors become one line on stderr and exit code 2; an option is spelled in
    full and given once."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        # `--sampler` was an abbreviation of `--samplers` wherever no old spelling exists
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def parse_known_args(self, args=None, namespace=None):
        self._given = set()
        namespace, extras = super().parse_known_args(args, namespace)
        # the dests typed (not defaulted), for a command to refuse what does not apply
        namespace._given = getattr(namespace, "_given", set()) | self._given
        return namespace, extras

    def _get_values(self, action, arg_strings):
        # argparse lets the last of a repeated option win: `--seed 1 --seed 2` ran seed 2
        if action.option_strings and action.nargs != argparse.SUPPRESS:
            if action.dest in self._given:
                raise argparse.ArgumentError(action, "given twice; give it once")
            self._given.add(action.dest)
        return super()._get_values(action, arg_strings)

    def error(self, message):
        raise UsageError(f"{self.prog}: error: {message}")


class UsageError(Exception):
    pass


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="samplab", description="Measure how well sampling patterns "
                     "integrate pixels.")
    parser.add_argument("--version", action="version", version=f"samplab {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in (samples, pointsets, audit, explain, scenes, table, error_spectrum, figures,
                   stability, sweep, convergence, coverage, explore):
        module.add_commands(commands)
    return parser


def _tell_library_notes():
    """The library's INFO notes (raytrace: the kernels compiling on first use) as
    ``samplab: ...`` lines on stderr, one handler however often `main` runs, writing to
    this run's stderr (an in-process caller may have redirected it since the last)."""
    import logging  # here, not above: it costs `samplab --help` 5 ms

    logger = logging.getLogger("raytrace")
    handler = next((h for h in logger.handlers if getattr(h, "samplab", False)), None)
    if handler is None:
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("samplab: %(message)s"))
        handler.samplab = True
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
    else:
        handler.stream = sys.stderr      # not setStream: it flushes the old, maybe closed


def main(argv=None) -> int:
    """Run ``samplab`` with ``argv`` (default: ``sys.argv[1:]``); return the exit code."""
    try:
        parser = _build_parser()
        args = parser.parse_args(argv)
        if args.command is None:               # `samplab` alone: what it can do, as git does
            parser.print_help(sys.stderr)
            return 2
        single_counts(args)
        check_outputs(args)                  # before any work: a bad -o loses nothing
        _tell_library_notes()
        return args.run(args) or 0
    except UsageError as exc:
        print(exc, file=sys.stderr)
        return 2
    except (ValueError, TypeError) as exc:
        print(f"samplab: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:                  # `samplab scenes | head -1`: the reader has all it wants
        _quiet_stdout()
        return 0
    except OSError as exc:                   # a folder where a file was meant, no permission
        where = f": {exc.filename}" if exc.filename else ""
        print(f"samplab: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        done = (f"wrote only {', '.join(written)} before it" if written
                else "no output file was written")
        print(f"samplab: interrupted; {done}", file=sys.stderr)
        return 130


def _quiet_stdout():
    """Point stdout at /dev/null, so the interpreter's flush at exit does not raise the
    broken pipe again (Python's documented advice for SIGPIPE)."""
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        pass
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass              # an in-process caller's stdout that is no file: nothing to flush
