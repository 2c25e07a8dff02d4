"""One figure style for every samplab chart: readable at slide size."""

from __future__ import annotations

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


def pyplot():
    """matplotlib.pyplot with samplab's style, on the Agg backend (no screen needed)
    except inside a Jupyter kernel, whose inline backend shows the figures."""
    import sys

    import matplotlib

    if "ipykernel" not in sys.modules:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(RC)
    return plt


def save(fig, path):
    """Save a figure atomically (no half-written PNG on failure) and close it."""
    from .._io import atomic_open

    with atomic_open(path, "wb") as handle:
        fig.savefig(handle, format="png", bbox_inches="tight")
    import matplotlib.pyplot as plt
    plt.close(fig)
