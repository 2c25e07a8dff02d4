"""Progress bars for long runs: tqdm on stderr, where it never mixes with the data."""

from __future__ import annotations

import sys


def progress_bar(total, enabled=None, label=""):
    """A `tqdm.tqdm` bar over ``total`` steps (``update()`` each, ``close()`` at the end).

    ``enabled=None`` shows it only when stderr is a terminal (tqdm's ``disable=None``);
    True or False force it. Nothing is drawn in the first half second, so quick runs
    stay silent.
    """
    from tqdm import tqdm  # on use (25 ms): the CLI imports this before it parses

    return tqdm(total=total, desc=label, file=sys.stderr, delay=0.5, leave=False,
                disable=None if enabled is None else not enabled, dynamic_ncols=True)
