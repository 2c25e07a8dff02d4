"""One figure style for every samplab chart: readable at slide size."""

from __future__ import annotations

import os
import sys

import matplotlib
import numpy as np
from matplotlib.colors import to_hex

from .._io import atomic_open
from ..defaults import FIGURE_FORMATS

RC = {
    "figure.dpi": 100,
    "savefig.dpi": 120,
    "font.size": 12,
    "axes.titlesize": 13,
    "axes.labelsize": 12,
    "legend.fontsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "image.cmap": "viridis",
}

#: the colour map of every signed error (render minus exact): positive (too bright) red,
#: negative blue, zero white; the explorer's palette is sampled from it (`error_palette`)
ERROR_CMAP = "RdBu_r"


def error_palette(n=255):
    """``n`` hex colours of `ERROR_CMAP` from its negative end to its positive end, for
    the plots that are not matplotlib's (the explorer's Bokeh images)."""
    cmap = matplotlib.colormaps[ERROR_CMAP]
    return [to_hex(c) for c in cmap(np.linspace(0, 1, n))]


def pyplot():
    """matplotlib.pyplot with samplab's style, on the Agg backend (no screen needed)
    except inside a Jupyter kernel, whose inline backend shows the figures."""
    if "ipykernel" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after the backend is chosen

    plt.rcParams.update(RC)
    return plt




def figure_format(path):
    """``'png'``, ``'svg'`` or ``'pdf'`` from ``path``'s suffix, else ValueError."""
    suffix = os.path.splitext(str(path))[1].lower().lstrip(".")
    if suffix not in FIGURE_FORMATS:
        raise ValueError(f"a figure is written as {', '.join(FIGURE_FORMATS)} from the suffix of "
                         f"its path, got {str(path)!r}")
    return suffix


def save(fig, path):
    """Save a figure atomically (nothing half-written on failure) as PNG, SVG or PDF, by
    the suffix of ``path``, and close it."""
    fmt = figure_format(path)
    try:
        with atomic_open(path, "wb") as handle:
            # a fixed date keeps the same figure the same bytes (SVG and PDF write one)
            metadata = {"Date": None} if fmt in ("svg", "pdf") else None
            # constrained layout already fits the figure; "tight" on top of it draws the
            # figure twice (half of a gallery's time), so it is kept for figures without one
            tight = "tight" if fig.get_layout_engine() is None else None
            fig.savefig(handle, format=fmt, bbox_inches=tight, metadata=metadata)
    finally:
        import matplotlib.pyplot as plt  # after the backend is chosen
        plt.close(fig)
