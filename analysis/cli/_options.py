"""Option parsers and checks shared by several commands."""

from __future__ import annotations

import argparse


def names(text):
    """Comma-separated names, or None for an empty or absent option."""
    return [n for n in text.split(",") if n] if text else None


def ints(text):
    """Comma-separated integers (at least one)."""
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"expected comma-separated integers, got {text!r}") from None
    if not values:
        raise ValueError(f"expected at least one integer, got {text!r}")
    return values


def check_output(path, suffix, option):
    """ValueError unless ``path`` (if given) names a ``suffix`` file."""
    if path is not None and not path.lower().endswith(suffix):
        raise ValueError(f"{option} must name a {suffix} file, got {path!r}")


def check_suffix(path, allowed, option):
    """ValueError unless ``path`` ends in one of ``allowed``."""
    if not any(path.lower().endswith(s) for s in allowed):
        raise ValueError(f"{option} must end in {' or '.join(allowed)}, got {path!r}")


def add_progress(parser):
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="progress bar on stderr (default: only on a terminal)")


def add_case_options(parser):
    """The options of the commands built on the error table (table, pareto)."""
    parser.add_argument("--scene", default=None, help="built-in name or scene file "
                        "(default: checker-tilted)")
    parser.add_argument("--samplers", default=None, help="comma-separated (default: all that apply)")
    parser.add_argument("--trials", type=int, default=16)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--strategy", default="shuffled",
                        help="shuffled, joint or identity (comma-separated for several)")
    parser.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    add_progress(parser)
